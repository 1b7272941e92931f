# Lecture 001's helicopter [Ng04]: a planar pymunk rotorcraft with gusty wind (the "true" world).
# A noisy hand-tuned pilot flies it for `pilot_seconds`; LWLR learns a model from his data; PEGASUS
# searches a six-gain hover controller on the model; both then fly 10 s in the true world.
# python train.py env=robot_helicopter agent=robot_pegasus_hover
family: robots
name: helicopter
id: orbcatch/RobotHelicopter-v0
wind_std: 3.0        # N: standard deviation of the AR(1) gust force per axis
pilot_seconds: 120.0 # of recorded pilot flight (391 s on the slide)
pilot_noise: 0.2     # std of the pilot's own action noise
horizon: 150         # steps (20 ms each) of every PEGASUS rollout on the model
inverted: false      # true: the same pipeline upside down (collective pitch reversed)
