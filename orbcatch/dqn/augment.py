"""Random-shift augmentation of the replay minibatch (DrQ: Kostrikov, Yarats & Fergus 2021;
RAD: Laskin et al. 2020).

Each sampled image observation ``s`` (its whole frame stack alike) is padded by ``pad`` pixels,
repeating the border, and cropped back to ``H x W`` at a random offset ``(dy, dx)`` in
``{0, ..., 2 pad}^2``: the picture moved by up to ``pad`` pixels in each direction,

    aug(s)[c, y, x] = s[c, clip(y + dy - pad, 0, H - 1), clip(x + dx - pad, 0, W - 1)].

``s`` and ``s'`` of a transition are shifted independently, as DrQ with K = M = 1: the TD target
``y = r + gamma max_a' Q(aug(s'), a'; theta^-)`` and the online ``Q(aug(s), a; theta)``.  A
network that must give nearby shifts the same value cannot memorise single pixels of the few
frames it has seen, which is what DrQ found slows DQN from pixels early in training.

Only the minibatch is shifted; the replay memory keeps the frames as they were seen, and acting
and evaluation see the frames unshifted.

``keep_rows = k`` puts the top k rows back as they were after the shift: a heads-up display
that is not part of the scene.  Level 4's goal cue is a band of 2 rows at the top of an 84-pixel
frame; a crop at ``dy > pad + 1`` (3 of the 9 offsets with ``pad = 4``) cuts it off, so a third
of the shifted frames (of ``s`` and, independently, of ``s'``) show no goal at all, and the TD
target of such a frame cannot depend on the goal.  Shifting down repeats the band's edge row
(``mode="edge"``), which keeps it; only the shift up loses it.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from orbcatch.errors import ConfigError

AUGMENTS = (None, "random_shift")


def random_shift(images: np.ndarray, pad: int, rng: np.random.Generator, keep_rows: int = 0) -> np.ndarray:
    """``images`` (batch, ..., H, W), each shifted by its own random offset of up to ``pad`` pixels;
    the top ``keep_rows`` rows of each kept where they were."""
    n, h, w = images.shape[0], images.shape[-2], images.shape[-1]
    widths = [(0, 0)] * (images.ndim - 2) + [(pad, pad), (pad, pad)]
    padded = np.pad(images, widths, mode="edge")
    dy, dx = rng.integers(0, 2 * pad + 1, n), rng.integers(0, 2 * pad + 1, n)
    out = np.empty_like(images)
    for i in range(n):
        out[i] = padded[i, ..., dy[i]:dy[i] + h, dx[i]:dx[i] + w]
    if keep_rows:
        out[..., :keep_rows, :] = images[..., :keep_rows, :]
    return out


def make_augment(name: str | None, pad: int, obs_shape: tuple[int, ...], keep_rows: int = 0
                 ) -> Callable[[np.ndarray, np.random.Generator], np.ndarray] | None:
    """The configured transform of sampled observations (``agent.augment``), or None."""
    if name not in AUGMENTS:
        raise ConfigError(f"agent.augment = {name!r} is unknown; allowed: {list(AUGMENTS)}")
    if name is None:  # no shift: no rows to keep (level 4's preset keeps 2; its state-vector runs shift nothing)
        return None
    if len(obs_shape) < 3:
        raise ConfigError(f"agent.augment = {name!r} shifts images, but observations have shape "
                          f"{tuple(obs_shape)}; allowed: agent.augment=null for state vectors")
    h = obs_shape[-2]
    if not (isinstance(keep_rows, int) and not isinstance(keep_rows, bool) and 0 <= keep_rows < h):
        raise ConfigError(f"agent.augment_keep_rows = {keep_rows!r}; allowed: an integer in [0, {h - 1}] "
                          "(the top rows the shift leaves in place)")
    if not (isinstance(pad, int) and 1 <= pad < min(obs_shape[-2:])):
        raise ConfigError(f"agent.augment_pad = {pad!r}; allowed: an integer in [1, {min(obs_shape[-2:]) - 1}]")
    return lambda images, rng: random_shift(images, pad, rng, keep_rows)
