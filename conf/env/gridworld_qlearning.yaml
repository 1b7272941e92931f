# Lecture 000's m x n Q-learning gridworld: 100 on entering the goal G (top right), else 0; use gamma 0.9
family: tabular
name: gridworld_qlearning
rows: 4
cols: 4
goal_reward: 100.0
start: random      # random | corner (S_1, bottom left)
shaping: none      # none | backstep (r_BP) | distance (r_RDR); training reward only
max_steps: 200
