# @package _global_
# Question: our DQN, SB3's DQN and NFQ on CartPole-v1 at the same env-step budget.
# Grid: 3 agents (each with its tuned preset) x 3 seeds = 9 runs of 50k env steps. Expected run time on a 2-core CPU: ~30 min,
# estimated from single runs of 150-250 s each (not run in full yet).
# (benchmarks/agents.py measures speed and memory as well; this sweep is for the report.)
#   python train.py -m +sweep=agents
eval:
  video: false
checkpoint:
  every_steps: 0
progress: false

hydra:
  sweeper:
    params:
      experiment: cartpole_dqn,cartpole_sb3_dqn,cartpole_nfq
      seed: 0,1,2
