# Mnih et al. 2013: 2 conv layers + fc 256, about 3x cheaper than nature_cnn on a CPU.
_target_: orbcatch.dqn.networks.small_cnn
dueling: false

