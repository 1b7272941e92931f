# orbcatch: the main config.  `python train.py` = DQN on OrbCatch level 1 from pixels.
# Every choice is a config group (conf/<group>/<name>.yaml); override any key on the
# command line, e.g. `python train.py env=level3 model=nature_cnn agent.lr=1e-4`.
defaults:
  - _self_               # first: every group below (and experiment) may override these keys
  - agent: dqn_pixels     # DQN + Double + 3-step returns (conf/agent/dqn_pixels.yaml)
  - exploration: epsilon_greedy   # the online agents' policy; exploration._target_=yours
  - model: small_cnn
  - reward: potential
  - preprocess: gray64_stack4   # gray 64x64 x 4, frame skip 4
  - env: level1          # after model/preprocess/reward: an env file may set what it needs (cartpole: mlp)
  - experiment: null     # presets, e.g. experiment=quick, experiment=cartpole_dqn
  - override hydra/launcher: joblib   # `-m` sweeps run as local parallel processes

seed: 0
total_steps: 100000       # env steps (agent steps, after frame skip), all envs together
device: auto              # auto (CUDA when present) | cpu | cuda | cuda:1 ...
resume: null              # a run directory or checkpoint file to continue
run_dir: null             # null: Hydra's run dir (outputs/...); set it to write elsewhere
num_envs: 1               # parallel envs (Gymnasium SyncVectorEnv)
torch_threads: 1          # 1: measured 6x faster than 0 or 2 on a busy 2-core machine (README); 0: torch's default (all cores)
keep_heap: true           # glibc malloc keeps freed memory: ~8% faster pixel training (orbcatch/experiment/allocator.py)
progress: true            # live progress bar (step, SPS, game score, epsilon)
preset: {name: null, env: null, requires: {}}   # set by experiment presets: the env and keys they are meant for
skip_finished: true       # a run dir that already holds eval.json is not trained again (sweep resume)
trusted_targets: []       # _target_s outside orbcatch.*/examples.* that a checkpoint's config may build (resume=)

# The assignment's plug-in slots (docs/assignment.md): one `_target_` override each.
reward:
  fn: {_target_: null}          # reward.fn._target_=my_reward.my_reward  (Transition -> float)
preprocess:
  wrappers:
    student: {_target_: null}   # preprocess.wrappers.student._target_=my_wrapper.MyWrapper (env -> env)

eval:
  every_steps: 10000      # 0: only at the end
  episodes: 10
  epsilon: 0.0            # greedy evaluation
  seed: 1000000           # evaluation episodes use seeds seed, seed + 1, ...
  video: true             # a GIF of the first episode, in the run dir and TensorBoard
  stop_at_threshold: false  # true: training stops at the first evaluation that reaches env.threshold (DQN, SB3 DQN)
  video_every: 5          # also every 5th periodic evaluation (eval_<step>.gif, TensorBoard's eval/video); 0: final only

checkpoint:
  every_steps: 20000      # periodic checkpoints (last.pt); best.pt follows the eval score
  save_replay: false      # also save the replay memory (large) for an exact resume (NFQ always keeps its D)

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${orbcatch.runname:${agent.name},${hydra:runtime.choices.env},${oc.select:env.kwargs.obs_type,null}}  # e.g. dqn_level1_state
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra:job.num}_${orbcatch.dirname:${hydra:job.override_dirname}}  # long names: hashed
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [sweep, +sweep, hydra.sweep.dir, skip_finished]
  job_logging:
    formatters:
      simple:
        format: "[%(asctime)s] %(message)s"
        datefmt: "%H:%M:%S"
