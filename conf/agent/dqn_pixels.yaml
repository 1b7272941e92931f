# The main job's DQN (python train.py): Double DQN (van Hasselt et al. 2016) with 3-step
# returns, which learn level 1 from pixels in well under the 15-minute budget on 2 CPU cores.
# Everything else is conf/agent/dqn.yaml.
defaults:
  - dqn
name: dqn
lr: 5.0e-4
double_dqn: true
n_step: 3
learning_starts: 2000
actor_learner: auto       # the split on where it wins: a single pixel run on >= 2 free CPU cores (false: bit-identical reruns)
