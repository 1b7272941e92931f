# The learner cascade (lecture 000, "Learner-Cascade"): n stages from coarse to fine discretisation vs one fine
# learner, positioning the gripper over the object and the 2-joint arm of orbcatch/tabular/arm.py; exploration
# greedy | randomized (epsilon-greedy) | interval (interval estimation).
# python train.py env=grasp_box agent=grasp_cascade   (orbcatch/grasping/cascade.py; of the env only the object is used)
family: orbcatch.grasping.spec.SPEC
name: grasp_cascade
alpha: 0.5
gamma: 0.9
epsilon: 0.1              # for exploration=randomized
episodes: 200
max_steps: 400
stages: 3                 # bins finest * 4, * 2, * 1
finest_cm: 0.25           # the gripper's final resolution
finest_rad: 0.025         # the arm's final resolution (joint radians)
exploration: interval     # greedy | randomized | interval
compare_exploration: true # also the other two strategies on the cascade
eval_starts: 30
