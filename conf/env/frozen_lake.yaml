# Gymnasium's FrozenLake-v1, read through env.unwrapped.P
family: tabular
name: frozen_lake
map_name: 4x4      # 4x4 | 8x8
is_slippery: true
max_steps: 100
