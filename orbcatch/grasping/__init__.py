"""Lecture 000's grasping learners: a planar pymunk grasp world, grasp quality, and the learners."""
