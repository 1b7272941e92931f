"""``agent.family: orbcatch.backgammon.spec.SPEC``: how ``train.py`` reaches TD-Gammon.

The registry's ``AgentSpec`` lives above this package (the layers of pyproject.toml), so the
spec is duck-typed: ``registry.lookup`` takes any object with ``run(cfg, run_dir)`` (and ``check``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from orbcatch.backgammon.runner import check, run_td_gammon


@dataclass(frozen=True)
class SystemSpec:
    run: Callable[..., dict[str, Any]]  # run(cfg, run_dir) -> eval.json's summary (its own run directory)
    check: Callable[[Any], Any] | None = None


SPEC = SystemSpec(run=run_td_gammon, check=check)
