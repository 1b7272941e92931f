"""Reading the goal ladder's runs (benchmarks/ladder_jobs.py) once they finished: each run's
eval.json (``finished``), evaluate.py on its checkpoint (``evaluate``), the record that keeps both
after the run directories are gone, and a table cell; shared by ladder.py and the table modules.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ladder_jobs import Job

ROOT = Path(__file__).resolve().parents[1]
PROJECT = {"root": ROOT}  # the checkout whose train.py / evaluate.py run (ladder.py --root)


def load(path: Path) -> dict[str, Any] | None:
    return json.loads(path.read_text()) if path.is_file() else None


# The record (ladder.py --record, docs/data/ladder_record.json): every finished run's eval.json and
# every checkpoint evaluation that collect has read, so that the tables and curves can be rebuilt
# after the run directories are gone (outputs/ is not kept). None: read the run directories only.
RECORD: dict[str, Any] = {"path": None, "runs": {}, "evals": {}}


def use_record(path: Path | None) -> None:
    """Read the record at ``path`` (a missing file starts an empty one); None turns it off."""
    saved = load(path) if path is not None else None
    RECORD.update(path=path, runs=(saved or {}).get("runs", {}), evals=(saved or {}).get("evals", {}))


def save_record() -> None:
    if RECORD["path"] is not None:
        Path(RECORD["path"]).parent.mkdir(parents=True, exist_ok=True)
        body = {key: dict(sorted(RECORD[key].items())) for key in ("runs", "evals")}
        Path(RECORD["path"]).write_text(json.dumps(body, indent=0, sort_keys=True) + "\n")


def _recall(kind: str, key: str, result: dict[str, Any] | None) -> dict[str, Any] | None:
    """``result`` read from disk is written to the record; a missing one is read from it."""
    if RECORD["path"] is None:
        return result
    if result is not None:
        RECORD[kind][key] = result
        return result
    return RECORD[kind].get(key)


def complete(job: Job, result: dict[str, Any] | None) -> bool:
    """``result`` (a run directory's eval.json) is the job's finished run: for a job that resumes
    another run (``resume_from``), only once it reached the job's own total_steps (before, it is
    the copy of the run it extends)."""
    return result is not None and (not job.extra.get("resume_from") or result["env_steps"] >= job.total_steps)


def finished(job: Job, out: Path) -> list[dict[str, Any]]:
    """The finished runs of ``job``: each seed's eval.json (or the record's copy of it), with its seed
    and run directory (which may no longer exist)."""
    runs = []
    for seed in job.seeds:
        run_dir = job.run_dir(out, seed)
        on_disk = load(run_dir / "eval.json")
        result = _recall("runs", run_dir.name, on_disk if complete(job, on_disk) else None)
        if result is not None:
            runs.append({**result, "seed": seed, "run_dir": str(run_dir)})
    return runs


def compose(overrides: list[str] | tuple[str, ...]) -> Any:
    """The resolved train.py config of ``overrides`` (Hydra's compose API on conf/)."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return hydra_compose("config", overrides=list(overrides))


def bad_catches(result: dict[str, Any]) -> int:
    """Bad orbs caught, exactly: game score = catches - misses - bad catches, summed over episodes."""
    return int(round(result["catches"] - result["misses"] - sum(result["scores"])))


def evaluate(run_dir: str, dest: Path, env_set: list[str], episodes: int = 10,
             seed: int = 1_000_000) -> dict[str, Any] | None:
    """``evaluate.py`` on a run's last checkpoint (cached in ``dest``, and in the record, which answers
    only when the checkpoint is gone)."""
    key = f"{dest.parent.name}/{dest.name}"
    if load(dest / "eval_last.json") is None and Path(run_dir, "checkpoints", "last.pt").is_file():
        sets = "[" + ",".join(f"'{s}'" for s in env_set) + "]"
        subprocess.run([sys.executable, "evaluate.py", f"checkpoint={run_dir}", "which=last", f"episodes={episodes}",
                        f"seed={seed}", "video=false", f"out={dest}", f"env_set={sets}"],
                       cwd=PROJECT["root"], check=False, capture_output=True)
    return _recall("evals", key, load(dest / "eval_last.json"))


def cell(values: list[float], fmt: str = "{:.1f}") -> str:
    if not values:
        return "not run"
    if len(values) == 1:
        return fmt.format(values[0])
    return f"{fmt.format(np.median(values))} [{fmt.format(min(values))}, {fmt.format(max(values))}]"
