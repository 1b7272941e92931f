# Gymnasium's CliffWalking-v1 (Sutton & Barto Example 6.6), read through env.unwrapped.P
family: tabular
name: cliff_walking
is_slippery: false
max_steps: 500
