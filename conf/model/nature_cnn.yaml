# Mnih et al. 2015 (Nature): 3 conv layers + fc 512.
_target_: orbcatch.networks.nature_cnn
dueling: false

