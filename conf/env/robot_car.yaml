# [Michels05]'s obstacle avoidance: a kinematic car in a forest of circular trees, seen through 16
# stripes of noisy monocular cues (orbcatch/robots/car.py). Runs end at the first crash or after `seconds`.
# python train.py env=robot_car agent=robot_pegasus_steering
family: robots
name: car
id: orbcatch/RobotCar-v0
density: 1.5     # trees per 100 m^2
seconds: 10.0    # of driving per run (at most 50 m at top speed)
