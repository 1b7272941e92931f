"""Our errors are one line; a bug -- in a student's plug-in or in orbcatch -- keeps its traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _train(*overrides: str, tmp_path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "train.py", "experiment=tiny", f"run_dir={tmp_path / 'run'}", *overrides],
                          cwd=ROOT, capture_output=True, text=True, timeout=240)


def test_a_type_error_inside_a_plug_in_prints_its_traceback_and_a_summary(tmp_path):
    out = _train("reward.fn._target_=tests.plugins.buggy_reward.reward_with_a_bug", tmp_path=tmp_path)
    assert out.returncode == 1
    err = out.stderr
    assert "Traceback (most recent call last)" in err
    assert 'buggy_reward.py", line 9, in reward_with_a_bug' in err  # the student's file and line
    assert 'return t.score + "1"' in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("error: TypeError at ") and "buggy_reward.py:9" in last
    assert not (tmp_path / "run" / "eval.json").exists()  # a failed run leaves no result


def test_a_config_error_is_one_line_before_any_work(tmp_path):
    out = _train("agent.batch_size=5000", "agent.buffer_size=1000", tmp_path=tmp_path)
    assert out.returncode == 2
    assert out.stderr.strip() == ("error: agent.batch_size = 5000 is larger than agent.buffer_size = 1000; "
                                  "allowed: batch_size <= buffer_size")
    assert "Traceback" not in out.stderr


def test_a_preset_with_a_contradicting_agent_is_refused(tmp_path):
    out = _train("agent=nfq", tmp_path=tmp_path)
    assert out.returncode == 2
    assert "experiment=tiny is a preset for agent.family in ['online', 'sb3'], but agent.family = 'nfq'" in out.stderr
    assert not (tmp_path / "run").exists() or not any((tmp_path / "run").rglob("*.pt"))
