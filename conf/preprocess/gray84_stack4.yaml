# DQN's preprocessing (Mnih et al. 2015): frame skip 4 (max of the last two), gray, 84x84, stack of 4.
frame_skip: 4
grayscale: true
resize: [84, 84]
frame_stack: 4
wrappers: {}   # your own: {name: {_target_: my_module.MyWrapper, _partial_: true, ...}}
