"""``agent.family: orbcatch.irl.spec.SPEC``: how ``train.py`` reaches inverse RL.

The registry's ``AgentSpec`` lives above this package (the layers of pyproject.toml), so the
spec is duck-typed: ``registry.lookup`` takes any object with ``run(cfg, run_dir)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from orbcatch.irl.runner import run_irl


@dataclass(frozen=True)
class SystemSpec:
    run: Callable[..., dict[str, Any]]  # run(cfg, run_dir) -> eval.json's summary (its own run directory)
    check: Callable[[Any], None] | None = None


SPEC = SystemSpec(run=run_irl)
