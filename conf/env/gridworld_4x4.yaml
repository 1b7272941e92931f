# Lecture 000's small gridworld (Sutton & Barto Example 4.1): r = -1 per move, terminal corners; use gamma 1
family: tabular
name: gridworld_4x4
step_reward: -1.0
max_steps: 100
