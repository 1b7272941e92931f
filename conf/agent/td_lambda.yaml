# TD(lambda) evaluation of the uniformly random policy, eligibility traces (backward view)
family: tabular
name: td_lambda
gamma: 1.0
alpha: 0.05
alpha_schedule: constant
omega: 1.0
episodes: 1000
lambda_: 0.8
trace: accumulating        # accumulating | replacing
