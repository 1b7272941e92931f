# Iterative policy evaluation of the uniformly random policy (lecture 000, 4x4 gridworld slide)
family: tabular
name: policy_evaluation
gamma: 1.0
theta: 1.0e-06
form: readable        # readable | vectorised
exact: false          # true: the linear solve instead of sweeps
in_place: true        # readable only: false is the two-array V_k -> V_k+1 of Sutton & Barto Fig. 4.1
max_sweeps: 100000    # e.g. 3 to see V_3 of the slide
