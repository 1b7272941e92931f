# small_cnn with a relational block after its conv layers (Zambaldi et al. 2019): the 9x9 map's
# positions attend to each other (2 heads), then a position-wise MLP (level 4: an orb's position
# can fetch the band's colour; docs/ladder.md, "Level 4's pixel gap").
_target_: orbcatch.dqn.networks.relational_small_cnn
dueling: false
heads: 2
dim: 64
