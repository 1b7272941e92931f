# PEGASUS [Ng00] on the learned helicopter model: every candidate is scored on the same `scenarios`
# (start states + wind numbers), so the objective is deterministic; `noise: fresh` draws new ones
# every evaluation instead (the stochastic optimisation PEGASUS replaces).
family: orbcatch.robots.spec.SPEC
name: pegasus_hover
optimiser: hill_climbing   # hill_climbing | finite_difference
noise: pegasus             # pegasus | fresh
scenarios: 10              # m fixed scenarios per evaluation
budget: 130                # policy evaluations (each = m model rollouts)
tau: 1.0                   # LWLR kernel width (in standard deviations of each input)
max_points: 1000           # pilot data points kept for LWLR
sigma: 0.05                # hill climbing: mutation std (1 = a gain's whole range)
step: 0.1                  # finite differences: normalised step
delta: 0.02                # finite differences: half-width
