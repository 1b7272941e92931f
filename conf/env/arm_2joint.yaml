# Lecture 000's path planning of a 2-joint arm: states = discretised (theta_1, theta_2), 8 moves,
# K-obstacles from two circles in the workspace; writes motion.png (the found sequence of motion).
# Sparse world: python train.py agent=policy_iteration env=arm_2joint agent.exact=false agent.gamma=0.95
family: tabular
name: arm_2joint
n: 36              # steps per joint (10 degrees)
start: [1, 18]     # joint indices (i_1, i_2): arm stretched to the right
goal: [34, 18]     # arm stretched to the left
max_steps: 1000
