"""Issue 19, item 2: the actor/learner split (orbcatch/dqn/actor_learner.py, agent.actor_learner=true).

A run through the split writes what loop.py's does and makes loop.py's number of updates at
loop.py's steps; the replay memory is one shared segment (the learner reads what the actor
wrote, and the other way round); an error in either process stops both with its traceback,
SIGTERM stops the run with last.pt, and no process or /dev/shm segment is left behind."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest

from orbcatch.dqn.actor_learner import RemoteTraceback
from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.replay import ReplayMemory
from orbcatch.dqn.shared_replay import CONTEXT, PREFIX, SharedReplayMemory, split_decision
from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
SPLIT = ["agent.actor_learner=true"]


class InjectedError(RuntimeError):
    pass


class BrokenDQN(DQNAgent):
    """A learner that fails at its 20th update."""

    def update(self, batch):
        if self.updates == 19:
            raise InjectedError("injected learner failure")
        return super().update(batch)


class BrokenExploration:
    """An actor that fails at env step 200 (the checks call it at steps 0 and total_steps only)."""

    def __call__(self, q_values, global_step, rng):
        if 200 <= global_step < 600:
            raise InjectedError("injected actor failure")
        return q_values.argmax(axis=1)


def segments(pid: int) -> list[str]:
    return sorted(p.name for p in Path("/dev/shm").glob(f"{PREFIX}{pid}-*"))


def learner_pids(text: str) -> list[int]:
    return [int(p) for p in re.findall(r"learner process (\d+)", text)]


def gone(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def test_a_run_through_the_split_makes_loop_pys_updates_and_writes_its_files(tmp_path, compose_cfg, tiny_cartpole,
                                                                             scalars, caplog):
    caplog.set_level("INFO", logger="orbcatch")
    run = tmp_path / "run"
    train(compose_cfg([*tiny_cartpole, *SPLIT], run))
    result = json.loads((run / "eval.json").read_text())
    assert result["env_steps"] == 600 and [h["step"] for h in result["history"]] == [300, 600]
    last, best = load_checkpoint(run), load_checkpoint(run / "checkpoints" / "best.pt")
    # loop.py's schedule: one update every train_freq = 4 steps from learning_starts = 100 + 4 to 600
    assert last["phase"] == "evaluated" and last["agent"]["updates"] == (600 - 104) // 4 + 1 == 125
    assert last["loop"] == {"next_update": 604, "next_sync": 610}
    assert best["global_step"] in (300, 600)
    td = scalars(run, "losses/td_loss")  # the learner's figures, logged by the actor at the learner's step
    assert [s for s, _ in td] == [500] and np.isfinite(td[0][1])  # update 100 is due at 104 + 99 * 4
    (pid,) = learner_pids(caplog.text)
    assert gone(pid) and segments(os.getpid()) == []


def _learner_side(memory: SharedReplayMemory, conn) -> None:
    """In another process: what the memory holds, a sample, and a write for the parent to see."""
    batch = memory.sample(8)
    conn.send((memory.block.name, memory.frames.__array_interface__["data"][0], int(memory.written[0]),
               batch.obs, batch.rewards))
    memory.frames[0, 0] = -7.0
    conn.send("written")


def test_the_learner_samples_what_the_actor_wrote_from_the_same_segment():
    memory = SharedReplayMemory.share(ReplayMemory(64, (3,), np.float32, n_step=2, gamma=0.5, seed=3))
    try:
        for t in range(20):
            memory.add(np.full((1, 3), t, np.float32), np.array([t % 2]), np.array([float(t)]),
                       np.full((1, 3), t + 1, np.float32), np.array([False]), np.array([t == 9]))
        parent_conn, child_conn = CONTEXT.Pipe()
        child = CONTEXT.Process(target=_learner_side, args=(memory, child_conn))
        child.start()
        name, address, written, obs, rewards = parent_conn.recv()
        assert parent_conn.recv() == "written"
        child.join(30)
        assert child.exitcode == 0
        assert name == memory.block.name and Path("/dev/shm", name).stat().st_size >= memory.frames.nbytes
        assert written == 21  # 20 transitions and the final state of the truncated episode
        expected = memory.sample(8)  # the same sampling stream (the child got the rng as it was)
        np.testing.assert_array_equal(obs, expected.obs)
        np.testing.assert_array_equal(rewards, expected.rewards)  # n-step returns: r + 0.5 r'
        assert memory.frames[0, 0].tolist() == [-7.0] * 3  # the child wrote into our pages
        assert address != 0 and memory.frames.base is not None  # a view of the segment, not an own array
    finally:
        memory.unlink()
    assert segments(os.getpid()) == []


@pytest.mark.parametrize("where, overrides, frame", [
    ("learner", [f"agent.agent_class={__name__}.BrokenDQN"], "in update"),
    ("actor", [f"exploration._target_={__name__}.BrokenExploration"], "in train_actor_learner"),
])
def test_an_error_in_either_process_stops_both_with_its_traceback(tmp_path, compose_cfg, tiny_cartpole, caplog,
                                                                   where, overrides, frame):
    caplog.set_level("INFO", logger="orbcatch")
    run = tmp_path / "run"
    with pytest.raises(InjectedError, match=f"injected {where} failure") as info:
        train(compose_cfg([*tiny_cartpole, *SPLIT, *overrides], run))
    (pid,) = learner_pids(caplog.text)
    if where == "learner":  # the learner's own traceback is the cause; the note names its process
        assert isinstance(info.value.__cause__, RemoteTraceback)
        assert frame in info.value.__cause__.text and __file__.split("/")[-1] in info.value.__cause__.text
        assert any(str(pid) in note for note in info.value.__notes__)
    else:
        assert any(frame.split()[-1] == f.name for f in info.traceback)
    assert gone(pid) and segments(os.getpid()) == [] and not (run / "eval.json").exists()


def test_sigterm_to_the_whole_job_saves_last_pt_stops_the_learner_and_the_resume_goes_on(tmp_path, compose_cfg, tiny_cartpole):
    run = tmp_path / "run"
    long = [o for o in tiny_cartpole if not o.startswith("total_steps")] + ["total_steps=1000000", *SPLIT]
    proc = subprocess.Popen([sys.executable, "train.py", *long, f"run_dir={run}", f"hydra.run.dir={tmp_path / 'h'}"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.time() + 120
    while not (run / "checkpoints" / "last.pt").exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGTERM)  # as a job scheduler does: every process of the run (fork server included)
    output, _ = proc.communicate(timeout=120)
    assert proc.returncode == 143, output[-3000:]
    state = load_checkpoint(run)
    step = state["global_step"]
    assert f"stopped: stopped by SIGTERM at step {step}" in output and state["phase"] == "training"
    assert state["agent"]["updates"] == (step - 104) // 4 + 1  # every update due by then was made
    (pid,) = learner_pids(output)
    assert gone(pid) and segments(proc.pid) == []
    train(compose_cfg([*long, f"resume={run}", f"total_steps={step + 100}"]))
    assert json.loads((run / "eval.json").read_text())["env_steps"] == step + 100


@pytest.mark.parametrize("override, message", [
    ("agent.prioritized=true", "agent.actor_learner = true with agent.prioritized = true: the sum tree is not in "
                               "shared memory; allowed: agent.prioritized=false or agent.actor_learner=false"),
    ("agent.weight_sync_updates=0", "agent.weight_sync_updates = 0 is out of range; allowed: an integer >= 1"),
    ("agent.actor_lead=0.5", "agent.actor_lead = 0.5 is out of range; allowed: an integer >= 1"),
    ("agent.actor_learner=yes", "agent.actor_learner = 'yes'; allowed: true, false or auto"),
])
def test_bad_split_keys_are_refused_in_one_line_before_any_work(tmp_path, compose_cfg, tiny_cartpole, override,
                                                                 message):
    run = tmp_path / "run"
    with pytest.raises(ConfigError) as info:
        train(compose_cfg([*tiny_cartpole, *SPLIT, override], run))
    assert str(info.value) == message and not run.exists()


@pytest.mark.parametrize("overrides, kwargs, on, reason", [
    ([], {}, True, "on (2 cores"),  # the main job: a 100k-step pixel run
    ([], {"cores": 1}, False, "1 core(s)"),  # taskset -c 0, or a 1-core machine
    ([], {"multirun": True}, False, "a sweep's job"),
    ([], {"device": "cuda"}, False, "device cuda"),
    (["experiment=quick"], {}, False, "total_steps < 20,000"),
    (["env=cartpole"], {}, False, "not a pixel run"),
    (["agent.prioritized=true"], {}, False, "prioritized replay"),
    (["agent.actor_learner=false"], {}, False, "agent.actor_learner=false"),
    (["agent.actor_learner=true"], {"cores": 1}, True, "agent.actor_learner=true"),
    (["agent=dqn"], {}, False, "agent.actor_learner=false"),  # dqn.yaml: off unless asked
])
def test_auto_turns_the_split_on_only_where_it_was_measured_to_win(compose_cfg, overrides, kwargs, on, reason):
    """agent.actor_learner=auto (the main job's agent): on for a single pixel run on >= 2 CPU cores of
    >= 20k steps (1.40x there, docs/benchmark.md); off for sweeps' jobs, one core, CUDA, short runs,
    state vectors (CartPole: 1.00x) and PER; true and false are the user's."""
    cfg = compose_cfg(overrides)
    args = {"device": "cpu", "cores": 2, "multirun": False, **kwargs}
    split, why = split_decision(cfg, **args)
    assert split is on and reason in why
