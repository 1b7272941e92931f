defaults:
  - gray84_stack4
resize: [64, 64]
