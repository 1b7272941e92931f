# SARSA (lecture 001): Q(s,a) += alpha [r + gamma Q(s',a') - Q(s,a)], a' the action taken next
family: tabular
name: sarsa
gamma: 0.99
alpha: 0.1
alpha_schedule: constant   # constant | decaying (alpha / n(s,a)^omega)
omega: 1.0
episodes: 500
exploration: epsilon_greedy  # epsilon_greedy | boltzmann | greedy
epsilon: 0.1
temperature: 1.0           # boltzmann only
