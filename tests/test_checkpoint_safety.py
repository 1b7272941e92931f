"""Issue 14, item 1: opening a checkpoint runs no code of the file's choosing.

Every loader (evaluate.py, resume=, play_vs_agent, the debug tool, tree FQI's forests) is given crafted files:
an old-format pickle whose unpickling writes a marker, a v2 file whose payload is such a
pickle, a genuine file whose stored config names a foreign ``_target_``, a tree checkpoint with
pickled forests -- the marker is never written and each is one CheckpointError line.  A file
with 64 flipped bytes is refused by its checksum; the old format points to the converter.
"""

from __future__ import annotations

import builtins
import hashlib
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from orbcatch.errors import CheckpointError
from orbcatch.experiment.checkpoint import MAGIC, from_plain, load_checkpoint, save_checkpoint, to_plain
from orbcatch.fitted_q.trees import ArrayForest, ensemble_mean, extra_trees, forest_arrays
from orbcatch.registry import load_agent
from orbcatch.tools.debug import q_value_video
from orbcatch.tools.evaluate import evaluate_checkpoint
from orbcatch.tools.play_vs_agent import play_vs_agent
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
TREES = ["agent=fqi_trees", "env=cartpole", "total_steps=200", "eval.every_steps=0", "eval.episodes=1",
         "agent.trees.n_trees=3", "checkpoint.every_steps=0", "progress=false", "eval.video=false", "torch_threads=1"]


class WritesMarker:
    """Unpickling this object runs ``exec``: it writes ``path``."""

    def __init__(self, path: Path) -> None:
        self.path = str(path)

    def __reduce__(self):
        return builtins.exec, (f"open({self.path!r}, 'w').write('pwned')",)


@pytest.fixture(scope="module")
def dqn_run(tmp_path_factory, compose_cfg):
    run = tmp_path_factory.mktemp("dqn")
    from tests.conftest import TINY_CARTPOLE

    train(compose_cfg([*TINY_CARTPOLE, "total_steps=300"], run))
    return run


@pytest.fixture(scope="module")
def trees_run(tmp_path_factory, compose_cfg):
    run = tmp_path_factory.mktemp("trees")
    train(compose_cfg(TREES, run))
    return run


def v2_file(path: Path, payload_object) -> Path:
    """A file with a valid v2 header and checksum around an arbitrary torch.save payload."""
    buf = io.BytesIO()
    torch.save(payload_object, buf)
    data = buf.getvalue()
    path.write_bytes(MAGIC + hashlib.sha256(data).hexdigest().encode() + b"\n" + data)
    return path


def loaders(compose_cfg, path: Path):
    """Each of the project's ways to open a checkpoint, as a thunk."""
    return {
        "evaluate": lambda: evaluate_checkpoint(compose_cfg([f"checkpoint={path}", "episodes=1", "video=false"],
                                                            name="evaluate")),
        "resume": lambda: train(compose_cfg(["experiment=cartpole_dqn", f"resume={path}", "progress=false"])),
        "play_vs_agent": lambda: play_vs_agent(str(path), episodes=1, player="keyboard"),
        "load_agent": lambda: load_agent(load_checkpoint(path), torch.device("cpu")),
        "debug": lambda: q_value_video(str(path), path.parent / "q_values.gif", steps=5),
    }


@pytest.mark.parametrize("loader", ["evaluate", "resume", "play_vs_agent", "load_agent", "debug"])
def test_a_pickled_old_format_file_runs_no_code_in_any_loader(tmp_path, loader, compose_cfg):
    marker, crafted = tmp_path / "marker", tmp_path / "evil.pt"
    torch.save({"format": "orbcatch-checkpoint-v1", "config": {}, "x": WritesMarker(marker)}, crafted)
    with pytest.raises(CheckpointError, match="old orbcatch-checkpoint-v1 format.*convert_checkpoint") as err:
        loaders(compose_cfg, crafted)[loader]()
    assert not marker.exists() and "\n" not in str(err.value)


@pytest.mark.parametrize("loader", ["evaluate", "resume", "play_vs_agent", "load_agent", "debug"])
def test_a_v2_file_with_a_pickled_object_is_refused_by_weights_only(tmp_path, loader, compose_cfg):
    marker = tmp_path / "marker"
    crafted = v2_file(tmp_path / "evil.pt", {"format": "orbcatch-checkpoint-v2", "config": {}, "x": WritesMarker(marker)})
    with pytest.raises(CheckpointError, match="corrupt or unsafe"):
        loaders(compose_cfg, crafted)[loader]()
    assert not marker.exists()


@pytest.mark.parametrize("target", ["builtins.open", "torch.load", "orbcatch.experiment.checkpoint.torch.load",
                                    "os.system"])
