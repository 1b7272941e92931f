# Ng & Russell (2000) linear-programming IRL, finite states, known model (orbcatch/irl/lp_irl.py):
# max sum_s min_{a != a1} (P_a1 - P_a)(I - gamma P_a1)^-1 R - penalty ||R||_1,  |R| <= r_max
family: orbcatch.irl.spec.SPEC
name: lp_irl
gamma: 0.99
penalty: 1.05      # lambda, the L1 penalty of eq. 4 (the paper's choice)
r_max: 1.0         # |R(s)| <= R_max
margin: 0.01       # a1 better than any other action by >= margin (0: the paper's >= 0, which leaves ties)
