# Lecture 002's crawling robot: a pymunk body dragged by a two-joint arm; states = the joints'
# discrete positions (n_angles^2 = 16 as on the slide), actions 1st UP, 1st (down), 2nd UP, 2nd (down);
# reward = forward displacement per move (cm).
# python train.py env=robot_crawler agent=robot_crawler_q_learning
family: robots
name: crawler
id: orbcatch/RobotCrawler-v0
n_angles: 4         # positions per joint
move_seconds: 0.3   # the servos' time per move
