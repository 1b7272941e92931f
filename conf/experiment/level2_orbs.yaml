# @package _global_
# Level 2 from pixels, one field at a time: the same DQN with 1, then 2, then 3 orbs in the air
# (level 2 itself), promoted when a greedy evaluation catches promote_at of the good orbs.
# The one-orb stage is level 2's speed and bounces alone, which the level-2 ablation learned
# (docs/ladder.md); the question is whether the agent then keeps it with more orbs.
# Reproduce: python train.py experiment=level2_orbs total_steps=250000 torch_threads=1 (docs/ladder.md's run
# stopped at 250k; the preset's 300k gives the last stage 50k more steps)
defaults:
  - override /env: level2

preset: {name: level2_orbs, env: level2}
curriculum:
  levels: [{base: 2, max_orbs: 1}, {base: 2, max_orbs: 2}, 2]
  promote_at: 0.6
total_steps: 300000
eval:
  every_steps: 10000
