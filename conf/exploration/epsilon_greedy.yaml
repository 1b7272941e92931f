# The DQN agent's own epsilon-greedy: agent.initial_epsilon -> agent.final_epsilon over
# agent.exploration_fraction of total_steps (orbcatch/dqn/agent.py, DQNAgent.act).
# Your own policy (docs/assignment.md, task 4):  exploration._target_=my_policy.MyPolicy
# Its arguments:                                  +exploration.temperature=0.5
_target_: null