@pytest.mark.parametrize("loader", ["evaluate", "resume", "play_vs_agent", "load_agent", "debug"])
def test_a_stored_config_cannot_choose_what_is_built(tmp_path, dqn_run, loader, target, compose_cfg):
    state = load_checkpoint(dqn_run)
    state.pop("path")
    state["config"]["model"] = {"_target_": target, "_args_": [str(tmp_path / "marker"), "w"]}
    crafted = save_checkpoint(state, tmp_path / "evil.pt")
    with pytest.raises(CheckpointError, match=f"model._target_ = '{target}' is not one of orbcatch's own") as err:
        loaders(compose_cfg, crafted)[loader]()
    assert not (tmp_path / "marker").exists() and "\n" not in str(err.value)
    # the user may trust it knowingly: then the check lets it through (to the builder's own errors)
    assert load_checkpoint(crafted, trusted=[target])["config"]["model"]["_target_"] == target


def test_the_projects_own_targets_and_a_students_example_load(dqn_run):
    state = load_checkpoint(dqn_run)
    assert state["config"]["model"]["_target_"] == "orbcatch.dqn.networks.mlp"
    agent, cfg = load_agent(state, torch.device("cpu"))
    assert agent.updates == state["agent"]["updates"] > 0


def test_tree_forests_are_arrays_and_a_pickled_forest_is_never_unpickled(tmp_path, trees_run):
    state = load_checkpoint(trees_run)
    forests = state["agent"]["forests"]
    assert isinstance(forests[0], list) and set(forests[0][0]) == {"children_left", "children_right", "feature",
                                                                   "threshold", "value"}
    agent, _ = load_agent(state, torch.device("cpu"))
    assert agent.q_values(np.zeros((3, 4), np.float32)).shape == (3, 2)
    marker = tmp_path / "marker"
    import pickle

    state.pop("path")
    state["agent"]["forests"] = pickle.dumps(WritesMarker(marker))  # what v1 stored, crafted
    crafted = save_checkpoint(state, tmp_path / "evil.pt")
    with pytest.raises(CheckpointError, match="does not match its config's agent.*old format"):
        load_agent(load_checkpoint(crafted), torch.device("cpu"))
    assert not marker.exists()


def test_array_forests_predict_exactly_as_the_fitted_forest():
    rng = np.random.default_rng(0)
    x, y = rng.normal(size=(500, 4)).astype(np.float32), rng.normal(size=500)
    forest = extra_trees(5, 2, 1.0, 0).fit(x, y)
    loaded = ArrayForest(from_plain(to_plain(forest_arrays(forest))))
    for n in (1, 3, 200):  # the single-state walk and the vectorised one
        q = rng.normal(size=(n, 4)).astype(np.float32)
        assert np.array_equal(ensemble_mean(forest, q), ensemble_mean(loaded, q))


def test_64_flipped_bytes_are_refused_by_the_checksum(tmp_path, dqn_run):
    data = bytearray((dqn_run / "checkpoints" / "last.pt").read_bytes())
    for i in range(64):
        data[200 + 97 * i] ^= 0xFF
    bad = tmp_path / "flipped.pt"
    bad.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="checksum mismatch") as err:
        load_checkpoint(bad)
    assert "\n" not in str(err.value)
    out = subprocess.run([sys.executable, "evaluate.py", f"checkpoint={bad}", "video=false"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1 and "checksum mismatch" in out.stderr


def test_the_converter_turns_a_trusted_v1_file_into_v2(tmp_path, dqn_run):
    state = load_checkpoint(dqn_run)
    state.pop("path"), state.pop("format")
    old = tmp_path / "old.pt"
    torch.save({"format": "orbcatch-checkpoint-v1", **from_plain(state)}, old)
    refused = subprocess.run([sys.executable, "-m", "orbcatch.tools.convert_checkpoint", str(old)], cwd=ROOT,
                             capture_output=True, text=True, timeout=120)
    assert refused.returncode == 2 and "--i-trust-this-file" in refused.stderr
    done = subprocess.run([sys.executable, "-m", "orbcatch.tools.convert_checkpoint", str(old), "--i-trust-this-file"],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    converted = load_checkpoint(old)
    assert converted["global_step"] == state["global_step"] == 300 and (tmp_path / "old.pt.v1").is_file()
    for key, value in state["agent"]["q_network"].items():
        assert converted["agent"]["q_network"][key].equal(value)


def test_rng_states_and_arrays_travel_as_plain_data(tmp_path):
    gen = np.random.default_rng(7)
    gen.random(3)
    state = {"config": {}, "rng": gen.bit_generator.state, "legacy": np.random.get_state(),
             "array": np.arange(6, dtype=np.uint32).reshape(2, 3), "flags": np.array([True, False])}
    loaded = load_checkpoint(save_checkpoint(state, tmp_path / "c.pt"))
    again = np.random.default_rng(0)
    again.bit_generator.state = loaded["rng"]
    assert again.random() == gen.random()
    assert loaded["array"].dtype == np.uint32 and loaded["array"].tolist() == [[0, 1, 2], [3, 4, 5]]
    assert loaded["flags"].tolist() == [True, False] and loaded["legacy"][1].tolist() == np.random.get_state()[1].tolist()
    assert json.dumps(loaded["config"]) == "{}"
