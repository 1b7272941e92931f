# Lecture 002's 4x3 robot world: R(s) = step_reward, exits +1 / -1, a wall; P_SA ~ {1 - slip, slip/2, slip/2}
family: tabular
name: gridworld_4x3
slip: 0.2          # total probability of moving to either side instead (0.2 -> {0.8, 0.1, 0.1})
step_reward: -0.02
max_steps: 100     # evaluation / learning episodes are cut here
