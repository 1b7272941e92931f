"""What a run has done so far: its evaluations, best score, episodes, wall-clock, and the schedules.

The record is the part of a run that a checkpoint carries and a resume restores; it knows
nothing of agents or TensorBoard.
"""

from __future__ import annotations

import math
import time
from collections import deque
from typing import Any


class Every:
    """A schedule: due at steps n, 2n, 3n, ... (never for n = 0), starting after ``step0``."""

    def __init__(self, every: int, step0: int = 0) -> None:
        self.every = int(every)
        self.next = (step0 // self.every + 1) * self.every if self.every else math.inf

    def due(self, step: int) -> bool:
        """True once per period, when ``step`` has reached the next due step."""
        if step < self.next:
            return False
        self.next += self.every
        return True


class RunRecord:
    """History of evaluations, the best score, episodes trained, wall-clock (resumed runs add up)."""

    def __init__(self, state: dict[str, Any] | None = None) -> None:
        state = state or {}
        self.history: list[dict[str, Any]] = list(state.get("history", []))
        self.best: float = state.get("best", -math.inf)
        self.episodes: int = state.get("episodes", 0)
        self.wall_before: float = state.get("wall_seconds", 0.0)
        self.eval_seconds: float = state.get("eval_seconds", 0.0)
        self.recent_scores: deque[float] = deque(maxlen=20)
        self.start_time = time.perf_counter()

    def wall_seconds(self) -> float:
        return self.wall_before + time.perf_counter() - self.start_time

    def add_episode(self, score: float) -> None:
        self.recent_scores.append(score)
        self.episodes += 1

    def recent_score(self) -> float:
        return sum(self.recent_scores) / len(self.recent_scores) if self.recent_scores else float("nan")

    def add_evaluation(self, step: int, result: dict[str, Any], seconds: float, tags: dict[str, Any]) -> bool:
        """Append an evaluation (``seconds`` it took are kept apart from training time);
        returns True when it is the best so far."""
        self.eval_seconds += seconds
        wall = self.wall_seconds()
        self.history.append({"step": step, "wall_seconds": wall, "train_seconds": wall - self.eval_seconds,
                             "return_mean": result["return_mean"], "return_std": result["return_std"],
                             "catch_rate": result.get("catch_rate"), **tags})
        if result["return_mean"] > self.best:
            self.best = result["return_mean"]
            return True
        return False

    def steps_to_threshold(self, threshold: float | None, key: str) -> int | None:
        """The first evaluation's step whose ``key`` reached ``threshold``."""
        for entry in self.history:
            if threshold is not None and entry.get(key) is not None and entry[key] >= threshold:
                return int(entry["step"])
        return None

    def state_dict(self) -> dict[str, Any]:
        return {"history": self.history, "best": self.best, "episodes": self.episodes,
                "wall_seconds": self.wall_seconds(), "eval_seconds": self.eval_seconds}
