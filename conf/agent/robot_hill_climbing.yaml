# Random-mutation hill climbing: theta' = theta + N(0, eps^2), move when theta' scores better (`repeats` trials)
family: orbcatch.robots.spec.SPEC
name: hill_climbing
budget: 450
eps: 0.05
repeats: 3
