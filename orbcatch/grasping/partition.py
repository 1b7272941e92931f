"""Partition of DOFs (lecture 000, "Grasping with RL: Partition of DOFs" (3) and (4)) vs one learner.

* The *translation learner* sees only ``(dx, dy)`` (``PositioningTask.translation_state``) and chooses
  one of four actions (two in ``x``, two in ``y``); the *rotation learner* sees only the orientation
  error and chooses one of two (clockwise / counter-clockwise). Each state encoding holds only what
  its learner needs, so the state spaces are small.
* They are used alternately, each in long learning steps until it has reached the goal of its own
  encoding; the translation learner is run again when a rotation disturbed it, until both goals hold
  at once -- the common goal.
* The *monolithic* learner sees ``(dx, dy, dtheta)`` and chooses among all six actions.

Each learner is one-step Q-learning on a dynamic table (``qtable.py``), reward 100 on reaching its
goal and 0 otherwise (the lecture's gridworld rewards), epsilon-greedy while learning.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from orbcatch.grasping.positioning import PositioningTask
from orbcatch.grasping.qtable import DynamicQTable, State

GOAL_REWARD = 100.0


def q_update(q: DynamicQTable, s: State, a: int, r: float, s_next: State, done: bool, alpha: float,
             gamma: float) -> None:
    """``Q(s, a) <- Q(s, a) + alpha [r + gamma max_a' Q(s', a') - Q(s, a)]`` (no bootstrap at the goal)."""
    target = r + (0.0 if done else gamma * q.max_value(s_next))
    q.row(s)[a] += alpha * (target - q.value(s, a))


class Learner:
    """One Q-learner over a slice of the task: its encoding, its actions, its goal."""

    def __init__(self, encode: Callable[[PositioningTask], State], act: Callable[[PositioningTask, int], None],
                 n_actions: int, goal: Callable[[State], bool], alpha: float, gamma: float) -> None:
        self.encode, self.act, self.goal = encode, act, goal
        self.table, self.alpha, self.gamma = DynamicQTable(n_actions), alpha, gamma

    def run(self, task: PositioningTask, budget: int, epsilon: float, rng: np.random.Generator,
            learn: bool = True) -> int:
        """Act until this learner's goal holds or ``budget`` steps are used; returns the steps used."""
        s = self.encode(task)
        steps = 0
        while not self.goal(s) and steps < budget:
            a = self.table.epsilon_greedy(s, epsilon, rng) if learn else self.table.greedy(s, rng)
            self.act(task, a)
            s_next = self.encode(task)
            done = self.goal(s_next)
            if learn:
                q_update(self.table, s, a, GOAL_REWARD if done else 0.0, s_next, done, self.alpha, self.gamma)
            s, steps = s_next, steps + 1
        return steps


def learners(kind: str, alpha: float, gamma: float) -> list[Learner]:
    """``"partition"``: [translation learner, rotation learner]; ``"monolithic"``: [one learner]."""
    if kind == "partition":
        return [Learner(lambda t: t.translation_state(), lambda t, a: t.translate(a), 4, lambda s: s == (0, 0),
                        alpha, gamma),
                Learner(lambda t: t.rotation_state(), lambda t, a: t.rotate(a), 2, lambda s: s == (0,), alpha, gamma)]

    def act(t: PositioningTask, a: int) -> None:
        t.translate(a) if a < 4 else t.rotate(a - 4)
    return [Learner(lambda t: t.translation_state() + t.rotation_state(), act, 6, lambda s: s == (0, 0, 0),
                    alpha, gamma)]


def common_goal(task: PositioningTask) -> bool:
    return task.translation_state() == (0, 0) and task.rotation_state() == (0,)


def episode(team: list[Learner], task: PositioningTask, max_steps: int, epsilon: float,
            rng: np.random.Generator, learn: bool = True) -> tuple[bool, int]:
    """The alternation: each learner in turn until its goal, repeated until the common goal (or the budget)."""
    steps = 0
    while steps < max_steps and not common_goal(task):
        for learner in team:
            steps += learner.run(task, max_steps - steps, epsilon, rng, learn)
            if steps >= max_steps:
                break
    return common_goal(task), steps


def success_rate(team: list[Learner], spec, starts: int, max_steps: int, seed: int) -> tuple[float, float]:
    """The greedy team from ``starts`` fixed starts: (fraction reaching the common goal, mean steps)."""
    wins, used = 0, []
    for k in range(starts):
        task = PositioningTask(spec)
        task.reset(np.random.default_rng(seed + k))
        ok, steps = episode(team, task, max_steps, 0.0, np.random.default_rng(seed + k), learn=False)
        wins += ok
        used.append(steps)
    return wins / starts, float(np.mean(used))


def run_partition(env_kwargs: dict, params: dict, seed: int, eval_episodes: int, eval_seed: int):
    """``agent=grasp_partition``: the two learners vs the monolithic one, same starts, same budget."""
    from orbcatch.grasping.display import line_figure
    from orbcatch.grasping.hand import Hand
    from orbcatch.grasping.outcome import Outcome
    from orbcatch.grasping.shapes import object_spec

    spec = object_spec(env_kwargs.get("object", "bar"))
    episodes, max_steps, every = params["episodes"], params["max_steps"], max(1, params["episodes"] // 20)
    out, rows, curves = Outcome({}), {}, {}
    for kind in ("partition", "monolithic"):
        team, rng = learners(kind, params["alpha"], params["gamma"]), np.random.default_rng(seed)
        xs, rates, sizes, first = [], [], [], None
        for k in range(1, episodes + 1):
            task = PositioningTask(spec)
            task.reset(np.random.default_rng(seed + k))
            episode(team, task, max_steps, params["epsilon"], rng)
            if k % every == 0 or k == episodes:
                rate, _ = success_rate(team, spec, params["eval_starts"], max_steps, eval_seed)
                xs.append(k)
                rates.append(rate)
                sizes.append(sum(learner.table.n_states for learner in team))
                out.scalars += [(f"{kind}/success_rate", rate, k), (f"{kind}/states_visited", sizes[-1], k)]
                if first is None and rate >= 0.9:
                    first = k
        rate, steps = success_rate(team, spec, params["eval_starts"], max_steps, eval_seed)
        rows[kind] = {"states_visited": sizes[-1], "episodes_to_success": first, "success_rate": rate,
                      "greedy_steps": steps, "learners": len(team)}
        curves[kind] = (xs, rates, sizes, team)
    out.figures["partition"] = line_figure([
        {"title": "greedy success rate", "xlabel": "training episodes", "ylabel": "success rate",
         "lines": {k: (v[0], v[1]) for k, v in curves.items()}},
        {"title": "states visited", "xlabel": "training episodes", "ylabel": "table states",
         "lines": {k: (v[0], v[2]) for k, v in curves.items()}}],
        title=f"partition of DOFs vs one learner ({spec.name})")
    task, hand = PositioningTask(spec), Hand("parallel")
    task.reset(np.random.default_rng(eval_seed))
    team = curves["partition"][3]
    frames = [task.frame(hand)]
    for _ in range(max_steps):
        if common_goal(task):
            break
        for learner in team:
            while not learner.goal(learner.encode(task)) and len(frames) < max_steps:
                learner.act(task, learner.table.greedy(learner.encode(task), np.random.default_rng(0)))
                frames.append(task.frame(hand))
    out.frames = frames + [frames[-1]] * 6
    out.summary = {"experiment": "grasp_partition", "object": spec.name, "train_episodes": episodes,
                   "return_mean": rows["partition"]["success_rate"], "episodes": params["eval_starts"],
                   "compare": rows}
    return out
