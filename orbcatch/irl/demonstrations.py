"""Expert demonstrations: trajectories of (state, action) pairs, recorded on one named world.

Inverse RL starts from the expert's behaviour, not from its reward (lecture 002, Part III: "find the
reward function R that explains the expert behaviour").  Here the expert is the optimal policy of
the world's true reward (value iteration on the known model); :func:`record` samples its
trajectories on the world's Gymnasium env, so the demonstrations are what an observer would see.

A file of demonstrations (``save`` / ``load``, numpy ``.npz``) carries the world it was recorded on
(name, number of states and actions), so that it is refused on another world with one line
(:func:`check_matches`) before any learning starts.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from orbcatch.errors import ConfigError


@dataclass
class Demonstrations:
    """``trajectories[i] = (states, actions)``: ``states`` has one more entry than ``actions``
    (the state reached after the last action, terminal or where the episode was cut)."""

    world: str
    n_states: int
    n_actions: int
    trajectories: list[tuple[np.ndarray, np.ndarray]]

    def __len__(self) -> int:
        return len(self.trajectories)

    def first(self, n: int) -> Demonstrations:
        """The first ``n`` trajectories (the learning curve's x axis)."""
        return Demonstrations(self.world, self.n_states, self.n_actions, self.trajectories[:n])

    def state_action_counts(self) -> np.ndarray:
        """(S, A): how often the expert took a in s."""
        counts = np.zeros((self.n_states, self.n_actions))
        for states, actions in self.trajectories:
            np.add.at(counts, (states[:-1], actions), 1.0)
        return counts

    def policy_estimate(self) -> tuple[np.ndarray, np.ndarray]:
        """The expert's most frequent action per state, (S,), and which states were visited, (S,) bool."""
        counts = self.state_action_counts()
        return counts.argmax(axis=1), counts.sum(axis=1) > 0


def record(env, policy: np.ndarray, n: int, seed: int, world: str, max_steps: int) -> Demonstrations:
    """``n`` episodes of the deterministic ``policy`` (S,) on ``env``, seeds ``seed, seed + 1, ...``."""
    S, A = int(env.observation_space.n), int(env.action_space.n)
    trajectories = []
    for i in range(n):
        s, _ = env.reset(seed=seed + i)
        states, actions = [int(s)], []
        for _ in range(max_steps):
            a = int(policy[s])
            s, _, terminated, truncated, _ = env.step(a)
            states.append(int(s))
            actions.append(a)
            if terminated or truncated:
                break
        trajectories.append((np.asarray(states, np.int64), np.asarray(actions, np.int64)))
    return Demonstrations(world, S, A, trajectories)


def save(demos: Demonstrations, path: str | Path) -> None:
    """One ``.npz``: the world's name and sizes, all states and actions, and where each trajectory ends."""
    states = np.concatenate([s for s, _ in demos.trajectories]) if len(demos) else np.zeros(0, np.int64)
    actions = np.concatenate([a for _, a in demos.trajectories]) if len(demos) else np.zeros(0, np.int64)
    np.savez(path, world=demos.world, n_states=demos.n_states, n_actions=demos.n_actions, states=states,
             actions=actions, lengths=np.asarray([len(a) for _, a in demos.trajectories], np.int64))


def load(path: str | Path, key: str = "env.demonstrations_file") -> Demonstrations:
    """The demonstrations of a ``save``d file; a missing or foreign file is one ``ConfigError`` line."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{key} = {str(path)!r}: no such file; allowed: a .npz written by "
                          "orbcatch.irl.demonstrations.save (or null to record them)")
    try:
        with np.load(path, allow_pickle=False) as data:
            world, S, A = str(data["world"]), int(data["n_states"]), int(data["n_actions"])
            states, actions, lengths = data["states"], data["actions"], data["lengths"]
    except (KeyError, ValueError, OSError) as err:
        raise ConfigError(f"{key} = {str(path)!r} is not a demonstrations file ({err}); allowed: a .npz "
                          "written by orbcatch.irl.demonstrations.save") from err
    trajectories, s0, a0 = [], 0, 0
    for length in lengths.tolist():
        trajectories.append((states[s0:s0 + length + 1], actions[a0:a0 + length]))
        s0, a0 = s0 + length + 1, a0 + length
    return Demonstrations(world, S, A, trajectories)


def check_matches(demos: Demonstrations, world: str, n_states: int, n_actions: int,
                  key: str = "env.demonstrations_file") -> None:
    """Demonstrations recorded on another world, or none at all, are refused in one line."""
    if len(demos) == 0:
        raise ConfigError(f"{key}: holds no demonstrations (0 trajectories); allowed: at least one trajectory")
    if (demos.world, demos.n_states, demos.n_actions) != (world, n_states, n_actions):
        raise ConfigError(f"{key}: demonstrations from world {demos.world!r} ({demos.n_states} states, "
                          f"{demos.n_actions} actions), but env.id = {world!r} has {n_states} states and "
                          f"{n_actions} actions; allowed: demonstrations recorded on {world!r}")
    for states, actions in demos.trajectories:
        if len(actions) == 0 or states.min() < 0 or states.max() >= n_states or actions.min() < 0 \
                or actions.max() >= n_actions:
            raise ConfigError(f"{key}: a trajectory is empty or has a state outside 0..{n_states - 1} or an "
                              f"action outside 0..{n_actions - 1}; allowed: trajectories of {world!r}")
