"""The OrbCatch game: physics, levels, rewards, rasteriser and the Gymnasium env."""

from orbcatch.envs.levels import LEVELS, LevelSpec, make_level
from orbcatch.envs.orb_catch import ACTION_NAMES, OrbCatchEnv

__all__ = ["ACTION_NAMES", "LEVELS", "LevelSpec", "OrbCatchEnv", "make_level"]
