"""Safe, atomic, checksummed checkpoints.

The file: one header line ``ORBCATCH-CHECKPOINT v2 sha256=<hex>\\n``, then a ``torch.save``
payload that holds only tensors, plain containers (dict, list, tuple), numbers, strings, bools
and None.  It is read back with ``torch.load(weights_only=True)``, which builds no other
object and so runs no code of the file's choosing; numpy arrays travel as their bytes
(``{"__ndarray__": uint8 tensor, "dtype", "shape"}``), RNG states as the plain data they are.
The checksum over the payload refuses a corrupted file in one line.  The config a checkpoint
carries is checked before anything is built from it (``orbcatch.config.checks.check_targets``:
only the project's own ``_target_``s, or ones the user trusts).

Writes go to a temporary file in the same folder, then ``os.replace``: a kill during a save
leaves the previous checkpoint intact; a full disk or an unwritable folder is one line naming
the path and the last good checkpoint (``RunDirError``).
"""

from __future__ import annotations

import errno
import hashlib
import io
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import torch

from orbcatch.config.checks import check_targets
from orbcatch.errors import CheckpointError, RunDirError

FORMAT = "orbcatch-checkpoint-v2"
OLD_FORMAT = "orbcatch-checkpoint-v1"
MAGIC = b"ORBCATCH-CHECKPOINT v2 sha256="
HEADER_BYTES = len(MAGIC) + 64 + 1

__all__ = ["FORMAT", "CheckpointError", "find_checkpoint", "from_plain", "load_checkpoint", "save_checkpoint",
           "to_plain"]


# --- plain data -------------------------------------------------------------------------
def to_plain(obj: Any) -> Any:
    """``obj`` with numpy arrays and scalars, bytes and OrderedDicts made weights_only-safe."""
    if isinstance(obj, torch.Tensor):
        return obj.detach().cpu()
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind not in "biuf":
            raise TypeError(f"a checkpoint cannot hold a numpy array of dtype {obj.dtype}")
        flat = np.ascontiguousarray(obj).reshape(-1).view(np.uint8)
        return {"__ndarray__": torch.from_numpy(flat), "dtype": obj.dtype.str, "shape": list(obj.shape)}
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, (bytes, bytearray)):
        return {"__bytes__": torch.frombuffer(bytearray(obj), dtype=torch.uint8) if obj else torch.zeros(0, dtype=torch.uint8)}
    if isinstance(obj, dict):
        return {k: to_plain(v) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return tuple(to_plain(v) for v in obj)
    if isinstance(obj, list):
        return [to_plain(v) for v in obj]
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    raise TypeError(f"a checkpoint holds plain data only, not {type(obj).__module__}.{type(obj).__qualname__}")


def from_plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        if "__ndarray__" in obj:
            return obj["__ndarray__"].numpy().view(np.dtype(obj["dtype"])).reshape(obj["shape"])
        if "__bytes__" in obj:
            return obj["__bytes__"].numpy().tobytes()
        return {k: from_plain(v) for k, v in obj.items()}
    if isinstance(obj, tuple):
        return tuple(from_plain(v) for v in obj)
    if isinstance(obj, list):
        return [from_plain(v) for v in obj]
    return obj


# --- writing ------------------------------------------------------------------------------
def write_failure(err: OSError, path: Path, last_good: Path | None) -> RunDirError:
    what = "no space left on device" if err.errno in (errno.ENOSPC, errno.EDQUOT) else \
        "permission denied" if err.errno in (errno.EACCES, errno.EPERM, errno.EROFS) else (err.strerror or str(err))
    good = str(last_good) if last_good is not None and last_good.is_file() else "none (nothing saved yet)"
    return RunDirError(f"{what} at {path}; the last good checkpoint is {good}")


def save_checkpoint(state: dict[str, Any], path: str | Path) -> Path:
    path = Path(path)
    payload = io.BytesIO()
    torch.save(to_plain({"format": FORMAT, **state}), payload)
    view = payload.getbuffer()
    header = MAGIC + hashlib.sha256(view).hexdigest().encode() + b"\n"
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(tmp, "wb") as f:
            f.write(header)
            f.write(view)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise write_failure(err, path, path) from err
    finally:
        del view
    return path


def remove_stale_tmp(folder: Path) -> list[Path]:
    """Half-written ``.<name>.<pid>.tmp`` files of a killed run (the caller holds the run's lock)."""
    stale = sorted(folder.glob(".*.tmp")) if folder.is_dir() else []
    for tmp in stale:
        tmp.unlink(missing_ok=True)
    return stale


# --- reading ------------------------------------------------------------------------------
def find_checkpoint(path: str | Path, name: str = "last.pt") -> Path:
    """A checkpoint file, or ``<run dir>/checkpoints/<name>`` for a run directory."""
    if path is None or str(path) in ("", "???"):
        raise CheckpointError("no checkpoint given; allowed: checkpoint=<a .pt file or a run directory>")
    path = Path(str(path)).expanduser()
    if path.is_dir():
        path = path / "checkpoints" / name
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist; allowed: a .pt file or a "
                              "run directory holding checkpoints/last.pt")
    return path


def read_payload(path: Path) -> bytes:
    try:
        data = path.read_bytes()
    except OSError as err:
        raise CheckpointError(f"checkpoint {str(path)!r} cannot be read ({err.strerror})") from err
    if data[:2] == b"PK" or data[:1] == b"\x80":  # a torch zip file or a pickle: the old format
        raise CheckpointError(f"checkpoint {str(path)!r} is in the old {OLD_FORMAT} format, which is read with "
                              "pickle and can run code; allowed: a v2 checkpoint, or convert a file you trust "
                              f"with: python -m orbcatch.tools.convert_checkpoint {path}")
    header, payload = data[:HEADER_BYTES], data[HEADER_BYTES:]
    if not header.startswith(MAGIC) or not header.endswith(b"\n"):
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt or unreadable (no orbcatch header); "
                              "allowed: a file written by orbcatch")
    if hashlib.sha256(payload).hexdigest().encode() != header[len(MAGIC):-1]:
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt (checksum mismatch: the file changed after it "
                              "was written); allowed: an intact copy, or the run's other checkpoint")
    return payload


def load_checkpoint(path: str | Path, name: str = "last.pt", trusted: Iterable[str] = ()) -> dict[str, Any]:
    """The checkpoint's state (plain data; arrays as numpy), its config checked before anything
    is built from it: ``_target_``s outside orbcatch.*/examples.* must be in ``trusted``."""
    path = find_checkpoint(path, name)
    try:
        raw = torch.load(io.BytesIO(read_payload(path)), map_location="cpu", weights_only=True)
    except CheckpointError:
        raise
    except Exception as err:  # torch's unpickler refuses any object that is not plain data
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt or unsafe ({type(err).__name__}: "
                              f"{str(err).splitlines()[0][:200] if str(err) else ''}); allowed: a file written "
                              "by orbcatch") from err
    if not isinstance(raw, dict) or raw.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {str(path)!r} is not an orbcatch checkpoint "
                              f"(format {raw.get('format') if isinstance(raw, dict) else None!r}); "
                              f"allowed: format {FORMAT!r}")
    state = from_plain(raw)
    if not isinstance(state.get("config"), dict):
        raise CheckpointError(f"checkpoint {str(path)!r} holds no config; allowed: a file written by orbcatch")
    check_targets(state["config"], trusted, f"checkpoint {str(path)!r}")
    state["path"] = str(path)
    return state
