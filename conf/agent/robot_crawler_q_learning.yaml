# Tabular Q-learning (orbcatch.tabular.control.q_learning) on the crawler; evaluated greedily against
# the hand-written gait (distance per move)
family: orbcatch.robots.spec.SPEC
name: crawler_q_learning
episodes: 20
episode_moves: 100
gamma: 0.9
alpha: 0.5
epsilon: 0.2
eval_moves: 48
