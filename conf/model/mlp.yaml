# Fully connected, for state vectors (obs_type=state, CartPole).
_target_: orbcatch.dqn.networks.mlp
dueling: false
hidden_sizes: [120, 84]
