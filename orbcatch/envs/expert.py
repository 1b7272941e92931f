"""A scripted expert for OrbCatch that reads the true world state: the ladder's upper reference.

It plays by *model-predictive control* on a model of the game that it knows exactly:

1. **Predict** where and when each orb in the air reaches the basket's rim (``predict_landings``):
   the same semi-implicit Euler steps as pymunk (position with the old velocity, then
   gravity), reflections off walls and ceiling with pymunk's combined elasticity
   ``e_orb * e_wall = e**2``, and off pegs (reflected normal velocity, circle-circle contact).
   Orb-orb collisions and rim bounces are *not* predicted; the prediction is re-done at every
   decision, so they only cost what happens before the next decision.
2. **Judge** each orb by the colour that will be good *when it lands*: the expert reads the
   goal and the clock (``goal_switch_interval``), so on level 4 it follows the cue ahead of the
   flip; ``foresee_flips=False`` makes it follow only the cue shown now.
3. **Plan**: candidate plans are "catch good orb i, then each later good orb that the basket can
   still reach at top speed", plus "stay" and "dodge the next bad orb".  Each plan is tried
   with each first action (held for ``frame_skip`` env steps, as the agent holds it) and then a
   tracking controller; the exact basket dynamics (``World.step``) are rolled out and the
   predicted game score (+1 good caught, -1 good missed, -1 bad caught, discounted by 0.98 per
   step) picks the first action.

The random agent (``random_policy``), ``evaluate_policy`` (the evaluation protocol of
``eval.json`` for a fixed policy: seeds ``seed, seed + 1, ...``, 1000 env steps) and
``expert_trajectories`` (states, actions, frames, rewards for imitation / inverse RL) live here
too, so that every table compares the learned agents with the same episodes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import gymnasium as gym
import numpy as np

import orbcatch  # noqa: F401  (registers orbcatch/OrbCatch-v0)
from orbcatch.envs.physics import BASKET_FLOOR_GAP, BASKET_HEIGHT, WALL_THICKNESS
from orbcatch.errors import ConfigError

ENV_ID = "orbcatch/OrbCatch-v0"
RIM_Y = BASKET_FLOOR_GAP + BASKET_HEIGHT  # top of the basket's side walls
CATCH_SLACK, DANGER_SLACK = 21.0, 50.0  # |orb x - basket x| for a sure catch / a possible one
DISCOUNT = 0.98
Landing = tuple[int, float, int]  # (env steps from now, x at the rim, colour)


def predict_landings(env: gym.Env, horizon: int = 90) -> list[Landing]:
    """(steps, x, colour) of every orb that will fall to the rim height within ``horizon`` steps."""
    core = env.unwrapped
    spec, world = core.spec_level, core.world
    g, dt, e = spec.gravity, spec.substep_dt, spec.elasticity ** 2
    r, lo, hi = spec.orb_radius, spec.orb_radius + WALL_THICKNESS / 2, world.width - spec.orb_radius - WALL_THICKNESS / 2
    top, land_y = world.height - WALL_THICKNESS / 2 - r, RIM_Y + r - 5.0
    pegs = [(px * world.width, py * world.height, pr + r) for px, py, pr in spec.obstacles]
    out = []
    for x, y, colour, body in world.orb_cache:
        vx, vy = body.velocity
        for sub in range(horizon * spec.physics_substeps):
            x, y, vy = x + vx * dt, y + vy * dt, vy - g * dt
            if x < lo or x > hi:
                x, vx = (2 * lo - x, -vx * e) if x < lo else (2 * hi - x, -vx * e)
            if y > top:
                y, vy = 2 * top - y, -vy * e
            for px, py, reach in pegs:
                dx, dy = x - px, y - py
                d2 = dx * dx + dy * dy
                if d2 < reach * reach:
                    d = max(d2 ** 0.5, 1e-6)
                    nx, ny = dx / d, dy / d
                    vn = vx * nx + vy * ny
                    if vn < 0:
                        vx, vy = vx - (1 + e) * vn * nx, vy - (1 + e) * vn * ny
                    x, y = px + nx * reach, py + ny * reach
            if y <= land_y:
                out.append((sub // spec.physics_substeps + 1, x, colour))
                break
    return out


class ScriptedExpert:
    """``expert(env) -> action`` for the raw (unwrapped-readable) env, one call per decision.

    ``frame_skip``: how many env steps each action will be held (4 = the agent's control rate).
    """

    def __init__(self, frame_skip: int = 4, foresee_flips: bool = True, horizon: int = 90) -> None:
        self.k, self.foresee_flips, self.horizon = int(frame_skip), foresee_flips, horizon

    def __call__(self, env: gym.Env) -> int:
        core = env.unwrapped
        spec, world = core.spec_level, core.world
        if world is None or not world.orb_cache:
            return self._track(world.basket_x, world.basket_vx, world.width / 2, spec, world)
        events = []
        for steps, x, colour in predict_landings(env, self.horizon):
            events.append((steps, x, colour == self._goal_at(core, steps)))
        events.sort()
        lo, hi = self._range(spec, world)
        plans: list[list[tuple[int, float]]] = [[]]
        good = [(s, x) for s, x, ok in events if ok]
        for i in range(len(good)):  # catch good[i], then every later one still reachable
            chain, (t, x) = [good[i]], good[i]
            for s2, x2 in good[i + 1:]:
                if abs(x2 - x) <= spec.basket_max_speed * spec.physics_substeps * spec.substep_dt * (s2 - t):
                    chain.append((s2, x2))
                    t, x = s2, x2
            plans.append([(s, min(max(px, lo), hi)) for s, px in chain])
        bad = [(s, x) for s, x, ok in events if not ok]
        if bad:
            s, x = bad[0]
            plans += [[(s, min(max(x + d, lo), hi))] for d in (-2 * DANGER_SLACK, 2 * DANGER_SLACK)]
        best, best_value = 0, -np.inf
        for plan in plans:
            for first in (0, 1, 2):
                value = self._rollout(world.basket_x, world.basket_vx, first, plan, events, spec, world)
                if value > best_value + 1e-9:
                    best, best_value = first, value
        return best

    # --- the model ----------------------------------------------------------------------
    def _goal_at(self, core: Any, steps: int) -> int:
        interval = core.spec_level.goal_switch_interval
        if not (self.foresee_flips and interval):
            return core.goal
        flips = (core._t + steps) // interval - core._t // interval
        return core.goal ^ (flips & 1)

    @staticmethod
    def _range(spec: Any, world: Any) -> tuple[float, float]:
        return world._basket_range

    @staticmethod
    def _move(x: float, v: float, d: int, spec: Any, lo: float, hi: float) -> tuple[float, float]:
        """One env step of the basket, as ``World.step``."""
        dt = spec.physics_substeps * spec.substep_dt
        if d:
            v = min(max(v + d * spec.basket_accel * dt, -spec.basket_max_speed), spec.basket_max_speed)
        else:
            v *= 1.0 - spec.basket_friction
        x2 = x + v * dt
        if not lo <= x2 <= hi:
            return min(max(x2, lo), hi), 0.0
        return x2, v

    def _track(self, x: float, v: float, target: float, spec: Any, world: Any) -> int:
        """The action whose rest point (held k steps, then NOOP) is nearest to ``target``."""
        lo, hi = self._range(spec, world)
        f, dt = spec.basket_friction, spec.physics_substeps * spec.substep_dt
        best, best_err = 0, np.inf
        for a in (0, 1, 2):
            xa, va = x, v
            for _ in range(self.k):
                xa, va = self._move(xa, va, (0, -1, 1)[a], spec, lo, hi)
            rest = min(max(xa + va * dt * (1 - f) / max(f, 1e-3), lo), hi)
            err = abs(rest - target) + (0.5 if a else 0.0)  # NOOP wins ties
            if err < best_err:
                best, best_err = a, err
        return best

    def _rollout(self, x: float, v: float, first: int, plan: list[tuple[int, float]],
                 events: list[tuple[int, float, bool]], spec: Any, world: Any) -> float:
        """Predicted discounted game score of holding ``first``, then tracking ``plan``."""
        lo, hi = self._range(spec, world)
        horizon = max((s for s, _, _ in events), default=self.k)
        value, i, a, targets = 0.0, 0, first, list(plan)
        for s in range(1, horizon + 1):
            while targets and targets[0][0] < s:
                targets.pop(0)
            if s > self.k and (s - 1) % self.k == 0:
                a = self._track(x, v, targets[0][1] if targets else x, spec, world)
            x, v = self._move(x, v, (0, -1, 1)[a], spec, lo, hi)
            while i < len(events) and events[i][0] == s:
                _, ox, ok = events[i]
                dx = abs(ox - x)
                if ok:
                    value += DISCOUNT ** s * (1.0 if dx <= CATCH_SLACK else -1.0 if dx >= DANGER_SLACK else -0.5)
                elif dx < DANGER_SLACK:
                    value -= DISCOUNT ** s
                i += 1
        if plan:
            value -= 1e-3 * abs(plan[0][1] - x) / world.width
        return value


# --- fixed-policy evaluation and trajectories -------------------------------------------------
def random_policy(seed: int) -> Callable[[gym.Env], int]:
    """Uniform random actions from its own generator (one draw per decision)."""
    rng = np.random.default_rng(seed)
    return lambda env: int(rng.integers(3))


def make_policy(name: str, seed: int = 0, frame_skip: int = 4) -> Callable[[gym.Env], int]:
    """``"expert"``, ``"expert_cue"`` (follows only the cue shown now), ``"random"`` or ``"noop"``."""
    if name == "expert":
        return ScriptedExpert(frame_skip)
    if name == "expert_cue":
        return ScriptedExpert(frame_skip, foresee_flips=False)
    if name == "random":
        return random_policy(seed)
    if name == "noop":
        return lambda env: 0
    raise ConfigError(f"unknown policy {name!r}; allowed: expert, expert_cue, random, noop")


def play_episode(env: gym.Env, policy: Callable[[gym.Env], int], seed: int, frame_skip: int = 4,
                 record: bool = False) -> dict[str, Any]:
    """One episode; each decision is held ``frame_skip`` env steps (as MaxAndSkipObservation)."""
    obs, info = env.reset(seed=seed)
    states, actions, frames, rewards, done = [], [], [], [], False
    while not done:
        action = policy(env)
        for _ in range(frame_skip):
            if record:
                states.append(env.unwrapped._state_vector())
                frames.append(obs)
                actions.append(action)
            obs, reward, terminated, truncated, info = env.step(action)
            if record:
                rewards.append(reward)
            done = terminated or truncated
            if done:
                break
    out = {k: int(info[k]) for k in ("game_score", "catches", "misses", "bad_catches")}
    out["length"] = env.unwrapped._t
    if record:
        out.update(states=np.asarray(states, np.float32), actions=np.asarray(actions, np.int64),
                   frames=np.asarray(frames), rewards=np.asarray(rewards, np.float32))
    return out


def evaluate_policy(name: str, level: Any = 1, episodes: int = 10, seed: int = 1_000_000,
                    frame_skip: int = 4, max_episode_steps: int = 1000,
                    env_kwargs: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The figures of ``eval.json`` for a fixed policy on seeds ``seed, seed + 1, ...``.

    Adds ``bad_catches`` and ``bad_share`` (bad orbs among all caught orbs).
    """
    env = gym.make(ENV_ID, level=level, obs_type="state", max_episode_steps=max_episode_steps,
                   **dict(env_kwargs or {}))
    results = [play_episode(env, make_policy(name, seed + i, frame_skip), seed + i, frame_skip)
               for i in range(episodes)]
    env.close()
    scores = [float(r["game_score"]) for r in results]
    catches, misses, bad = (sum(r[k] for r in results) for k in ("catches", "misses", "bad_catches"))
    return {"policy": name, "episodes": episodes, "seed": seed, "scores": scores,
            "return_mean": float(np.mean(scores)), "return_std": float(np.std(scores)),
            "catches": catches, "misses": misses, "bad_catches": bad,
            "catch_rate": catches / max(catches + misses, 1),
            "bad_share": bad / max(catches + bad, 1)}


def expert_trajectories(level: Any = 1, episodes: int = 1, seed: int = 0, frame_skip: int = 1,
                        obs_size: tuple[int, int] = (84, 84), max_episode_steps: int = 1000,
                        **env_kwargs: Any) -> list[dict[str, Any]]:
    """Expert demonstrations, one dict per episode, aligned per env step ``t``:

    ``states[t]`` (the env's state vector, layout in OrbCatchEnv's docstring), ``frames[t]``
    (the (H, W, 3) uint8 pixel observation seen before acting), ``actions[t]``, ``rewards[t]``,
    and the episode's ``game_score``, ``catches``, ``misses``, ``bad_catches``, ``length``.
    """
    env = gym.make(ENV_ID, level=level, obs_type="pixels", obs_size=obs_size,
                   max_episode_steps=max_episode_steps, **env_kwargs)
    expert = ScriptedExpert(frame_skip)
    out = [play_episode(env, expert, seed + i, frame_skip, record=True) for i in range(episodes)]
    env.close()
    return out
