# The slide's 6-parameter steering policy on a learned depth regression, tuned by PEGASUS random
# hill climbing on fixed forests (noise: fresh draws new forests every evaluation)
family: orbcatch.robots.spec.SPEC
name: pegasus_steering
scenarios: 8     # fixed forests (+ start heading + every cue-noise number)
budget: 40       # policy evaluations
sigma: 0.1       # hill-climbing mutation std (1 = a parameter's whole range)
noise: pegasus   # pegasus | fresh
views: 400       # random camera views for the depth regression
