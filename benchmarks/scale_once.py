"""Double DQN's s' scaled once for both networks (``FastDQNAgent.update_many``) against scaled by
each network's own forward: milliseconds per update of the main job's network, A/B interleaved.

    python -m benchmarks.scale_once [--batch 32] [--size 64] [--reps 12]

The fast path's ``_scales_alike`` is switched off for the "twice" blocks; everything else is the
same agent on the same minibatch (uint8 frames, 4 x size x size, small_cnn, one torch thread).
tests/test_textbook_dqn.py checks that both give the textbook agent's numbers.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import torch

from orbcatch.dqn import fast
from orbcatch.dqn.networks import small_cnn
from orbcatch.dqn.replay import ReplayBatch


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=32)
    parser.add_argument("--size", type=int, default=64)
    parser.add_argument("--reps", type=int, default=12, help="A/B blocks of 40 updates each")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    rng, n = np.random.default_rng(0), args.batch

    def frames() -> np.ndarray:
        return rng.integers(0, 256, size=(n, 4, args.size, args.size), dtype=np.uint8)

    batch = ReplayBatch(frames(), rng.integers(0, 3, n), rng.normal(size=n).astype(np.float32), frames(),
                        np.zeros(n, np.float32), np.full(n, 0.99**3, np.float32), np.ones(n, np.float32), np.arange(n))
    agent = fast.FastDQNAgent(small_cnn((4, args.size, args.size), 3), 3, lr=1e-4, double_dqn=True,
                              max_grad_norm=10.0)
    shared = fast._scales_alike
    ms: dict[str, list[float]] = {"once": [], "twice": []}
    for _ in range(args.reps):
        for mode in ms:
            fast._scales_alike = shared if mode == "once" else (lambda a, b: False)
            start = time.perf_counter()
            for _ in range(40):
                agent.update_many(batch, 1)
            ms[mode].append((time.perf_counter() - start) / 40 * 1e3)
    fast._scales_alike = shared
    print(f"load average {os.getloadavg()[0]:.1f}; small_cnn, batch {n}, 4x{args.size}x{args.size} uint8, Double DQN")
    for mode, values in ms.items():
        print(f"  s' scaled {mode:5s}: median {np.median(values):.2f} ms per update (min {min(values):.2f})")
    print(f"  twice / once = {np.median(ms['twice']) / np.median(ms['once']):.3f} (medians)")


if __name__ == "__main__":
    main()
