# Policy iteration (lecture 000 'Policy Iteration (3)/(4)'; lecture 002): evaluate, greedify, until stable
family: tabular
name: policy_iteration
gamma: 0.99
theta: 1.0e-06
form: vectorised      # readable: in-place iterative evaluation; vectorised: see exact
exact: true           # vectorised only: evaluate by the linear solve V = (I - gamma P_pi)^-1 r_pi
