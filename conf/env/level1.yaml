# OrbCatch level 1: one orb at a time, slow, no bounce.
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
    base: 1
    name: level1
    arena_scale: 1.0
    max_orbs: 1
    spawn_interval: 8
    orb_radius: 12.0
    orb_speed: 60.0
    orb_vx_max: 0.0
    gravity: 120.0
    elasticity: 0.0
    bad_orb_prob: 0.0
    goal_switch_interval: 0
    show_goal_cue: false
    obstacles: []
    basket_width: 70.0
    basket_accel: 1800.0
    basket_max_speed: 200.0
    basket_friction: 0.25
    lives: 3
    physics_substeps: 3
    # no tunnelling: sqrt(orb_speed^2 + orb_vx_max^2 + 2 gravity 400) + basket_max_speed must stay
    # <= (orb_radius + 2) / substep_dt, or the level is refused (faster orbs: smaller sub-steps)
    substep_dt: 0.016666666666666666
