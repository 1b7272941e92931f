"""Convert an old (v1, pickled) checkpoint to the safe v2 format -- once, knowingly.

    python -m orbcatch.tools.convert_checkpoint <old .pt or run dir> --i-trust-this-file

A v1 file is read with ``torch.load(weights_only=False)``, i.e. with pickle, which runs whatever
code the file names: convert only files you made yourself or otherwise trust.  The original is
kept as ``<name>.v1``; tree FQI's pickled forests become their arrays.
"""

from __future__ import annotations

import argparse
import os
import pickle
from pathlib import Path

import torch

from orbcatch.errors import CheckpointError
from orbcatch.experiment.checkpoint import OLD_FORMAT, find_checkpoint, read_payload, save_checkpoint
from orbcatch.fitted_q.trees import forest_arrays


def convert(path: str | Path) -> Path:
    src = find_checkpoint(path)
    state = torch.load(src, map_location="cpu", weights_only=False)  # the user trusts this file
    if not isinstance(state, dict) or state.get("format") != OLD_FORMAT:
        raise CheckpointError(f"{src} is not an {OLD_FORMAT} checkpoint (format "
                              f"{state.get('format') if isinstance(state, dict) else None!r})")
    state.pop("format")
    state.pop("path", None)
    agent = state.get("agent") or {}
    if isinstance(agent.get("forests"), (bytes, bytearray)):
        forests = pickle.loads(agent["forests"])
        agent["forests"] = None if forests is None else [None if f is None else forest_arrays(f) for f in forests]
    state.setdefault("phase", "training")
    backup = src.with_name(src.name + ".v1")
    os.replace(src, backup)
    save_checkpoint(state, src)
    read_payload(src)  # it reads back; its config's targets are checked whenever it is used
    return src


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m orbcatch.tools.convert_checkpoint", description=__doc__.split("\n")[0])
    parser.add_argument("checkpoint", help="an old .pt file or a run directory (checkpoints/last.pt)")
    parser.add_argument("--i-trust-this-file", action="store_true", help="required: the old format runs code")
    args = parser.parse_args(argv)
    if not args.i_trust_this_file:
        parser.exit(2, "error: the old format is read with pickle and can run code; allowed: add "
                       "--i-trust-this-file for a file you trust\n")
    try:
        out = convert(args.checkpoint)
    except (CheckpointError, OSError) as err:
        parser.exit(2, f"error: {err}\n")
    print(f"converted {out} (the original is {out.name}.v1)")


if __name__ == "__main__":
    main()
