"""The learner cascade (lecture 000, "Learner-Cascade", "Variable Discretization", "n-Stage Learner-Cascade").

"The accuracy of positioning depends on how fine the state space is divided ... the number of states
increases with increasing fineness ... and therefore also the effort of learning." The cascade splits
the trade-off: stage ``k`` of ``n`` sees the offset to the target in bins of ``b_k = b_0 / 2^k`` (within
``+-K`` bins, the previous stage's goal region with a margin), moves in steps of ``b_k``, and hands over
when its goal bin ``(0, 0)`` is reached; the last stage's bin is the accuracy. A *single fine learner*
sees the whole window at the final resolution.

Two positioning tasks share the code (:class:`PointTask`): the gripper's centre over the object's optical
centre of gravity (cm, from the camera image of the object at a random pose), and the 2-joint arm of
``orbcatch/tabular/arm.py`` reaching a goal configuration among its obstacles (radians; a move into a
K-obstacle is refused; the accuracy is the hand's distance to the goal in the workspace). Each learner
is one-step Q-learning, reward 100 at its goal, with one of the exploration strategies of ``exploration.py``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from orbcatch.grasping.exploration import IntervalEstimate, choose
from orbcatch.grasping.partition import GOAL_REWARD
from orbcatch.grasping.qtable import DynamicQTable
from orbcatch.grasping.render import Camera, object_mask, render
from orbcatch.grasping.shapes import object_spec
from orbcatch.grasping.vision import moments
from orbcatch.tabular.arm import Arm

MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1))


@dataclass
class PointTask:
    """A 2-D offset to drive to zero: ``offset = target - position``; ``error`` maps it to the accuracy.
    ``blocked(p)``: a position the mover cannot enter (the arm's K-obstacles); such a move leaves it put."""

    window: float
    error: Callable[[np.ndarray, np.ndarray], float]  # (position, target) -> distance in the task's space
    blocked: Callable[[np.ndarray], bool] = lambda p: False
    position: np.ndarray = None  # type: ignore[assignment]
    target: np.ndarray = None  # type: ignore[assignment]

    def reset(self, rng: np.random.Generator, target: np.ndarray) -> None:
        self.target = np.asarray(target, float)
        while True:
            self.position = self.target + rng.uniform(-self.window, self.window, size=2)
            if not self.blocked(self.position):
                return

    def state(self, size: float, k: int) -> tuple[int, int]:
        d = (self.target - self.position) / size
        return (int(np.clip(np.round(d[0]), -k, k)), int(np.clip(np.round(d[1]), -k, k)))

    def move(self, a: int, step: float) -> None:
        nxt = self.position + step * np.asarray(MOVES[a], float)
        if not self.blocked(nxt):
            self.position = nxt

    def accuracy(self) -> float:
        return self.error(self.position, self.target)


def gripper_task(window: float = 8.0, obj: str = "L") -> tuple[PointTask, Callable[[np.random.Generator], np.ndarray]]:
    """The gripper over the object: the target is the optical centre of gravity the camera sees of the
    object at a random pose (cm)."""
    spec, camera = object_spec(obj), Camera(84, 36.0)

    def target(rng: np.random.Generator) -> np.ndarray:
        pose = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), float(rng.uniform(0, 2 * np.pi)))
        return moments(object_mask(render(camera, spec, pose)), camera)[0]
    return PointTask(window, lambda p, t: float(np.hypot(*(p - t)))), target


def arm_blocked(arm: Arm, p: np.ndarray) -> bool:
    """Configuration ``p`` puts a link into an obstacle (the K-obstacles of ``tabular/arm.py``, sampled
    along the links the same way) or past joint 1's limits [0, pi]."""
    if not 0.0 <= p[0] <= np.pi:
        return True
    elbow, hand = arm.joints(np.array(p[0]), np.array(p[1]))
    u = np.linspace(0, 1, 20)[:, None]
    points = np.concatenate([u * elbow, elbow + u * (hand - elbow)])
    return any(bool((np.hypot(points[:, 0] - x, points[:, 1] - y) < r).any()) for x, y, r in arm.obstacles)


def arm_task(window: float = 0.8) -> tuple[PointTask, Callable[[np.random.Generator], np.ndarray]]:
    """The 2-joint arm among its obstacles: configurations (theta_1, theta_2), accuracy = the hand's
    workspace distance to the goal configuration's."""
    arm = Arm()

    def error(p: np.ndarray, t: np.ndarray) -> float:
        return float(np.hypot(*(arm.joints(p[0], p[1])[1] - arm.joints(t[0], t[1])[1])))

    def target(rng: np.random.Generator) -> np.ndarray:
        while True:
            t = np.array([rng.uniform(0.3, 2.8), rng.uniform(-2.5, 2.5)])
            if not arm_blocked(arm, t):
                return t
    return PointTask(window, error, lambda p: arm_blocked(arm, p)), target


