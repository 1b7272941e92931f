# Lecture 000's grasp world: the mug on a table seen from above, the three-finger (Barrett) hand over it.
# python train.py env=grasp_mug agent=grasp_search      (fields: orbcatch/grasping/env.py, GraspEnv)
family: grasping
id: orbcatch.grasping:orbcatch/Grasp-v0   # the Gymnasium id (gym.make imports orbcatch.grasping first)
name: grasp_mug
object: mug           # box | bar | L | disc | mug | telephone
hand: barrett          # barrett (3 fingers, spread angle) | parallel (2 fingers)
step_cm: 2.0           # one translation step
n_xy: 3                # hand positions -n_xy..n_xy steps around the object, per axis
n_theta: 12            # hand orientations (30 degrees apart)
n_spread: 3            # spread angles over [0, 120] degrees
object_angle: 0.0      # null: a random angle per episode
start: random          # random | centre: the hand's pose at reset
mu: 0.5                # finger-object friction (the friction cones)
mu_table: 0.4          # object-table friction
table_size: 60.0       # cm; the open hand must fit on it
opening: 9.0           # cm from the palm centre to each open fingertip
image_size: 84
cache: true            # a pose's grasp is simulated once (a fixed object pose gives the same result)
