"""``GraspEnv``: the slides' grasp-search model as a Gymnasium env (lecture 000, "Applied model").

An object lies on the table; the open hand hovers over it on a grid of poses *relative to the
object*. The agent moves the hand and, when it chooses, executes the grasp: the fingers close under
pymunk physics (``world.py``) and the contacts are scored (``quality.py``).

**Actions** (``Discrete``; the parallel gripper has no spread, so no actions 6, 7):

| a | barrett  | parallel |
|---|----------|----------|
| 0, 1 | x + / x - (one ``step_cm``, object frame) | same |
| 2, 3 | y + / y -                         | same |
| 4, 5 | rotate + / - (one ``360 / n_theta`` degrees) | same |
| 6, 7 | spread + / - (``n_spread`` levels over [0, 120] degrees) | grasp (6) |
| 8 | grasp (close the fingers; the episode ends) | |

**Observation** (``obs_type``): ``"grid"``: ``MultiDiscrete`` pose indices ``(ix, iy, i_theta, i_spread,
tried)`` -- the slides' state (pose of the hand to the object, spread angle, grasp tried yet);
``"state"``: the same as float32 features in [-1, 1] (``cos``/``sin`` of the angle); ``"pixels"``: the
top-down camera, ``(size, size, 3)`` uint8.

**Reward** (slide "Applied model (cont.)"): 0 for a move; for the grasp g

    r = -100 if fewer than 2 contact points,  -1 if GWS(g) = 0,  GWS(g) otherwise

with GWS the Ferrari-Canny epsilon. **Episode**: terminates after the grasp; truncation at
``max_episode_steps`` is the registered ``TimeLimit``'s. **Determinism**: ``reset(seed=...)`` draws
the start pose (and the object's angle if ``object_angle`` is None) from ``self.np_random`` only.

``trials`` counts executed grasps and ``simulations`` the physics runs: with a fixed object pose a
pose's grasp is the same every time, so the env keeps its result (``cache=True``) and a repeated
trial costs no physics; it still counts as a trial.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.grasping.hand import SPREAD_MAX, Hand, rotate
from orbcatch.grasping.render import Camera, render
from orbcatch.grasping.shapes import ObjectSpec, object_spec
from orbcatch.grasping.world import GraspResult, Physics, simulate_grasp

MISS, UNSTABLE = -100.0, -1.0


def grasp_reward(result: GraspResult) -> float:
    """The slide's ``r(s, a)`` of an executed grasp."""
    if result.n_contacts < 2:
        return MISS
    return UNSTABLE if result.quality <= 0.0 else float(result.quality)


class GraspEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 8}

    def __init__(self, object: str | ObjectSpec = "mug", hand: str = "barrett", obs_type: str = "grid",
                 step_cm: float = 2.0, n_xy: int = 3, n_theta: int = 12, n_spread: int = 3,
                 object_angle: float | None = 0.0, start: str = "random", mu: float = 0.5,
                 mu_table: float = 0.4, table_size: float = 60.0, opening: float = 9.0,
                 image_size: int = 84, cache: bool = True, render_mode: str | None = None) -> None:
        self.spec_obj = object if isinstance(object, ObjectSpec) else object_spec(object)
        self.hand = Hand(hand, opening=opening)
        if self.hand.width > table_size:
            raise ValueError(f"hand opening {self.hand.width:g} cm is wider than the table ({table_size:g} cm)")
        if obs_type not in ("grid", "state", "pixels") or start not in ("random", "centre"):
            raise ValueError(f"obs_type = {obs_type!r} / start = {start!r}: allowed grid|state|pixels, random|centre")
        self.obs_type, self.start, self.render_mode = obs_type, start, render_mode
        self.step_cm, self.n_xy, self.n_theta = step_cm, n_xy, n_theta
        self.n_spread = n_spread if hand == "barrett" else 1
        self.object_angle, self.cache = object_angle, cache
        self.physics = Physics(mu=mu, mu_table=mu_table)
        self.camera = Camera(image_size, view=min(table_size, 2 * (n_xy * step_cm + self.hand.opening + 1.5)))
        self.actions = ["x+", "x-", "y+", "y-", "rot+", "rot-"] + (["spread+", "spread-"] if hand == "barrett" else [])
        self.actions.append("grasp")
        self.action_space = gym.spaces.Discrete(len(self.actions))
        w = 2 * n_xy + 1
        if obs_type == "grid":
            self.observation_space = gym.spaces.MultiDiscrete([w, w, n_theta, self.n_spread, 2])
        elif obs_type == "state":
            self.observation_space = gym.spaces.Box(-1.0, 1.0, (6,), np.float32)
        else:
            self.observation_space = gym.spaces.Box(0, 255, (image_size, image_size, 3), np.uint8)
        self._results: dict[tuple, GraspResult] = {}
        self.trials = self.simulations = 0
        self.pose = np.zeros(4, dtype=np.int64)  # (ix, iy, i_theta, i_spread)
        self.tried, self.last, self.object_pose = 0, None, (0.0, 0.0, 0.0)

    # --- geometry -------------------------------------------------------------------------
    def spread(self) -> float:
        return 0.0 if self.n_spread == 1 else SPREAD_MAX * self.pose[3] / (self.n_spread - 1)

    def hand_pose(self) -> tuple[float, float, float]:
        """The hand's world pose: the grid pose in the object's frame."""
        ox, oy, oa = self.object_pose
        dx, dy = rotate(oa, np.array([self.pose[0], self.pose[1]], float) * self.step_cm)
        return (ox + float(dx), oy + float(dy), oa + 2 * np.pi * self.pose[2] / self.n_theta)

    def grid_state(self) -> tuple[int, ...]:
        return (int(self.pose[0] + self.n_xy), int(self.pose[1] + self.n_xy), int(self.pose[2]),
                int(self.pose[3]), int(self.tried))

    def _obs(self) -> np.ndarray:
        if self.obs_type == "grid":
            return np.array(self.grid_state(), dtype=np.int64)
        if self.obs_type == "state":
            th = 2 * np.pi * self.pose[2] / self.n_theta
            sp = self.pose[3] / max(1, self.n_spread - 1)
            return np.array([self.pose[0] / self.n_xy, self.pose[1] / self.n_xy, np.cos(th), np.sin(th),
                             2 * sp - 1, 2 * self.tried - 1], dtype=np.float32)
        return self.render_frame()

    # --- Gymnasium ------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        rng = self.np_random
        angle = float(rng.uniform(0, 2 * np.pi)) if self.object_angle is None else float(self.object_angle)
        self.object_pose = (0.0, 0.0, angle)
        if self.start == "random":
            self.pose = np.array([rng.integers(-self.n_xy, self.n_xy + 1), rng.integers(-self.n_xy, self.n_xy + 1),
                                  rng.integers(self.n_theta), rng.integers(self.n_spread)], dtype=np.int64)
        else:
            self.pose = np.zeros(4, dtype=np.int64)
        self.tried, self.last = 0, None
        return self._obs(), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict]:
        name = self.actions[int(action)]
        if name == "grasp":
            result = self.execute()
            self.tried, self.last = 1, result
            info = {"n_contacts": result.n_contacts, "quality": result.quality, "shift": result.shift,
                    "rotation": result.rotation, "net_force": result.net_force, "lift_torque": result.lift_torque,
                    "offset": result.offset,
                    "stable": result.quality > 0, "grasp": tuple(int(v) for v in self.pose)}
            return self._obs(), grasp_reward(result), True, False, info
        kind, sign = name[:-1], 1 if name[-1] == "+" else -1
        if kind == "rot":
            self.pose[2] = (self.pose[2] + sign) % self.n_theta
        elif kind == "spread":
            self.pose[3] = int(np.clip(self.pose[3] + sign, 0, self.n_spread - 1))
        else:
            i = 0 if kind == "x" else 1
            self.pose[i] = int(np.clip(self.pose[i] + sign, -self.n_xy, self.n_xy))
        return self._obs(), 0.0, False, False, {}

    def execute(self, record_every: int = 0) -> GraspResult:
        """Close the hand at the current pose (a cached result when the same grasp was simulated)."""
        key = (*self.pose.tolist(), self.object_pose)
        self.trials += 1
        if self.cache and not record_every and key in self._results:
            return self._results[key]
        self.simulations += 1
        result = simulate_grasp(self.spec_obj, self.object_pose, self.hand, self.hand_pose(), self.spread(),
                                self.physics, record_every)
        if self.cache and not record_every:
            self._results[key] = result
        return result

    def render_frame(self, fingers: list | None = None, object_pose: tuple | None = None) -> np.ndarray:
        return render(self.camera, self.spec_obj, object_pose or self.object_pose, self.hand, self.hand_pose(),
                      self.spread(), fingers)

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        if self.last is not None and self.last.frames:
            pose, fingers = self.last.frames[-1]
            return self.render_frame(fingers, pose)
        return self.render_frame()
