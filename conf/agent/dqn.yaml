# Deep Q-learning (Mnih et al. 2015), orbcatch/dqn/agent.py.  Names as in SB3 / CleanRL.
name: dqn
family: online
lr: 2.5e-4                # Adam step size
gamma: 0.99               # discount
batch_size: 32
buffer_size: 100000       # replay memory H, in transitions (~7 KB each for 84x84 gray stacks)
learning_starts: 5000     # env steps of random-ish play before the first update
train_freq: 4             # env steps between updates
gradient_steps: 1         # updates each time
target_update_interval: 1000  # env steps between target syncs (C on the slide)
tau: 1.0                  # 1: hard copy; < 1: Polyak averaging every interval
exploration_fraction: 0.1 # share of total_steps over which epsilon falls linearly
initial_epsilon: 1.0
final_epsilon: 0.02
loss: huber               # huber | mse
optimizer: adam           # adam | rmsprop
adam_eps: 1.5e-4
max_grad_norm: 10.0       # gradient-norm clipping (null: off)
double_dqn: false         # van Hasselt et al. 2016
n_step: 1                 # n-step returns
prioritized: false        # prioritized replay (Schaul et al. 2016)
per_alpha: 0.6
per_beta0: 0.4            # importance-weight exponent, annealed to 1 over the run
augment: null             # null | random_shift: shift sampled frames by up to augment_pad pixels (DrQ; dqn/augment.py)
augment_pad: 4
augment_keep_rows: 0      # the top rows the shift leaves in place (level 4's cue band: 2 rows at 84x84; dqn/augment.py)
aux_state_weight: 0.0     # lambda of an auxiliary loss predicting OrbCatch's state vector from the frames (orbcatch/dqn/aux_state.py; 0: off)
impl: auto                # textbook (orbcatch/dqn/agent.py) | fast (orbcatch/dqn/fast.py, same numbers) | auto: fast where it is the same computation
agent_class: null         # your DQNAgent subclass, e.g. my_dqn.MyDQN (then the textbook update is used)
actor_learner: false      # true: acting and learning in two processes, the replay memory shared (orbcatch/dqn/actor_learner.py, Ape-X style); auto: where it wins (dqn/shared_replay.split_decision)
weight_sync_updates: 8    # (actor_learner) updates between copies of theta from the learner to the actor: its staleness
actor_lead: 1             # (actor_learner) train_freq periods the actor may run ahead of the learner (keeps the replay ratio)
