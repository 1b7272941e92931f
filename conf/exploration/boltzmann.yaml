# Softmax (Boltzmann) exploration, the worked example of docs/assignment.md (task 4):
# pi(a|s) = exp(Q(s,a)/T) / sum_b exp(Q(s,b)/T), with T falling linearly to final_temperature.
_target_: examples.student.exploration.Boltzmann
temperature: 1.0
final_temperature: 0.05
decay_steps: ${total_steps}
