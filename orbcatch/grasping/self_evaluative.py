"""Visually guided grasping using self-evaluative learning (lecture 000, "Visually Guided Grasping ...",
"Two approaches", "Setup", "State Encoding", "Measures for Self-Evaluation").

The parallel gripper over an object at a fixed pose (the position learner is "different for each new
object"); the state comes from the camera image (``vision.py``) at the gripper's pose:

* *global* features: ``D``, the vector from the gripper line's centre to the object's optical centre of
  gravity (its x and y components in 1 cm bins, so a move changes it predictably);
* *local* features: ``L`` (2 cm bins) and ``theta_1..4`` (each: at least 75 degrees, square enough?).

Self-evaluation after the fingers closed (no teacher):

* the *camera* (orientation learner, local criteria): the object rotated or moved while the fingers
  closed (friction turned it: misalignment) -> -1, otherwise +1;
* the *force/torque sensor* (position learner, global criteria): fewer than two contacts or an
  unbalanced grip force (an unstable grasp) -> -1; otherwise ``1 - 2 d / r``, with ``d / r`` the wrist
  torque of lifting, ``m g d``, over ``m g r`` (a suboptimal grasp off the centre of gravity earns less).

**Two learners**: the position learner (``x+-, y+-, done``) runs until it says done, then the
orientation learner (``rotate+-, grasp``) until it grasps; each is rewarded by its own measure.
**One learner**: the state holds both feature sets, the actions all of them (``x+-, y+-, rotate+-,
grasp``), the reward is the sum. Both are one-step Q-learning on dynamic tables.
"""

from __future__ import annotations

import numpy as np

from orbcatch.grasping.env import GraspEnv
from orbcatch.grasping.partition import q_update
from orbcatch.grasping.qtable import DynamicQTable
from orbcatch.grasping.render import object_mask, render
from orbcatch.grasping.vision import gripper_line_features

MOVE = {"x+": 0, "x-": 1, "y+": 2, "y-": 3, "rot+": 4, "rot-": 5}


class Senses:
    """The camera's features at every gripper pose (cached: the object lies still while positioning)."""

    def __init__(self, env: GraspEnv) -> None:
        self.env = env
        self.mask = object_mask(render(env.camera, env.spec_obj, env.object_pose))
        self.cache: dict[tuple, tuple[tuple, tuple]] = {}

    def states(self) -> tuple[tuple, tuple]:
        """(global state, local state) at the env's current pose."""
        key = tuple(int(v) for v in self.env.pose)
        if key not in self.cache:
            x, y, th = self.env.hand_pose()
            f = gripper_line_features(self.mask, self.env.camera, np.array([x, y]), th)
            centre = self.env.camera.world(*np.mean(np.nonzero(self.mask)[::-1], axis=1) + 0.5)
            d = centre - np.array([x, y])
            glob = (int(np.clip(np.round(d[0]), -6, 6)), int(np.clip(np.round(d[1]), -6, 6)))
            local = (int(np.clip(np.round(f["L"] / 2), 0, 8)),
                     *(int(f[f"theta_{i}"] >= 75.0) for i in range(1, 5)))
            self.cache[key] = (glob, local)
        return self.cache[key]

    def global_state(self) -> tuple:
        return self.states()[0]

    def local_state(self) -> tuple:
        return self.states()[1]

    def both(self) -> tuple:
        return self.states()[0] + self.states()[1]


def self_evaluation(env: GraspEnv, info: dict) -> tuple[float, float, bool]:
    """(camera reward, force/torque reward, success) of an executed grasp."""
    held = info["n_contacts"] >= 2
    still = abs(info["rotation"]) < np.radians(5.0) and info["shift"] < 1.0
    r_cam = 1.0 if held and still else -1.0
    balanced = info["net_force"] < 0.2 * env.hand.grip_force
    d_over_r = info["offset"] / env.spec_obj.radius  # lift torque m g d over m g r
    r_ft = 1.0 - 2.0 * d_over_r if held and balanced else -1.0
    return r_cam, r_ft, bool(held and still and balanced and info["quality"] > 0 and d_over_r < 0.25)


