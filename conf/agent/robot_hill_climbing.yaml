# Random-mutation hill climbing: theta' = theta + N(0, eps^2), move when theta' scores better (`repeats` trials)
family: robots
name: hill_climbing
budget: 450
eps: 0.05
repeats: 3
