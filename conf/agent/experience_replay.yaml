# Q-learning + experience replay run backwards over the stored learning paths (lecture 000, 'ER-Algorithm')
family: tabular
name: experience_replay
gamma: 0.9
alpha: 1.0
alpha_schedule: constant
omega: 1.0
episodes: 50
exploration: epsilon_greedy
epsilon: 0.2
temperature: 1.0
memory: null               # replay the last `memory` paths; null = all stored paths
passes: 1                  # backward passes over the stored paths after each episode
