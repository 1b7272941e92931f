# small_cnn with a squeeze-and-excitation gate after each conv layer (Hu et al. 2018): each
# channel scaled by a function of the whole frame (level 4: the band's colour can switch the
# orb detectors; docs/ladder.md, "Binding the band to the orbs").
_target_: orbcatch.dqn.networks.se_small_cnn
dueling: false
reduction: 4