class Cascade:
    """``n`` stages from coarse to fine; ``n = 1`` with the finest bin is the single fine learner."""

    def __init__(self, bins: list[float], k: list[int], alpha: float, gamma: float, strategy: str,
                 epsilon: float) -> None:
        self.bins, self.k, self.alpha, self.gamma = bins, k, alpha, gamma
        self.strategy, self.epsilon = strategy, epsilon
        self.tables = [DynamicQTable(4) for _ in bins]
        self.intervals = [IntervalEstimate() for _ in bins]
        self.steps = 0  # learning effort: env steps while learning

    def run(self, task: PointTask, max_steps: int, rng: np.random.Generator, learn: bool = True) -> int:
        """Stage after stage, each until its goal bin; returns the steps used."""
        used = 0
        for q, size, k, iv in zip(self.tables, self.bins, self.k, self.intervals):
            s = task.state(size, k)
            while s != (0, 0) and used < max_steps:
                a = choose(self.strategy, q, s, rng, self.epsilon, iv) if learn else q.greedy(s, rng)
                task.move(a, size)
                s_next = task.state(size, k)
                done = s_next == (0, 0)
                if learn:
                    target = (GOAL_REWARD if done else 0.0) + (0.0 if done else self.gamma * q.max_value(s_next))
                    q.row(s)[a] += self.alpha * (target - q.value(s, a))
                    iv.observe(s, a, target)
                    self.steps += 1
                s, used = s_next, used + 1
        return used

    @property
    def n_states(self) -> int:
        return sum(q.n_states for q in self.tables)


def make_cascade(stages: int, window: float, finest: float, alpha: float, gamma: float, strategy: str,
                 epsilon: float) -> Cascade:
    """``stages`` learners with bins ``finest * 2^(stages-1) .. finest``; stage 1 covers the window."""
    bins = [finest * 2 ** (stages - 1 - i) for i in range(stages)]
    k = [int(np.ceil(window / bins[0])) + 1] + [3] * (stages - 1)
    return Cascade(bins, k, alpha, gamma, strategy, epsilon)


def evaluate(cascade: Cascade, make: Callable, starts: int, seed: int, max_steps: int) -> dict[str, float]:
    """Greedy runs from fixed starts: success (final bin reached), accuracy (mean final error), steps."""
    task, targets = make()
    errors, wins, used = [], 0, []
    for i in range(starts):
        rng = np.random.default_rng(seed + i)
        task.reset(rng, targets(rng))
        used.append(cascade.run(task, max_steps, rng, learn=False))
        errors.append(task.accuracy())
        wins += task.state(cascade.bins[-1], cascade.k[-1]) == (0, 0)
    return {"success_rate": wins / starts, "accuracy": float(np.mean(errors)), "steps": float(np.mean(used))}


def train(cascade: Cascade, make: Callable, episodes: int, seed: int, max_steps: int, eval_seed: int,
          eval_starts: int = 30, every: int = 10) -> list[dict[str, float]]:
    """Learning episodes from random starts; every ``every`` episodes a greedy evaluation (with the effort so far)."""
    task, targets = make()
    rng, curve = np.random.default_rng(seed), []
    for e in range(1, episodes + 1):
        task.reset(rng, targets(rng))
        cascade.run(task, max_steps, rng)
        if e % every == 0 or e == episodes:
            curve.append({"episode": e, "effort": cascade.steps, "states": cascade.n_states,
                          **evaluate(cascade, make, eval_starts, eval_seed, max_steps)})
    return curve


def run_cascade(env_kwargs: dict, params: dict, seed: int, eval_episodes: int, eval_seed: int):
    """``agent=grasp_cascade``: the n-stage cascade vs the single fine learner, for the gripper and the arm,
    with the chosen exploration; ``compare_exploration`` adds the other two strategies on the cascade."""
    from orbcatch.grasping.display import line_figure
    from orbcatch.grasping.outcome import Outcome

    out, rows, panels = Outcome({}), {}, []
    obj = env_kwargs.get("object", "box")
    tasks = {"gripper": (lambda: gripper_task(8.0, obj), 8.0, params["finest_cm"]),
             "arm": (arm_task, 0.8, params["finest_rad"])}
    strategies = ["greedy", "randomized", "interval"] if params["compare_exploration"] else [params["exploration"]]
    for name, (make, window, finest) in tasks.items():
        lines_acc, lines_ok = {}, {}
        variants = [(params["stages"], s) for s in strategies] + [(1, params["exploration"])]
        for stages, strategy in variants:
            label = f"{stages}-stage cascade, {strategy}" if stages > 1 else f"single fine learner, {strategy}"
            cascade = make_cascade(stages, window, finest, params["alpha"], params["gamma"], strategy, params["epsilon"])
            curve = train(cascade, make, params["episodes"], seed, params["max_steps"], eval_seed,
                          params["eval_starts"], max(1, params["episodes"] // 10))
            effort = [p["effort"] for p in curve]
            lines_acc[label] = (effort, [p["accuracy"] for p in curve])
            lines_ok[label] = (effort, [p["success_rate"] for p in curve])
            for p in curve:
                out.scalars.append((f"{name}/{label}/success_rate", p["success_rate"], p["effort"]))
            rows[f"{name}: {label}"] = {k: curve[-1][k] for k in ("success_rate", "accuracy", "steps", "effort", "states")}
        unit = "cm" if name == "gripper" else "hand distance"
        panels += [{"title": f"{name}: accuracy reached", "xlabel": "learning effort (steps)", "ylabel": unit,
                    "lines": lines_acc},
                   {"title": f"{name}: greedy success", "xlabel": "learning effort (steps)", "ylabel": "rate",
                    "lines": lines_ok}]
    out.figures["cascade"] = line_figure(panels, title="learner cascade vs single fine learner", width=4.0)
    main = rows[f"gripper: {params['stages']}-stage cascade, {params['exploration']}"]
    out.summary = {"experiment": "grasp_cascade", "return_mean": main["success_rate"], "episodes": params["eval_starts"],
                   "train_episodes": params["episodes"], "compare": rows}
    return out
