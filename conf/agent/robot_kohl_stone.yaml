# Kohl & Stone's policy gradient (lecture 001): t random policies theta + {+eps, 0, -eps} per parameter,
# each scored by `repeats` trials; A_n = Avg+ - Avg- (0 if the 0-group is best); theta += eta A/|A|.
# eps, eta: in unit coordinates (1 = a parameter's whole physical range).
family: orbcatch.robots.spec.SPEC
name: kohl_stone
budget: 450         # evaluations (walking trials) in all: 450 = 10 iterations of 15 x 3
t: 15
repeats: 3
eps: 0.05
eta: 0.1
