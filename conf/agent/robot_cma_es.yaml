# CMA-ES (the `cma` library), bounded to the parameters' box, sigma0 = 2 eps; `repeats` trials per candidate
family: orbcatch.robots.spec.SPEC
name: cma_es
budget: 450
eps: 0.05
repeats: 3
