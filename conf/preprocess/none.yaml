# No image steps (state vectors): frame skip only.
frame_skip: 1
grayscale: false
resize: null
frame_stack: 1
wrappers: {}
