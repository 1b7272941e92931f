# Lecture 001's quadruped [Kohl04]: a planar pymunk walker, driven by a 12-parameter open-loop trot
# (orbcatch/robots/gait.py lists the parameters and their physical ranges). One evaluation = one
# walking trial of `duration` s; its score is the speed after a 0.5 s warm-up (m/s).
# python train.py env=robot_quadruped agent=robot_kohl_stone
family: robots
name: quadruped
id: orbcatch/RobotQuadruped-v0
duration: 3.0       # seconds per walking trial
push_std: 0.1       # N s: a random push on the body every 0.1 s (trial-to-trial noise)
start_gait: null    # null: the hand-set gait (gait.DEFAULT), or 12 numbers in the order of gait.NAMES
