# A small cost per step.
terms: {step_cost: 0.01}
