# Mnih et al. 2015 (Nature): 3 conv layers + fc 512.
_target_: orbcatch.dqn.networks.nature_cnn
dueling: false

