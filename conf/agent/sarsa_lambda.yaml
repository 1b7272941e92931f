# Sarsa(lambda): delta = r + gamma Q(s',a') - Q(s,a); Q += alpha delta e; e <- gamma lambda e
family: tabular
name: sarsa_lambda
gamma: 0.99
alpha: 0.1
alpha_schedule: constant   # constant | decaying (alpha / n(s,a)^omega)
omega: 1.0
episodes: 500
exploration: epsilon_greedy  # epsilon_greedy | boltzmann | greedy
epsilon: 0.1
temperature: 1.0           # boltzmann only
lambda_: 0.8
trace: replacing           # replacing | accumulating (a wall bump repeats (s, a): accumulating traces
                           # grow to 1/(1 - gamma lambda) and overshoot at alpha 0.2 -- Singh & Sutton 1996)
