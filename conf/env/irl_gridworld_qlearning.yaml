# Inverse RL on lecture 000's deterministic 4x4 gridworld (r = 100 on entering the goal G, top right), random starts.
# python train.py env=irl_gridworld_qlearning agent=irl_maxent agent.gamma=0.9
family: irl
id: gridworld_qlearning
rows: 4
cols: 4
goal_reward: 100.0
start: random              # random (any non-goal state) | corner (S_1, bottom left)
max_steps: 200
demonstrations: 20
demonstrations_file: null
