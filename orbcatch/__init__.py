"""orbcatch: a deep-RL training pipeline and course starter kit.

``import orbcatch`` registers ``orbcatch/OrbCatch-v0`` with Gymnasium.
"""

import gymnasium as gym

__version__ = "0.1.0"

ENV_ID = "orbcatch/OrbCatch-v0"

if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="orbcatch.envs.orb_catch:OrbCatchEnv",
                 max_episode_steps=1000)
