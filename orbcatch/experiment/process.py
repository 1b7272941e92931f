"""Process-wide settings of a run, applied once before anything is built."""

from __future__ import annotations

import torch
from omegaconf import DictConfig

from orbcatch.experiment.allocator import keep_heap


def configure_process(cfg: DictConfig) -> None:
    """torch's thread count (``torch_threads``; 0: torch's default) and glibc's heap (``keep_heap``)."""
    if cfg.get("torch_threads"):
        torch.set_num_threads(int(cfg.torch_threads))
    if cfg.get("keep_heap", True):
        keep_heap()  # freed memory stays for the next update (orbcatch/experiment/allocator.py)