class SelfEvaluativeGrasping:
    """``two=True``: the position and the orientation learner; ``False``: one learner on both feature sets."""

    def __init__(self, env: GraspEnv, two: bool, alpha: float, gamma: float) -> None:
        self.env, self.two, self.alpha, self.gamma = env, two, alpha, gamma
        self.senses = Senses(env)
        if two:
            self.position = DynamicQTable(5)      # x+, x-, y+, y-, done
            self.orientation = DynamicQTable(3)   # rot+, rot-, grasp
        else:
            self.single = DynamicQTable(7)        # x+, x-, y+, y-, rot+, rot-, grasp

    def tables(self) -> list[DynamicQTable]:
        return [self.position, self.orientation] if self.two else [self.single]

    def _phase(self, q: DynamicQTable, encode, moves: list[str], budget: int, epsilon: float,
               rng: np.random.Generator, learn: bool) -> tuple[tuple | None, int]:
        """Act with ``q`` until it picks its last action (done / grasp); returns (that state, steps)."""
        s = encode()
        for step in range(budget):
            a = q.epsilon_greedy(s, epsilon, rng) if learn else q.greedy(s, rng)
            if a == len(moves):
                return s, step + 1
            self.env.step(MOVE[moves[a]])
            s_next = encode()
            if learn:
                q_update(q, s, a, 0.0, s_next, False, self.alpha, self.gamma)
            s = s_next
        return None, budget

    def episode(self, seed: int, max_steps: int, epsilon: float, rng: np.random.Generator,
                learn: bool = True) -> dict:
        """One grasp attempt from the start pose of ``reset(seed)``; the self-evaluation's verdict."""
        self.env.reset(seed=seed)
        senses = self.senses
        if self.two:
            s_pos, used = self._phase(self.position, senses.global_state, ["x+", "x-", "y+", "y-"], max_steps // 2,
                                      epsilon, rng, learn)
            s_ori, used2 = self._phase(self.orientation, senses.local_state, ["rot+", "rot-"], max_steps - used,
                                       epsilon, rng, learn)
            if s_ori is None:
                return {"grasped": False, "success": False, "steps": used + used2}
            info = self.env.step(self.env.actions.index("grasp"))[4]
            r_cam, r_ft, success = self_evaluation(self.env, info)
            if learn:
                if s_pos is not None:
                    q_update(self.position, s_pos, 4, r_ft, s_pos, True, self.alpha, self.gamma)
                q_update(self.orientation, s_ori, 2, r_cam, s_ori, True, self.alpha, self.gamma)
            return {"grasped": True, "success": success, "steps": used + used2, "r_cam": r_cam, "r_ft": r_ft}
        s, used = self._phase(self.single, senses.both, ["x+", "x-", "y+", "y-", "rot+", "rot-"], max_steps, epsilon,
                              rng, learn)
        if s is None:
            return {"grasped": False, "success": False, "steps": used}
        info = self.env.step(self.env.actions.index("grasp"))[4]
        r_cam, r_ft, success = self_evaluation(self.env, info)
        if learn:
            q_update(self.single, s, 6, r_cam + r_ft, s, True, self.alpha, self.gamma)
        return {"grasped": True, "success": success, "steps": used, "r_cam": r_cam, "r_ft": r_ft}

    def success_rate(self, starts: int, seed: int, max_steps: int) -> float:
        rng = np.random.default_rng(seed)
        return float(np.mean([self.episode(seed + k, max_steps, 0.0, rng, learn=False)["success"]
                              for k in range(starts)]))


def run_self_evaluative(env_kwargs: dict, params: dict, seed: int, eval_episodes: int, eval_seed: int):
    """``agent=grasp_self_evaluative``: one learner vs two learners on the same object and starts.

    Always the parallel gripper with 1 cm steps (the slides' setting), whatever ``env.hand`` and
    ``env.step_cm`` say; the object, ``n_xy``, ``n_theta`` and the materials come from the env config."""
    from orbcatch.grasping.display import closing_frames, line_figure
    from orbcatch.grasping.outcome import Outcome

    kwargs = {**env_kwargs, "hand": "parallel", "step_cm": 1.0, "n_xy": env_kwargs.get("n_xy", 5),
              "n_theta": env_kwargs.get("n_theta", 18)}
    out, rows, curves, last = Outcome({}), {}, {}, None
    every = max(1, params["episodes"] // 15)
    for label, two in (("two learners", True), ("one learner", False)):
        env = GraspEnv(**kwargs)
        learner, rng = SelfEvaluativeGrasping(env, two, params["alpha"], params["gamma"]), np.random.default_rng(seed)
        xs, rates, sizes, first = [], [], [], None
        for k in range(1, params["episodes"] + 1):
            learner.episode(seed + k, params["max_steps"], params["epsilon"], rng)
            if k % every == 0 or k == params["episodes"]:
                rate = learner.success_rate(params["eval_starts"], eval_seed, params["max_steps"])
                xs.append(k)
                rates.append(rate)
                sizes.append(sum(q.n_states for q in learner.tables()))
                out.scalars += [(f"{label}/success_rate", rate, k), (f"{label}/states_visited", sizes[-1], k)]
                first = k if first is None and rate >= 0.9 else first
        rows[label] = {"success_rate": rates[-1], "episodes_to_90pct": first, "states_visited": sizes[-1],
                       "grasp_simulations": env.simulations}
        curves[label] = (xs, rates, sizes)
        if two:
            last = learner
    out.figures["self_evaluative"] = line_figure([
        {"title": "greedy success (self-evaluated)", "xlabel": "training episodes", "ylabel": "success rate",
         "lines": {k: (v[0], v[1]) for k, v in curves.items()}},
        {"title": "states visited", "xlabel": "training episodes", "ylabel": "table states",
         "lines": {k: (v[0], v[2]) for k, v in curves.items()}}],
        title=f"self-evaluative grasping of the {kwargs.get('object', 'mug')}: one vs two learners")
    poses = []
    for k in range(3):  # the two learners' greedy grasps from three evaluation starts
        last.episode(eval_seed + k, params["max_steps"], 0.0, np.random.default_rng(0), learn=False)
        poses.append(tuple(int(v) for v in last.env.pose))
    out.frames = closing_frames(last.env, poses)
    out.summary = {"experiment": "grasp_self_evaluative", "return_mean": rows["two learners"]["success_rate"],
                   "episodes": params["eval_starts"], "train_episodes": params["episodes"], "compare": rows}
    return out
