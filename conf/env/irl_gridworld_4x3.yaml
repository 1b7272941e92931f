# Inverse RL on lecture 002's 4x3 robot world (orbcatch.tabular.worlds): the expert is the optimal policy of
# R(s) = -0.02, exits +1 / -1, slip 0.2; the IRL methods see the model and the demonstrations, never R.
# python train.py env=irl_gridworld_4x3 agent=irl_lp        (agent=irl_projection, agent=irl_maxent)
family: irl
id: gridworld_4x3          # the world (orbcatch.tabular.worlds.WORLDS); its fields follow
slip: 0.2
step_reward: -0.02
max_steps: 100             # demonstration and evaluation episodes are cut here
demonstrations: 20         # expert episodes recorded (seeds seed, seed + 1, ...)
demonstrations_file: null  # or a .npz written by orbcatch.irl.demonstrations.save (then `demonstrations` is unused)
