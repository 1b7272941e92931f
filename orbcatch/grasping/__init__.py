"""Lecture 000's grasping learners: a planar pymunk grasp world, grasp quality, and the learners.

Importing the package registers the Gymnasium id ``orbcatch/Grasp-v0`` (``env.GraspEnv``); the
config files name it ``orbcatch.grasping:orbcatch/Grasp-v0`` so that ``gym.make`` imports this first.
"""

import gymnasium as gym

if "orbcatch/Grasp-v0" not in gym.registry:
    gym.register("orbcatch/Grasp-v0", entry_point="orbcatch.grasping.env:GraspEnv", max_episode_steps=50)
