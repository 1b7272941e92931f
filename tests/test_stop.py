"""Issue 14, item 2: SIGTERM (SLURM preemption) and SIGINT (Ctrl-C) save ``last.pt`` at a step
boundary and exit with one line and a distinct status (143 / 130); the resume reaches the
planned step; a second Ctrl-C stops at once; the previous signal handlers come back."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orbcatch.errors import RunStopped
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.experiment.stop import StopFlag, stop_on_signals
from orbcatch.tools.errors import report
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
LONG = ["experiment=cartpole_dqn", "total_steps=1000000", "agent.learning_starts=100", "agent.train_freq=4",
        "agent.gradient_steps=1", "agent.buffer_size=1000", "eval.every_steps=0", "eval.episodes=2",
        "checkpoint.every_steps=200", "progress=false", "eval.video=false", "torch_threads=1"]


@pytest.mark.parametrize("signum, status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_saves_last_pt_and_the_resume_reaches_the_planned_step(tmp_path, compose_cfg, signum, status):
    run = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "train.py", *LONG, f"run_dir={run}", f"hydra.run.dir={tmp_path / 'h'}"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (run / "checkpoints" / "last.pt").exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)  # training is under way: it wrote its first periodic checkpoint
    proc.send_signal(signum)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == status, stderr[-2000:]
    last = [line for line in stderr.strip().splitlines() if line.startswith(("stopped:", "error:", "Traceback"))]
    state = load_checkpoint(run)
    step = state["global_step"]
    assert last == [f"stopped: stopped by {signal.Signals(signum).name} at step {step}; saved {run}/checkpoints/last.pt; "
                    f"continue with: python train.py resume={run}"]
    assert state["phase"] == "training" and 200 <= step < 1_000_000 and not (run / "eval.json").exists()
    assert not list(run.glob(".lock")) and not list((run / "checkpoints").glob(".*.tmp"))
    train(compose_cfg([*LONG, f"resume={run}", f"total_steps={step + 100}"]))  # planned: 100 steps more
    assert json.loads((run / "eval.json").read_text())["env_steps"] == step + 100


def test_a_second_ctrl_c_stops_at_once_and_prints_one_line(capsys):
    flag = StopFlag()
    flag.request(signal.SIGINT)
    assert flag.requested and flag.signum == signal.SIGINT
    with pytest.raises(KeyboardInterrupt):
        flag.request(signal.SIGINT)
    assert report(KeyboardInterrupt()) == 130
    assert capsys.readouterr().err.strip().splitlines() == [
        "error: interrupted (a second Ctrl-C): stopped at once, nothing saved since the last checkpoint"]
    assert report(RunStopped(signal.SIGTERM, 7, "x/checkpoints/last.pt")) == 143


def test_the_handlers_are_installed_for_the_run_only(tmp_path, compose_cfg, tiny_cartpole):
    before = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)}
    seen = {}

    def probe(signum, frame):
        seen["probe"] = True

    with stop_on_signals(StopFlag()) as flag:
        assert signal.getsignal(signal.SIGTERM) not in (before[signal.SIGTERM], signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.01)
        assert flag.signum == signal.SIGTERM  # the process lives on; the flag is set
    train(compose_cfg(tiny_cartpole, tmp_path))
    assert {s: signal.getsignal(s) for s in before} == before
