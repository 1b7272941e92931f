"""OrbCatch as a Gymnasium environment (see the class docstring: it is the env's manual)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from orbcatch.envs.levels import ARENA_HEIGHT, WALL_THICKNESS, LevelSpec, make_level
from orbcatch.envs.physics import BASKET_FLOOR_GAP, BASKET_HEIGHT, World
from orbcatch.envs.render import Rasteriser
from orbcatch.envs.rewards import SHAPING_TARGETS, RewardShaper, reachable_target
from orbcatch.errors import ConfigError

ACTION_NAMES = ("NOOP", "LEFT", "RIGHT")
OBS_TYPES = ("pixels", "state")
BASKET_FEATURES, ORB_FEATURES = 4, 6
ORB_VELOCITY_SCALE = 600.0
RIM_Y = BASKET_FLOOR_GAP + BASKET_HEIGHT  # top of the basket's walls
_INTEGERS = (int, np.integer)  # the fast path of the action check (Discrete.contains is slow)


class OrbCatchEnv(gym.Env):
    """
    ## Description

    A basket on the floor of a 2-D physics arena (pymunk) catches falling orbs.  Orbs
    spawn at the top, fall under gravity, bounce off walls and pegs; the basket has inertia.
    A ladder of five goal levels makes it harder: more and faster orbs, good and bad
    colours, a goal colour that changes during the episode (shown by a cue band at the top
    of the frame), pegs and a wider arena.

    ## Action Space

    `Discrete(3)`:

    | Num | Action | Effect                                                  |
    |-----|--------|---------------------------------------------------------|
    | 0   | NOOP   | the basket slows down (friction)                        |
    | 1   | LEFT   | accelerate left, up to `basket_max_speed`               |
    | 2   | RIGHT  | accelerate right, up to `basket_max_speed`              |

    ## Observation Space

    * `obs_type="pixels"` (default): `Box(0, 255, (H, W, 3), uint8)`, `obs_size=(84, 84)`.
    * `obs_type="state"`: `Box(-1, 1, (4 + 6 * state_slots,), float32)`, all entries scaled
      to [-1, 1] and clipped:

    | Index       | Observation                                               |
    |-------------|-----------------------------------------------------------|
    | 0           | basket x (2x/width - 1)                                   |
    | 1           | basket velocity / basket_max_speed                        |
    | 2           | goal colour: +1 colour 0 is good, -1 colour 1 is good     |
    | 3           | lives left / lives                                        |
    | 4 + 6k ...  | orb slot k (lowest orb first): x, y (2y/height - 1),      |
    |             | vx / 600, vy / 600, +1 good / -1 bad, active flag (1 / 0) |

    ## Rewards

    The game score: **+1** for catching a good orb, **-1** for missing a good orb (it hits
    the floor), **-1** for catching a bad orb; missing a bad orb is 0.  Shaping terms
    (`shaping={"distance": w, "backstep": w, "potential": w, "step_cost": w}`, see
    `orbcatch.envs.rewards`) are added on top.  `info` always carries the unshaped
    `game_score` (cumulative), `score` (this step), `catches`, `bad_catches`, `misses`,
    `lives`, `goal`, `level`.

    ## Starting State

    The basket rests at the centre; the first orb spawns on the first step.

    ## Episode End

    Terminates when `lives` good orbs have been missed.  Truncates after
    `max_episode_steps` (1000 by default, the registered `TimeLimit`).

    ## Arguments

    ```python
    env = gymnasium.make("orbcatch/OrbCatch-v0", level=1, obs_type="pixels",
                         obs_size=(84, 84), render_mode=None, render_size=None,
                         shaping=None, gamma=0.99, state_slots=6, shaping_target="lowest",
                         **level_fields)
    ```

    `level` is 1..5, a `LevelSpec`, or a mapping of `LevelSpec` fields (with an optional
    `base` level); extra keywords override single fields (`orb_speed=90.0`).
    `shaping_target` picks the shaping terms' target: `"lowest"` good orb or `"reachable"` (see
    `orbcatch.envs.rewards`).
    `show_goal_cue` (a level field) is `True`/`False`, or for the goal-cue test `"wrong"` (the
    band always shows the other colour) or `"frozen"` (it always shows colour 0, the goal of the
    first 150 steps); the state vector's goal entries (index 2, the orbs' good/bad flags) show
    the same lie.  With `show_goal_cue=False` on a level whose goal changes the state vector
    hides the goal as the band-less frame does: index 2 is 0 and each orb's flag is its colour
    (+1 colour 0, -1 colour 1), which is its goodness only while colour 0 is the goal.
    `"orbs"` (a diagnostic, not a game) draws each orb in colour 0 while it is good and colour 1
    while it is bad, under a band frozen at colour 0: the frame shows every orb's goodness, so
    a pixel network need not bind the band's colour to the orbs'; the state vector is the true one.
    `render_mode="rgb_array"` draws at `render_size` (default 4x the observation height,
    arena aspect ratio); `"human"` opens a pygame window.

    ## Levels

    | Level | Orbs | Bounce | Colours          | Goal cue | Pegs | Arena |
    |-------|------|--------|------------------|----------|------|-------|
    | 1     | 1    | no     | good only        | no       | no   | 1x    |
    | 2     | 3    | yes    | good only        | no       | no   | 1x    |
    | 3     | 3    | yes    | good and bad     | fixed    | no   | 1x    |
    | 4     | 3    | yes    | good and bad     | flips    | no   | 1x    |
    | 5     | 4    | yes    | good and bad     | flips    | 5    | 1.5x  |

    ## Version History

    * v0: initial release.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 20}

    def __init__(self, level: int | str | LevelSpec | Mapping[str, Any] = 1,
                 obs_type: str = "pixels", obs_size: tuple[int, int] | list[int] = (84, 84),
                 render_mode: str | None = None, render_size: tuple[int, int] | None = None,
                 shaping: Mapping[str, float] | None = None, gamma: float = 0.99,
                 state_slots: int = 6, shaping_target: str = "lowest", **level_fields: Any) -> None:
        self.spec_level = spec = make_level(level, **level_fields)
        if obs_type not in OBS_TYPES:
            raise ConfigError(f"unknown obs_type {obs_type!r}; allowed: {list(OBS_TYPES)}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"unknown render_mode {render_mode!r}; allowed: "
                             f"{self.metadata['render_modes'] + [None]}")
        obs_size = tuple(int(v) for v in obs_size)
        if len(obs_size) != 2 or min(obs_size) < 16:
            raise ConfigError(f"obs_size = {obs_size!r}; allowed: (height, width), each >= 16")
        if state_slots < spec.max_orbs:
            raise ConfigError(f"state_slots = {state_slots} is smaller than max_orbs = "
                             f"{spec.max_orbs}; allowed: >= max_orbs")
        if shaping_target not in SHAPING_TARGETS:
            raise ConfigError(f"unknown shaping_target {shaping_target!r}; allowed: {list(SHAPING_TARGETS)}")
        self.obs_type, self.render_mode, self.state_slots = obs_type, render_mode, state_slots
        self.shaping_target = shaping_target
        self.metadata = {**self.metadata, "render_fps": round(1 / (spec.physics_substeps * spec.substep_dt))}
        self.action_space = spaces.Discrete(len(ACTION_NAMES))
        if obs_type == "pixels":
            self.observation_space = spaces.Box(0, 255, (*obs_size, 3), np.uint8)
        else:
            n = BASKET_FEATURES + ORB_FEATURES * state_slots
            self.observation_space = spaces.Box(-1.0, 1.0, (n,), np.float32)
        self._obs_size = obs_size
        if render_size is None:
            h = 4 * obs_size[0]
            render_size = (h, int(round(h * spec.arena_scale)))
        self._render_size = tuple(int(v) for v in render_size)
        self._shaper = RewardShaper(shaping, gamma, spec.arena_width)
        self._obs_raster = self._render_raster = None
        self._window = None
        self.world: World | None = None

    # --- Gymnasium API ------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.world = World(self.spec_level, self.np_random)
        self._shaper.reset()
        self._steps_since_spawn = self.spec_level.spawn_interval  # spawn on the first step
        self._t = 0
        self.goal = 0
        self.lives = self.spec_level.lives
        self.game_score = self.catches = self.bad_catches = self.misses = 0
        if self.render_mode == "human":
            self.render()
        return self._observation(), self._info(0)

    def step(self, action):
        if self.world is None:
            raise RuntimeError("OrbCatchEnv.step() called before reset()")
        if not (isinstance(action, _INTEGERS) and 0 <= action < 3) and not self.action_space.contains(action):
            raise ConfigError(f"action {action!r} is not in the action space; allowed: "
                             + ", ".join(f"{i} {n}" for i, n in enumerate(ACTION_NAMES)))
        spec, world = self.spec_level, self.world
        self._maybe_spawn()
        direction = (0, -1, 1)[int(action)]
        shaped = bool(self._shaper.weights)
        x, target = world.basket_x, (self._target_x() if shaped else None)
        events = world.step(direction)
        self._t += 1
        if spec.goal_switch_interval and self._t % spec.goal_switch_interval == 0:
            self.goal = 1 - self.goal
        score = 0
        for colour in events.caught:
            if colour == self.goal:
                score, self.catches = score + 1, self.catches + 1
            else:
                score, self.bad_catches = score - 1, self.bad_catches + 1
        for colour in events.missed:
            if colour == self.goal:
                score, self.misses, self.lives = score - 1, self.misses + 1, self.lives - 1
        self.game_score += score
        terminated = self.lives <= 0
        reward = float(score)
        if shaped:
            reward += self._shaper(direction, x, world.basket_x, target, self._target_x(), terminated)
        if self.render_mode == "human":
            self.render()
        return self._observation(), reward, terminated, False, self._info(score)

    # --- the game as plain data (``orbcatch.experiment.envstate``: a resumed run stays in its episode)
    COUNTERS = ("_steps_since_spawn", "_t", "goal", "lives", "game_score", "catches", "bad_catches", "misses")

    def get_state(self) -> dict[str, Any]:
        """Counters, the RNG (shared with the world), the shaper's last move and the world."""
        if self.world is None:
            raise RuntimeError("OrbCatchEnv.get_state() called before reset()")
        return {"counters": {k: int(getattr(self, k)) for k in self.COUNTERS},
                "rng": self.np_random.bit_generator.state, "last_direction": self._shaper.last_direction,
                "world": self.world.get_state()}

    def set_state(self, state: dict[str, Any]) -> None:
        """The inverse of ``get_state`` on a reset env of the same level."""
        if self.world is None:
            raise RuntimeError("OrbCatchEnv.set_state() called before reset()")
        for k in self.COUNTERS:
            setattr(self, k, int(state["counters"][k]))
        self.np_random.bit_generator.state = state["rng"]
        self._shaper.last_direction = state["last_direction"]
        self.world.set_state(state["world"])
        self._obs_raster = self._render_raster = None

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        if self._render_raster is None:
            self._render_raster = self._raster(self._render_size)
        frame = self._draw(self._render_raster).copy()
        if self.render_mode == "human":
            from orbcatch.envs.window import show_frame  # pygame, imported lazily

            self._window = show_frame(self._window, frame, self.metadata["render_fps"])
            return None
        return frame

    @property
    def state_size(self) -> int:
        """The length of ``state_vector()`` (and of the ``obs_type="state"`` observation)."""
        return BASKET_FEATURES + ORB_FEATURES * self.state_slots

    def state_vector(self) -> np.ndarray:
        """The ``obs_type="state"`` observation of the current step, whatever ``obs_type`` is:
        the target of the pixel agent's auxiliary state prediction (``orbcatch/dqn/aux_state.py``)."""
        if self.world is None:
            raise RuntimeError("OrbCatchEnv.state_vector() called before reset()")
        return self._state_vector()

    def close(self):
        if self._window is not None:
            from orbcatch.envs.window import close_window

            close_window(self._window)
            self._window = None

    # --- helpers ------------------------------------------------------------------------
    def _maybe_spawn(self) -> None:
        spec, world = self.spec_level, self.world
        self._steps_since_spawn += 1
        if len(world.orbs) < spec.max_orbs and self._steps_since_spawn >= spec.spawn_interval:
            other = self.np_random.random() < spec.bad_orb_prob
            colour = (1 - self.goal) if other else self.goal
            world.spawn_orb(colour)
            self._steps_since_spawn = 0

    def _target_x(self) -> float | None:
        """x of the lowest orb of the good colour (the shaping terms' target), or where the first
        reachable good orb lands (``shaping_target="reachable"``, ``rewards.reachable_target``)."""
        if self.shaping_target == "reachable":
            spec, world, r = self.spec_level, self.world, self.spec_level.orb_radius
            lo, hi = r + WALL_THICKNESS / 2, world.width - r - WALL_THICKNESS / 2
            return reachable_target(world.orb_cache, self.goal, world.basket_x, spec.basket_max_speed,
                                    spec.basket_width / 2 - r, spec.gravity, RIM_Y + r, lo, hi)
        for x, _, colour, _ in self.world.orb_cache:  # sorted lowest first
            if colour == self.goal:
                return x
        return None

    def _raster(self, size: tuple[int, int]) -> Rasteriser:
        return Rasteriser(self.spec_level, self.world.width, ARENA_HEIGHT, size)

    def _shown_goal(self) -> int:
        """The goal the observation shows: the true one, or the goal-cue test's lie."""
        cue = self.spec_level.show_goal_cue
        if cue in (False, True, "orbs"):
            return self.goal
        return 1 - self.goal if cue == "wrong" else 0  # "frozen": colour 0 forever

    def _draw(self, raster: Rasteriser) -> np.ndarray:
        if self.spec_level.show_goal_cue == "orbs":  # goodness drawn on the orbs: good = colour 0
            return raster.draw(self.world.basket_x, self.world.orb_cache, 0, flip=self.goal)
        goal = self._shown_goal() if self.spec_level.show_goal_cue else None
        return raster.draw(self.world.basket_x, self.world.orb_cache, goal)

    def _observation(self) -> np.ndarray:
        if self.obs_type == "pixels":
            if self._obs_raster is None:
                self._obs_raster = self._raster(self._obs_size)
            return self._draw(self._obs_raster).copy()
        return self._state_vector()

    def _state_vector(self) -> np.ndarray:
        spec, world = self.spec_level, self.world
        v = np.zeros(BASKET_FEATURES + ORB_FEATURES * self.state_slots, dtype=np.float32)  # also for pixels
        v[0] = 2 * world.basket_x / world.width - 1
        v[1] = world.basket_vx / spec.basket_max_speed
        # Nothing shows a changing goal (no band): the vector shows what the frame shows, the
        # orbs' colours (+1 colour 0, -1 colour 1) and no goal entry (0).
        hidden = not spec.show_goal_cue and spec.goal_switch_interval > 0
        goal = 0 if hidden else self._shown_goal()
        v[2] = 0.0 if hidden else (1.0 if goal == 0 else -1.0)
        v[3] = self.lives / spec.lives
        for k, (x, y, colour, body) in enumerate(world.orb_cache[: self.state_slots]):
            i, (vx, vy) = BASKET_FEATURES + ORB_FEATURES * k, body.velocity
            v[i: i + ORB_FEATURES] = (2 * x / world.width - 1, 2 * y / world.height - 1,
                                      vx / ORB_VELOCITY_SCALE, vy / ORB_VELOCITY_SCALE,
                                      1.0 if colour == goal else -1.0, 1.0)
        return np.clip(v, -1.0, 1.0, out=v)

    def _info(self, score: int) -> dict[str, Any]:
        return {"game_score": self.game_score, "score": score, "catches": self.catches,
                "bad_catches": self.bad_catches, "misses": self.misses, "lives": self.lives,
                "goal": self.goal, "level": self.spec_level.name}
