"""Atomic checkpoints: write to a temporary file in the same folder, then ``os.replace``.

A kill during a save leaves the previous checkpoint intact (``os.replace`` is atomic on
POSIX and Windows); a half-written ``.tmp`` file is never loaded.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch

from orbcatch.errors import OrbCatchError

FORMAT = "orbcatch-checkpoint-v1"


class CheckpointError(OrbCatchError, ValueError):
    """A checkpoint that is missing, corrupt, or not an orbcatch checkpoint."""


def save_checkpoint(state: dict[str, Any], path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    torch.save({"format": FORMAT, **state}, tmp)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return path


def find_checkpoint(path: str | Path, name: str = "last.pt") -> Path:
    """A checkpoint file, or ``<run dir>/checkpoints/<name>`` for a run directory."""
    path = Path(path).expanduser()
    if path.is_dir():
        path = path / "checkpoints" / name
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist; allowed: a .pt file or a "
                              "run directory holding checkpoints/last.pt")
    return path


def load_checkpoint(path: str | Path, name: str = "last.pt") -> dict[str, Any]:
    path = find_checkpoint(path, name)
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as err:  # torch raises many kinds for a truncated or foreign file
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt or unreadable "
                              f"({type(err).__name__}); allowed: a file written by orbcatch") from err
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {str(path)!r} is not an orbcatch checkpoint "
                              f"(format {state.get('format') if isinstance(state, dict) else None!r}); "
                              f"allowed: format {FORMAT!r}")
    state["path"] = str(path)
    return state
