# Neural fitted Q iteration (Riedmiller 2005), orbcatch/fitted_q/nfq.py.
# The network is cfg.model (an output per action; CNN on pixels); hidden_sizes overrides an MLP's.
name: nfq
family: nfq
gamma: 0.99
formulation: reward       # reward: y = r + gamma max Q_k(s') | cost: y = c + gamma min Q_k(s'), argmin policy
step_cost: 0.01           # cost formulation: c per non-terminal step
terminal_cost: 1.0        # cost formulation: c of a failure (terminated), no bootstrap
sigmoid_output: false     # a sigmoid on Q (the paper's choice with costs in [0, 1])
epochs: 100               # K: Rprop epochs per fit, full batch over all of D
warm_start: true          # false: re-initialise the network before every fit
rprop_lr: 0.01            # Rprop's initial step size Delta_0
step_size_max: 50.0       # Rprop's Delta_max
chunk: 65536              # patterns per forward pass (the gradient is still full batch)
epsilon: 0.0              # exploration while collecting (the paper collects greedily)
random_episodes: 1        # first episodes with random actions
episodes_per_iteration: 1 # episodes collected between fits (growing batch)
growth: 0.0               # also collect until >= growth x |D| new patterns (bounds the number of fits)
growing_batch: true       # false: collect the whole budget with random actions, then `iterations` fits
iterations: 20            # number of fits in fixed-batch mode
hidden_sizes: null        # e.g. [64, 64]; null: the model's own
regressor: network        # network: Rprop fits of cfg.model (NFQ) | extra_trees: Ernst et al. 2005 (agent=fqi_trees)
trees:                    # extra_trees only (the paper's M, n_min, K as a share of the inputs)
  n_trees: 50
  min_samples_split: 2
  max_features: 1.0
hint_to_goal:             # artificial goal patterns (state vectors only), every action, target `target`
  patterns: 0
  low: null
  high: null
  target: 0.0
