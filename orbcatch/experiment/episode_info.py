"""One ended episode's ``info`` in the vector form that ``Run.log_episodes`` reads.

Our DQN loop gets ``infos["final_info"]`` from Gymnasium's vector env; NFQ steps a single env
and SB3 hands over one ``info`` dict per env: both go through here, so every agent logs the
same ``charts/`` tags from the same fields.
"""

from __future__ import annotations

from typing import Any

import numpy as np

KEYS = ("game_score", "catches", "misses")


def as_final_info(infos: list[dict[str, Any]]) -> tuple[dict[str, Any], np.ndarray]:
    """(final_info, mask) for ``Run.log_episodes`` from the last infos of ended episodes."""
    final: dict[str, Any] = {"episode": {"r": np.array([float(i["episode"]["r"]) for i in infos]),
                                         "l": np.array([float(i["episode"]["l"]) for i in infos])}}
    for key in KEYS:
        if infos and all(key in i for i in infos):
            final[key] = np.array([i[key] for i in infos])
    return final, np.ones(len(infos), dtype=bool)
