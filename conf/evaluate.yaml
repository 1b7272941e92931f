# python evaluate.py checkpoint=<checkpoint file or run dir> [episodes=N] [seed=S] [video=false]
checkpoint: ???         # a .pt file, or a run directory (uses checkpoints/<which>.pt)
which: best             # best | last, for a run directory
episodes: 10
seed: 1000000           # the training run's evaluation seeds by default
epsilon: 0.0
video: true
device: auto
env_set: []            # env changes for evaluation only, e.g. [kwargs.level.show_goal_cue=false]
out: null               # output folder (default: the checkpoint's run directory)
trusted_targets: []     # _target_s outside orbcatch.*/examples.* the checkpoint may build, e.g. [my_net.MyNet]

hydra:
  run:
    dir: outputs/eval/${now:%Y-%m-%d_%H-%M-%S}
  output_subdir: null
  job:
    chdir: false
