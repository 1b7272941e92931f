# Grasp search with the three-finger hand (lecture 000, "Grasping mit RL: Barrett-Hand" .. "RL vs Brute Force"):
# TD(lambda) control on a dynamically built Q-table, with the automatic value cutoff (orbcatch/grasping/avc.py).
# python train.py env=grasp_mug agent=grasp_search          (agent.cutoff=false: no cutoff; agent.method=watkins)
family: orbcatch.grasping.spec.SPEC
name: grasp_search
method: sarsa          # sarsa: Sarsa(lambda) | watkins: Watkins' Q(lambda)
trace: replacing       # replacing | accumulating eligibility traces
alpha: 0.5
gamma: 0.9
lambda_: 0.8
epsilon: 0.3           # epsilon-greedy among the state's remaining actions
cutoff: true           # the automatic value cutoff
beta: 0.95             # its beta, 0 <= beta <= 1 ("we had good results with beta = 0.95")
episodes: 800
max_steps: 30          # an episode ends after a grasp trial or this many steps
compare: true          # also the other cutoff setting and brute force on as many trials: search.png
