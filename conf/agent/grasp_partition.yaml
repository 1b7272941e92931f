# Partition of DOFs (lecture 000, "Grasping with RL: Partition of DOFs"): a translation learner (4 actions) and a
# rotation learner (2 actions), used alternately, vs one monolithic learner on (dx, dy, dtheta) with 6 actions.
# python train.py env=grasp_bar agent=grasp_partition   (orbcatch/grasping/partition.py; of the env only the object is used)
family: orbcatch.grasping.spec.SPEC
name: grasp_partition
alpha: 0.5
gamma: 0.9
epsilon: 0.1
episodes: 300          # training episodes per learner set, random object and gripper poses
max_steps: 200         # steps per episode (all learners together)
eval_starts: 50        # greedy evaluation from this many fixed starts
