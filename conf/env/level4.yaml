# OrbCatch level 4: high-level goal: the good colour flips during the episode, shown by a cue band.
# Every LevelSpec field is listed: copy this file to conf/env/level6.yaml and edit it
# to make your own level (see orbcatch/envs/levels.py for units and ranges).
family: orbcatch
id: orbcatch/OrbCatch-v0
max_episode_steps: 1000
threshold: 0.9  # steps_to_threshold: first evaluation whose catch rate reaches this
kwargs:
  obs_type: pixels
  obs_size: [84, 84]
  state_slots: 6
  level:
    base: 4
    name: level4
    arena_scale: 1.0
    max_orbs: 3
    spawn_interval: 12
    orb_radius: 12.0
    orb_speed: 110.0
    orb_vx_max: 140.0
    gravity: 160.0
    elasticity: 0.8
    bad_orb_prob: 0.5
    goal_switch_interval: 150
    show_goal_cue: true
    obstacles: []
    basket_width: 70.0
    basket_accel: 1800.0
    basket_max_speed: 320.0
    basket_friction: 0.25
    lives: 5
    physics_substeps: 3
    substep_dt: 0.016666666666666666
