# Visually guided grasping using self-evaluative learning (lecture 000): a position learner on global criteria (D)
# and an orientation learner on local criteria (L, theta_1..4), rewarded by the camera and a force/torque sensor,
# vs one learner on both. Always the parallel gripper with 1 cm steps over a fixed object (env: object, n_xy, n_theta, mu).
# python train.py env=grasp_box agent=grasp_self_evaluative        (orbcatch/grasping/self_evaluative.py)
family: orbcatch.grasping.spec.SPEC
name: grasp_self_evaluative
alpha: 0.5
gamma: 0.9
epsilon: 0.1
episodes: 1500         # grasp attempts per variant
max_steps: 60          # moves per attempt
eval_starts: 30        # greedy evaluation from this many fixed starts
