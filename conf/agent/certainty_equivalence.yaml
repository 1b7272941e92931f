# Certainty equivalence (lecture 002): P_sa(s') = #(s,a,s') / #(s,a) from experience, then value iteration
family: tabular
name: certainty_equivalence
gamma: 0.99
theta: 1.0e-06
episodes: 200
exploration: epsilon_greedy
epsilon: 0.2
temperature: 1.0
replan_every: 10
