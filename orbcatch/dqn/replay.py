"""Replay memory H (lecture 002, "DQN": sample minibatches of stored transitions).

A preallocated numpy ring buffer with one column per parallel env (``n_envs``), each with
its own write pointer.  For frame-stacked pixels it stores **each frame once**
(Dopamine's layout): slot ``i`` holds only the *newest* frame of ``s_i`` plus ``a_i``,
``r_i`` and flags; the stack ``s_i = (f_{i-k+1}, ..., f_i)`` is rebuilt at sample time and
never reaches across an episode start -- frames before the start are replaced by the
first frame, exactly as ``FrameStackObservation(padding_type="reset")`` pads:
``s_i[j] = f[i - min(k - 1 - j, t_i)]`` with ``t_i`` the step within the episode.

When an episode ends, one extra slot stores the newest frame of the final state ``s_T``
(``is_transition = False``), so the bootstrap after a *truncation* has its state.  About
one frame per transition: 84x84 gray is ~7 KB, where SB3 keeps the whole stack twice.

n-step returns (Sutton & Barto, eq. 7.1) are built at sample time:
``G = sum_{j<m} gamma^j r_{i+j}`` with ``m = min(n, steps to the episode's end)``; the
bootstrap is ``gamma^m max_a Q(s_{i+m}, a)``, cut only if the episode *terminated*.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import psutil

from orbcatch.dqn.sum_tree import SumTree
from orbcatch.errors import ConfigError


class ReplayBatch(NamedTuple):
    obs: np.ndarray  # (batch, *obs_shape)
    actions: np.ndarray  # (batch,) int64
    rewards: np.ndarray  # (batch,) float32, the n-step return G
    next_obs: np.ndarray  # (batch, *obs_shape): s_{i+m}
    dones: np.ndarray  # (batch,) float32: 1 if the episode terminated within the m steps
    discounts: np.ndarray  # (batch,) float32: gamma^m
    weights: np.ndarray  # (batch,) float32: importance weights (1 without prioritized replay)
    indices: np.ndarray  # (batch,) flat slot indices, for update_priorities
    aux: np.ndarray | None = None  # (batch, aux_dim) float32: the state vector of s (aux_state.py), or None

    def split(self, n: int) -> list[ReplayBatch]:
        """``n`` equal minibatches, in order (views, no copies)."""
        return [self.minibatch(k, n) for k in range(n)]

    def minibatch(self, k: int, n: int) -> ReplayBatch:
        """The k-th of ``n`` equal minibatches (views)."""
        size = len(self.actions) // n
        return ReplayBatch(*(None if x is None else x[k * size:(k + 1) * size] for x in self))


def bytes_needed(capacity: int, obs_shape: tuple[int, ...], obs_dtype, frame_stack: int = 1,
                 prioritized: bool = False, aux_dim: int = 0) -> int:
    """Bytes the memory allocates for ``capacity`` transitions (checked before allocating)."""
    frame_shape = obs_shape[1:] if frame_stack > 1 else obs_shape
    frame = int(np.prod(frame_shape)) * np.dtype(obs_dtype).itemsize
    per_slot = frame + 8 + 4 + 4 + 8 + (32 if prioritized else 0) + 4 * aux_dim  # action, reward, flags, t, tree, aux
    return capacity * per_slot


class ReplayMemory:
    """Ring buffer of transitions with frame de-duplication, n-step returns and optional PER."""

    def __init__(self, capacity: int, obs_shape: tuple[int, ...], obs_dtype, *, n_envs: int = 1,
                 frame_stack: int = 1, n_step: int = 1, gamma: float = 0.99,
                 prioritized: bool = False, alpha: float = 0.6, seed: int = 0,
                 augment: Callable[[np.ndarray, np.random.Generator], np.ndarray] | None = None,
                 aux_dim: int = 0) -> None:
        if frame_stack > 1 and (len(obs_shape) < 2 or obs_shape[0] != frame_stack):
            raise ConfigError(f"frame_stack = {frame_stack} but observations have shape {obs_shape}; "
                             "allowed: the stack axis first, (frame_stack, H, W)")
        if n_step < 1:
            raise ConfigError(f"agent.n_step = {n_step}; allowed: an integer >= 1")
        self.k, self.n_step, self.gamma, self.n_envs = frame_stack, n_step, gamma, n_envs
        self.obs_shape, self.obs_dtype = tuple(obs_shape), np.dtype(obs_dtype)
        self.frame_shape = self.obs_shape[1:] if frame_stack > 1 else self.obs_shape
        self.cap = -(-capacity // n_envs)  # slots per column
        if self.cap <= n_step + frame_stack:
            raise ConfigError(f"agent.buffer_size = {capacity} is too small for {n_envs} env(s), "
                             f"n_step = {n_step}, frame_stack = {frame_stack}; allowed: > "
                             f"{(n_step + frame_stack) * n_envs}")
        need = bytes_needed(self.cap * n_envs, self.obs_shape, obs_dtype, frame_stack, prioritized, aux_dim)
        available = psutil.virtual_memory().available
        if need > 0.9 * available:
            raise ConfigError(f"agent.buffer_size: replay memory of {capacity:,} transitions needs {need / 2**30:.2f} GiB "
                              f"but only {available / 2**30:.2f} GiB of RAM is available; "
                              "allowed: a smaller agent.buffer_size")
        self.nbytes_planned = need
        shape = (self.cap, n_envs)
        self.frames = np.zeros(shape + self.frame_shape, dtype=obs_dtype)
        self.actions = np.zeros(shape, dtype=np.int64)
        self.rewards = np.zeros(shape, dtype=np.float32)
        self.terminated = np.zeros(shape, dtype=bool)  # the transition from slot i terminated
        self.episode_end = np.zeros(shape, dtype=bool)  # ... terminated or was truncated
        self.is_transition = np.zeros(shape, dtype=bool)  # False for final-state slots
        self.sampleable = np.zeros(shape, dtype=bool)
        self.t = np.zeros(shape, dtype=np.int64)  # step within the episode
        self.aux = np.zeros(shape + (aux_dim,), dtype=np.float32)  # a target per state (aux_state.py)
        self.aux_dim = aux_dim
        self.pos = np.zeros(n_envs, dtype=np.int64)  # next slot to write, per column
        self.written = np.zeros(n_envs, dtype=np.int64)  # slots ever written, per column
        self.ep_t = np.zeros(n_envs, dtype=np.int64)
        self.rng = np.random.default_rng(seed)
        self.tree = SumTree(self.cap * n_envs) if prioritized else None
        self.alpha, self.max_priority = alpha, 1.0
        self.augment = augment  # a transform of sampled observations (dqn/augment.py), or None

    @property
    def bytes_per_transition(self) -> float:
        return self.nbytes_planned / (self.cap * self.n_envs)

    def __len__(self) -> int:
        return int(np.minimum(self.written, self.cap).sum())

    # --- writing ------------------------------------------------------------------------
    def add(self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray, next_obs: np.ndarray,
            terminated: np.ndarray, truncated: np.ndarray, aux: np.ndarray | None = None) -> None:
        """Store one step of every env: arrays with a leading ``n_envs`` axis.

        ``next_obs`` must be the *final* observation for envs whose episode ended (with
        Gymnasium's vector envs in SAME_STEP autoreset mode: ``infos["final_obs"]``).
        ``aux``: (n_envs, aux_dim), a target that belongs to ``obs`` (memories with ``aux_dim``).
        """
        terminated = np.asarray(terminated, dtype=bool)
        end = terminated | np.asarray(truncated, dtype=bool)
        frames, next_frames = self._newest(obs), self._newest(next_obs)
        if self.aux_dim and (aux is None or np.shape(aux) != (self.n_envs, self.aux_dim)):
            raise ValueError(f"this memory stores an aux target of {self.aux_dim} per state; add() got "
                             f"{None if aux is None else np.shape(aux)}; allowed: aux of shape ({self.n_envs}, {self.aux_dim})")
        for c in range(self.n_envs):
            if self.aux_dim:
                self.aux[self.pos[c], c] = aux[c]
            self._write(c, frames[c], actions[c], rewards[c], terminated[c], end[c], True)
            self.ep_t[c] += 1
            if end[c]:  # the final state's slot, then the next episode starts at t = 0
                self._write(c, next_frames[c], 0, 0.0, False, True, False)
                self.ep_t[c] = 0

    def end_episodes(self, final_obs: np.ndarray) -> None:
        """Cut every column's episode here, as a truncation with final state ``final_obs``
        (the curriculum does this when it changes the level under the agent)."""
        frames = self._newest(final_obs)
        for c in range(self.n_envs):
            if self.written[c] > 0 and self.ep_t[c] > 0:
                self.episode_end[(self.pos[c] - 1) % self.cap, c] = True
                self._write(c, frames[c], 0, 0.0, False, True, False)
        self.ep_t[:] = 0

    def _newest(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs)
        return obs[:, -1] if self.k > 1 else obs  # (n_envs, *frame_shape)

    def _write(self, c: int, frame, action, reward, terminated, end, is_transition) -> None:
        """One slot of column ``c``.  Scalar indexing, column by column: a step of CartPole
        wrote in ~17 us this way against ~67 us with fancy indexing over the columns."""
        i = int(self.pos[c])
        self.frames[i, c] = frame
        self.actions[i, c], self.rewards[i, c] = action, reward
        self.terminated[i, c], self.episode_end[i, c] = terminated, end
        self.is_transition[i, c], self.t[i, c] = is_transition, self.ep_t[c]
        self._mark(i, c, False)  # its successor is not stored yet
        if self.k > 1 and self.written[c] >= self.cap:  # the oldest slots lost part of their history
            for back in range(1, self.k):
                self._mark((i + back) % self.cap, c, False)
        if self.written[c] >= self.n_step:  # slot i - n now has its n successors
            j = (i - self.n_step) % self.cap
            self._mark(j, c, bool(self.is_transition[j, c]))
        self.pos[c] = (i + 1) % self.cap
        self.written[c] += 1

    def _mark(self, i: int, c: int, flag: bool) -> None:
        self.sampleable[i, c] = flag
        if self.tree is not None:
            self.tree.update(np.array([i * self.n_envs + c]), np.array([self.max_priority ** self.alpha if flag else 0.0]))

    # --- sampling -----------------------------------------------------------------------
    def can_sample(self, batch_size: int) -> bool:
        return int(self.sampleable.sum()) >= batch_size

    def sample(self, batch_size: int, beta: float = 0.4) -> ReplayBatch:
        """A minibatch (with replacement): uniform, or proportional to priority^alpha
        with importance weights ``w_i = (N P(i))^-beta / max_j w_j`` (Schaul et al. 2016)."""
        if not self.sampleable.any():
            raise ValueError("replay memory holds no sampleable transition yet; "
                             "allowed: sample after agent.learning_starts steps")
        if self.tree is None:
            rows, cols = self._uniform(batch_size)
            weights = np.ones(batch_size, dtype=np.float32)
        else:
            flat = self.tree.sample(batch_size, self.rng)
            rows, cols = flat // self.n_envs, flat % self.n_envs
            p = self.tree.leaves(flat) / self.tree.total
            w = (int(self.sampleable.sum()) * p) ** (-beta)
            weights = (w / w.max()).astype(np.float32)
        return self._gather(rows, cols, weights)

    def _uniform(self, batch_size: int) -> tuple[np.ndarray, np.ndarray]:
        filled = np.minimum(self.written, self.cap)
        rows = np.empty(batch_size, dtype=np.int64)
        cols = np.empty(batch_size, dtype=np.int64)
        todo = np.arange(batch_size)
        while len(todo):  # rejection: the few non-sampleable slots are drawn again
            c = self.rng.integers(0, self.n_envs, len(todo))
            r = (self.rng.random(len(todo)) * filled[c]).astype(np.int64)
            ok = self.sampleable[r, c]
            rows[todo[ok]], cols[todo[ok]] = r[ok], c[ok]
            todo = todo[~ok]
        return rows, cols

    def _stack(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Rebuild the observations of slots (rows, cols): (batch, *obs_shape)."""
        if self.k == 1:
            return self.frames[rows, cols]
        back = np.minimum(np.arange(self.k - 1, -1, -1)[None, :], self.t[rows, cols][:, None])
        return self.frames[(rows[:, None] - back) % self.cap, cols[:, None]]  # (B, k, H, W)

    def _gather(self, rows: np.ndarray, cols: np.ndarray, weights: np.ndarray) -> ReplayBatch:
        steps = (rows[:, None] + np.arange(self.n_step)[None, :]) % self.cap  # (B, n)
        ends = self.episode_end[steps, cols[:, None]]
        included = np.ones_like(ends)
        included[:, 1:] = ~np.logical_or.accumulate(ends[:, :-1], axis=1)
        m = included.sum(axis=1)  # steps summed, 1..n
        discounts_j = self.gamma ** np.arange(self.n_step)
        returns = (self.rewards[steps, cols[:, None]] * included * discounts_j).sum(axis=1)
        last = (rows + m - 1) % self.cap
        next_rows = (rows + m) % self.cap
        obs, next_obs = self._stack(rows, cols), self._stack(next_rows, cols)
        if self.augment is not None:  # s and s' shifted independently (DrQ)
            obs, next_obs = self.augment(obs, self.rng), self.augment(next_obs, self.rng)
        return ReplayBatch(
            obs=obs,
            actions=self.actions[rows, cols],
            rewards=returns.astype(np.float32),
            next_obs=next_obs,
            dones=self.terminated[last, cols].astype(np.float32),
            discounts=(self.gamma ** m).astype(np.float32),
            weights=weights,
            indices=rows * self.n_envs + cols,
            aux=self.aux[rows, cols] if self.aux_dim else None,
        )

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray, eps: float = 1e-6) -> None:
        """p_i = |delta_i| + eps for the sampled slots (still sampleable ones only)."""
        if self.tree is None:
            return
        priorities = np.abs(np.asarray(td_errors, dtype=np.float64)) + eps
        self.max_priority = max(self.max_priority, float(priorities.max()))
        rows, cols = indices // self.n_envs, indices % self.n_envs
        keep = self.sampleable[rows, cols]
        self.tree.update(indices[keep], priorities[keep] ** self.alpha)

    # --- checkpointing ------------------------------------------------------------------
    _ARRAYS = ("frames", "actions", "rewards", "terminated", "episode_end", "is_transition",
               "sampleable", "t", "pos", "written", "ep_t")

    def state_dict(self) -> dict:
        state = {name: getattr(self, name) for name in self._ARRAYS}
        if self.aux_dim:
            state["aux"] = self.aux
        state["max_priority"] = self.max_priority
        state["rng"] = self.rng.bit_generator.state  # the sampling stream: a resume draws the same minibatches
        if self.tree is not None:
            state["tree"] = self.tree.nodes
        return state

    def load_state_dict(self, state: dict) -> None:
        for name in self._ARRAYS:
            getattr(self, name)[...] = state[name]
        if self.aux_dim:
            self.aux[...] = state["aux"]
        self.max_priority = float(state["max_priority"])
        if "rng" in state:
            self.rng.bit_generator.state = state["rng"]
        if self.tree is not None:
            self.tree.nodes[...] = state["tree"]
