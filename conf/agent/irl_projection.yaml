# Abbeel & Ng (2004) apprenticeship learning, the projection method (orbcatch/irl/apprenticeship.py):
# match the expert's discounted feature expectations mu_E; R = w . phi(s), one-hot state features
family: orbcatch.irl.spec.SPEC
name: projection
gamma: 0.99
epsilon: 0.001         # stop when t = ||mu_E - mu_bar|| <= epsilon
max_iterations: 100    # RL steps (policy iteration on the known model)
