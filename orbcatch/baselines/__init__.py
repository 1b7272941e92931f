"""Baselines from libraries, run on our pipeline like for like: stable-baselines3 DQN."""
