"""A curriculum over the goal levels: train on level k, move to level k + 1 -- the same agent,
networks, optimiser and replay memory -- once a greedy evaluation reaches a catch rate.

    python train.py experiment=curriculum            # levels 1 -> 5 from the state vector
    python train.py experiment=curriculum curriculum.promote_at=0.7 curriculum.levels=[1,3,5]
    python train.py experiment=level2_orbs      # level 2 from pixels with 1, then 2, then 3 orbs

A stage is a level number or a level mapping (``{base: 2, max_orbs: 1}``: any LevelSpec field
over a base level), so a curriculum can also grow one field of a level, such as the number of
orbs in the air.

All levels share one observation space (pixels of one size, or the state vector with a fixed
number of orb slots), so the Q-network carries over.  The whole curriculum is one run: the
level is logged as ``charts/curriculum_level`` and every evaluation records the level it was
evaluated on (``level`` in ``eval.json``'s history); a resumed run goes on at its level.

It is a hook of the run context (``orbcatch.experiment.context.Hook``): it sets the env at
the start and after each evaluation; the loop only rebuilds its envs when the env changes.
"""

from __future__ import annotations

import copy
import logging
from typing import Any

from omegaconf import DictConfig, OmegaConf, open_dict

from orbcatch.config.checks import ConfigError
from orbcatch.envs.levels import LEVELS, make_level

log = logging.getLogger("orbcatch")


class Curriculum:
    def __init__(self, cfg: DictConfig) -> None:
        c = cfg.curriculum
        self.levels = [_stage(level) for level in c.levels]
        self.promote_at = float(c.promote_at)
        bad = [level for level in self.levels if (level.get("base", 1) if isinstance(level, dict) else level) not in LEVELS]
        if not self.levels or bad:
            raise ConfigError(f"curriculum.levels = {self.levels} names unknown levels {bad}; allowed: "
                              f"{sorted(LEVELS)}, or mappings {{base: N, <LevelSpec field>: value}}")
        for i, level in enumerate(self.levels):  # every stage's fields checked before any work
            if isinstance(level, dict):
                try:
                    make_level(level)
                except ConfigError as err:
                    raise ConfigError(f"curriculum.levels[{i}]: {err}") from err
        if not 0 < self.promote_at <= 1:
            raise ConfigError(f"curriculum.promote_at = {self.promote_at} is out of range; allowed: (0, 1]")
        if cfg.env.get("family") != "orbcatch":
            raise ConfigError(f"a curriculum needs env=levelN (OrbCatch), not {cfg.env.id}")
        self.index, self.base_cfg = 0, cfg

    # --- the hook ---------------------------------------------------------------------------
    def start(self, ctx: Any) -> None:
        """The first level -- or, for a resumed run, the level of its last evaluation, one up if
        that evaluation reached ``promote_at`` (the decision the run took right after it)."""
        evaluated = [h for h in ctx.record.history if h.get("level") in self.levels]
        if evaluated:
            self.index = self.levels.index(evaluated[-1]["level"])
            self.promote(evaluated[-1], int(evaluated[-1]["step"]))
        ctx.set_env(self.config(), level=self.level)

    def after_evaluation(self, ctx: Any, result: dict[str, Any], step: int) -> None:
        if self.promote(result, step):
            ctx.set_env(self.config(), level=self.level)
        ctx.logger.scalar("charts/curriculum_level", self.base_level, step)
        ctx.logger.scalar("charts/curriculum_stage", self.index + 1, step)

    # --- the decision ------------------------------------------------------------------

    @property
    def level(self) -> int | dict[str, Any]:
        """The current stage: a level number, or a level mapping over a base level."""
        return self.levels[self.index]

    @property
    def base_level(self) -> int:
        return int(self.level.get("base", 1)) if isinstance(self.level, dict) else self.level

    def config(self) -> DictConfig:
        """The run's config with the env on the current level (all LevelSpec fields of that level)."""
        cfg = copy.deepcopy(self.base_cfg)
        with open_dict(cfg):
            cfg.env.kwargs.level = dict(self.level) if isinstance(self.level, dict) else {"base": self.level}
        return cfg

    def promote(self, result: dict[str, Any], step: int) -> bool:
        """True when the evaluation reached ``promote_at`` and a next level exists."""
        rate = result.get("catch_rate")
        if rate is None or rate < self.promote_at or self.index + 1 >= len(self.levels):
            return False
        self.index += 1
        log.info("curriculum @ %d: catch rate %.1f%% >= %.0f%%, moving to level %s", step, 100 * rate,
                 100 * self.promote_at, self.level)
        return True


def _stage(level: Any) -> int | dict[str, Any]:
    """A stage of ``curriculum.levels`` as plain data: an int, or a dict of level fields."""
    if OmegaConf.is_config(level):
        level = OmegaConf.to_container(level, resolve=True)
    if isinstance(level, dict):
        return level
    try:
        return int(level)
    except (TypeError, ValueError):
        raise ConfigError(f"curriculum.levels entry {level!r}; allowed: a level number {sorted(LEVELS)} "
                          "or a mapping {base: N, <LevelSpec field>: value}") from None
