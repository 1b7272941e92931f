"""Issue 14, item 2: a preempted sweep job requeues itself and goes on from its own ``last.pt``.

A real submitit job (``hydra/launcher=submitit_local``) gets the preemption signal (SIGUSR2) in
the middle of training: the run saves ``last.pt`` at the next step, submitit's handler requeues
the job, the requeued job -- the same pickled call in a new process -- finds ``last.pt`` without
``eval.json`` in its run directory and resumes it to the planned step."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil

from orbcatch.experiment.checkpoint import load_checkpoint

ROOT = Path(__file__).resolve().parents[1]
TOTAL = 1500
JOB = ["experiment=cartpole_dqn", f"total_steps={TOTAL}", "agent.learning_starts=100", "agent.buffer_size=1000",
       "eval.every_steps=0", "eval.episodes=2", "checkpoint.every_steps=200", "progress=false", "eval.video=false",
       "torch_threads=1", "seed=0"]


def _job_process(sweep: Path) -> psutil.Process | None:
    for proc in psutil.Process().children(recursive=True):
        try:
            if "submitit.core._submit" in " ".join(proc.cmdline()):
                return proc
        except psutil.NoSuchProcess:
            continue
    return None


def test_a_preempted_submitit_job_requeues_and_resumes_its_own_run(tmp_path):
    sweep = tmp_path / "sweep"
    proc = subprocess.Popen([sys.executable, "train.py", "-m", "hydra/launcher=submitit_local", *JOB,
                             f"hydra.sweep.dir={sweep}", "hydra.launcher.timeout_min=10"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline, job = time.time() + 180, None
    while time.time() < deadline and proc.poll() is None:
        runs = list(sweep.glob("0_*/checkpoints/last.pt"))
        job = _job_process(sweep)
        if runs and job is not None:
            break
        time.sleep(0.2)
    assert job is not None and proc.poll() is None, "the job did not reach its first checkpoint"
    job.send_signal(signal.SIGUSR2)  # what SLURM (via submitit) sends before a preemption or time limit
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out[-3000:]
    run = next(sweep.glob("0_*"))
    logs = "".join(p.read_text() for p in (sweep / ".submitit").rglob("*_log.*"))
    assert "SIGUSR2: last.pt is saved; handing the signal to the scheduler's handler" in logs, logs[-3000:]
    assert "Requeued job" in logs  # submitit's own handler ran after the save, and requeued
    train_log = (run / "train.log").read_text()
    assert "holds last.pt and no eval.json: resuming it" in train_log
    resumed = [int(m) for m in re.findall(r"checkpoints/last.pt at step (\d+)", train_log)]
    assert len(resumed) == 1 and 0 < resumed[0] < TOTAL  # on from the step of the signal
    result = json.loads((run / "eval.json").read_text())
    assert result["env_steps"] == TOTAL  # the requeued job reached the planned step, in the same run dir
    assert load_checkpoint(run)["global_step"] == TOTAL and len(list(sweep.glob("0_*"))) == 1
