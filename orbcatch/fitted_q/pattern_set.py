"""NFQ's pattern set D (Riedmiller 2005): every transition ever seen, kept whole.

NFQ re-fits on *all* of D each iteration, so nothing is ever overwritten (no ring buffer).
States are stored once per episode step: the successor of transition ``i`` is row
``next_index[i]`` of ``states`` (the next step's state, or the episode's final state), so a
transition costs one observation, not two.
"""

from __future__ import annotations

import numpy as np


class PatternSet:
    """Growing arrays of states and transitions ``(s_i, a_i, r_i, s'_i, terminated_i)``."""

    def __init__(self, obs_shape: tuple[int, ...], obs_dtype, capacity: int = 1024) -> None:
        self.obs_shape, self.obs_dtype = tuple(obs_shape), np.dtype(obs_dtype)
        self.states = np.zeros((capacity, *self.obs_shape), dtype=self.obs_dtype)
        self.state_index = np.zeros(capacity, dtype=np.int64)  # row of s_i
        self.next_index = np.zeros(capacity, dtype=np.int64)  # row of s'_i
        self.actions = np.zeros(capacity, dtype=np.int64)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=bool)
        self.n_states, self.n = 0, 0
        self._open = False  # an episode is being written: its last state is states[n_states - 1]

    def __len__(self) -> int:
        return self.n

    @property
    def bytes_per_transition(self) -> float:
        """One observation + action, reward, flag and two indices (8 + 4 + 1 + 16 bytes)."""
        frame = int(np.prod(self.obs_shape)) * self.obs_dtype.itemsize
        return float(frame + 8 + 4 + 1 + 16)

    def _grow(self, name: str, need: int) -> None:
        arr = getattr(self, name)
        if need > len(arr):
            bigger = np.zeros((max(need, 2 * len(arr)), *arr.shape[1:]), dtype=arr.dtype)
            bigger[: len(arr)] = arr
            setattr(self, name, bigger)

    def _push_state(self, obs: np.ndarray) -> int:
        self._grow("states", self.n_states + 1)
        self.states[self.n_states] = obs
        self.n_states += 1
        return self.n_states - 1

    def add(self, obs: np.ndarray, action: int, reward: float, next_obs: np.ndarray,
            terminated: bool, episode_end: bool) -> None:
        """Store one step; ``next_obs`` is the episode's final observation when it ended."""
        i = self.n_states - 1 if self._open else self._push_state(obs)
        j = self._push_state(next_obs)
        for name in ("state_index", "next_index", "actions", "rewards", "terminated"):
            self._grow(name, self.n + 1)
        self.state_index[self.n], self.next_index[self.n] = i, j
        self.actions[self.n], self.rewards[self.n], self.terminated[self.n] = action, reward, terminated
        self.n += 1
        self._open = not episode_end

    def end_episode(self) -> None:
        """Close a partial episode (the step budget ran out): the next add starts afresh."""
        self._open = False

    def arrays(self) -> tuple[np.ndarray, ...]:
        """(s, a, r, s', terminated) views over the stored transitions."""
        n = self.n
        return (self.states[self.state_index[:n]], self.actions[:n], self.rewards[:n],
                self.states[self.next_index[:n]], self.terminated[:n])

    # --- checkpointing (run.save with checkpoint.save_replay=true) -------------------------
    def state_dict(self) -> dict:
        n, m = self.n, self.n_states
        return {"states": self.states[:m].copy(), "state_index": self.state_index[:n].copy(),
                "next_index": self.next_index[:n].copy(), "actions": self.actions[:n].copy(),
                "rewards": self.rewards[:n].copy(), "terminated": self.terminated[:n].copy()}

    def load_state_dict(self, state: dict) -> None:
        for name, value in state.items():
            self._grow(name, len(value))
            getattr(self, name)[: len(value)] = value
        self.n, self.n_states, self._open = len(state["actions"]), len(state["states"]), False
