# The same epsilon-greedy as a plug-in (orbcatch.plugins.LinearEpsilonGreedy): the
# reference implementation of the exploration interface; it reproduces the default run exactly.
_target_: orbcatch.plugins.LinearEpsilonGreedy
initial_epsilon: ${agent.initial_epsilon}
final_epsilon: ${agent.final_epsilon}
exploration_fraction: ${agent.exploration_fraction}
total_steps: ${total_steps}
