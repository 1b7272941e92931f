# @package _global_
# Hyperparameter search for DQN with Optuna (TPE), maximising the final evaluation score that
# train.py returns.  The study lives in an sqlite file, so running the same command again
# continues it (load_if_exists).  Default: CartPole-v1, 20 trials, 2 in parallel.  Expected run
# time on a 2-core CPU: ~10-15 min, estimated (not run in full): a 50k-step CartPole run of the
# preset takes 46 s of one core alone (docs/benchmark.md, "dqn (ours)"; more with a neighbour
# and with batches of 128), times 10 rounds of 2 trials.
#   python train.py -m +sweep=optuna_dqn
#   python train.py -m +sweep=optuna_dqn env=level1 hydra.sweeper.study_name=dqn_level1
defaults:
  - override /experiment: cartpole_dqn
  - override /hydra/sweeper: optuna

eval:
  video: false
checkpoint:
  every_steps: 0
progress: false

hydra:
  sweep:
    dir: multirun/optuna/${hydra.sweeper.study_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    direction: maximize
    study_name: dqn_cartpole
    storage: sqlite:///${hydra.sweeper.study_name}.optuna.db   # in the working directory
    n_trials: 20
    n_jobs: 2
    sampler:
      _target_: optuna.samplers.TPESampler
      seed: 0
    params:
      agent.lr: tag(log, interval(1e-4, 3e-3))
      agent.gamma: interval(0.95, 0.995)
      agent.target_update_interval: choice(10, 100, 500, 1000)
      agent.exploration_fraction: interval(0.05, 0.3)
      agent.batch_size: choice(32, 64, 128)
