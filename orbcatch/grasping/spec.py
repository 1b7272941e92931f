"""``agent.family: orbcatch.grasping.spec.SPEC``: how ``train.py`` reaches the grasp learners.

The registry's ``AgentSpec`` lives above this package (the layers of pyproject.toml), so the spec is
duck-typed: ``registry.lookup`` takes any object with ``run(cfg, run_dir)`` (and ``check(cfg)``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from orbcatch.grasping.runner import run_grasping, validate


@dataclass(frozen=True)
class GraspSpec:
    run: Callable[..., dict[str, Any]]  # run(cfg, run_dir) -> eval.json's summary (its own run directory)
    check: Callable[[Any], None] | None = None


def check(cfg: Any) -> None:
    """Every field of ``cfg.agent`` and ``cfg.env``, before any work (``ConfigError``: one line)."""
    validate(cfg)


SPEC = GraspSpec(run=run_grasping, check=check)
