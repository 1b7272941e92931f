"""Issue 14, item 5: the machine's refusals are one line too -- a full disk or an unwritable
path names the path and the last good checkpoint (which stays intact); a second live run in
one run dir is refused by its lock; a dead run's lock is taken over and its ``.tmp`` files
are removed."""

from __future__ import annotations

import errno
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from orbcatch.errors import RunDirError
from orbcatch.experiment import checkpoint as checkpoint_module
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]


def test_a_full_disk_at_a_save_is_one_line_and_keeps_the_last_good_checkpoint(tmp_path, monkeypatch, compose_cfg,
                                                                              tiny_cartpole):
    run = tmp_path / "run"
    train(compose_cfg(tiny_cartpole, run))
    before = (run / "checkpoints" / "last.pt").read_bytes()

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(checkpoint_module.os, "fsync", full)
    with pytest.raises(RunDirError) as err:
        train(compose_cfg([*tiny_cartpole, f"resume={run}", "total_steps=900"]))
    last = run / "checkpoints" / "last.pt"
    assert str(err.value) == f"no space left on device at {last}; the last good checkpoint is {last}"
    assert last.read_bytes() == before and load_checkpoint(run)["global_step"] == 600
    assert not list((run / "checkpoints").glob(".*.tmp")) and not (run / ".lock").exists()


@pytest.fixture
def tiny_tmpfs(tmp_path):
    """A real 3 MiB file system (tmpfs; root only): skipped where it cannot be mounted."""
    mount = tmp_path / "small"
    mount.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=3m", "tmpfs", str(mount)],
                                           capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    yield mount
    subprocess.run(["umount", str(mount)], capture_output=True)


def test_a_really_full_disk_prints_the_one_line(tiny_tmpfs, tmp_path, compose_cfg, tiny_cartpole):
    run = tiny_tmpfs / "run"
    small = [*tiny_cartpole, "model.hidden_sizes=[32]", "eval.every_steps=0"]
    train(compose_cfg(small, run))
    good = (run / "checkpoints" / "last.pt").read_bytes()
    free = shutil.disk_usage(tiny_tmpfs).free
    (tiny_tmpfs / "filler").write_bytes(b"\0" * max(free - 4096, 0))  # the disk is now full
    out = subprocess.run([sys.executable, "train.py", *small, f"resume={run}", "total_steps=900",
                          f"hydra.run.dir={tmp_path / 'h'}"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    last = run / "checkpoints" / "last.pt"
    assert out.returncode == 2, out.stderr[-2000:]
    lines = out.stderr.strip().splitlines()  # whichever write hit the full disk first (a checkpoint, TensorBoard)
    assert len(lines) == 1 and lines[0].startswith(f"error: no space left on device at {run}")
    assert lines[0].endswith(f"; the last good checkpoint is {last}")
    assert last.read_bytes() == good and load_checkpoint(run)["global_step"] == 600


def test_an_unwritable_run_dir_is_one_line_naming_it(tmp_path, compose_cfg, tiny_cartpole):
    (tmp_path / "a_file").write_text("in the way")
    run = tmp_path / "a_file" / "run"
    with pytest.raises(RunDirError, match=f"at {run}; the last good checkpoint is none") as err:
        train(compose_cfg(tiny_cartpole, run))
    assert "\n" not in str(err.value)


def test_a_second_live_run_in_the_same_dir_is_refused(tmp_path, compose_cfg, tiny_cartpole):
    run = tmp_path / "run"
    run.mkdir()
    (run / ".lock").write_text(f"{os.getpid()} {os.uname().nodename}\n")  # a live run (this very process)
    with pytest.raises(RunDirError, match=f"run dir {run} is in use by another run \\(pid {os.getpid()}") as err:
        train(compose_cfg(tiny_cartpole, run))
    assert "\n" not in str(err.value) and sorted(p.name for p in run.iterdir()) == [".lock"]


def test_a_dead_runs_lock_is_taken_over_and_its_tmp_files_removed(tmp_path, compose_cfg, tiny_cartpole):
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    dead = subprocess.Popen(["true"])
    dead.wait()
    (run / ".lock").write_text(f"{dead.pid} {os.uname().nodename}\n")
    stale = run / "checkpoints" / ".last.pt.99999.tmp"
    stale.write_bytes(b"half a checkpoint")
    train(compose_cfg(tiny_cartpole, run))
    assert json.loads((run / "eval.json").read_text())["env_steps"] == 600
    assert not stale.exists() and not (run / ".lock").exists()
