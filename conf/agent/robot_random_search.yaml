# Random search: uniform gaits in the parameters' physical box, each scored by `repeats` trials; keep the best
family: orbcatch.robots.spec.SPEC
name: random_search
budget: 450
repeats: 3
