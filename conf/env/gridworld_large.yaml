# The large-gridworld generator (successor lists, no dense P): rows x cols states, goal top right
family: tabular
name: gridworld_large
rows: 100
cols: 100
slip: 0.0
step_reward: 0.0
goal_reward: 100.0
obstacle_fraction: 0.0
max_steps: 10000
