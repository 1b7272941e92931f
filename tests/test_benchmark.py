"""The benchmark's aggregation on a synthetic CSV, the 95% interval, and the quick mode's artefacts."""

from __future__ import annotations

import json

import pytest

from benchmarks import agents as bench
from orbcatch.tools import report


def test_aggregation_of_a_synthetic_csv_gives_median_and_spread_over_seeds(tmp_path):
    rows = [{"agent": "dqn", "env": "cartpole", "seed": s, "sps": v, "steps_to_threshold": t}
            for s, v, t in ((0, 900.0, 40000), (1, 1000.0, None), (2, 1300.0, 30000))]
    rows += [{"agent": "sb3_dqn", "env": "cartpole", "seed": s, "sps": v, "steps_to_threshold": None}
             for s, v in ((0, 400.0), (1, 500.0), (2, 450.0))]
    report.write_csv(rows, tmp_path / "r.csv", ("agent", "env", "seed", "sps", "steps_to_threshold"))
    back = report.read_csv(tmp_path / "r.csv")
    assert back[1]["steps_to_threshold"] is None and back[0]["steps_to_threshold"] == 40000
    dqn, sb3 = report.aggregate(back, ("env", "agent"), ("sps", "steps_to_threshold"))
    assert (dqn["n"], dqn["sps_median"], dqn["sps_min"], dqn["sps_max"]) == (3, 1000.0, 900.0, 1300.0)
    assert (dqn["steps_to_threshold_median"], dqn["steps_to_threshold_count"]) == (35000.0, 2)
    assert sb3["sps_median"] == 450.0 and sb3["steps_to_threshold_median"] is None
    table = report.markdown_table([dqn, sb3], ("env", "agent"), ("sps", "steps_to_threshold"))
    assert "| cartpole | dqn | 3 | 1,000 [900, 1,300] | 35,000 [30,000, 40,000] (2/3) |" in table
    assert "| cartpole | sb3_dqn | 3 | 450 [400, 500] | - (0/3) |" in table


def test_iqm_and_95_percent_bootstrap_interval_over_seeds_on_a_common_grid():
    curves = [([0, 10], [1, 1]), ([0, 10], [2, 2]), ([0, 5, 10], [3, 3, 3])]
    grid, iqm, low, high = report.iqm_interval(curves, points=3, reps=2000)
    assert grid.tolist() == [0, 5, 10] and iqm.tolist() == [2, 2, 2]  # 3 seeds: IQM trims none, = mean
    # resampled means of {1, 2, 3}: the lowest, 1, has chance 1/27 > 2.5%, the highest likewise
    assert low.tolist() == [1, 1, 1] and high.tolist() == [3, 3, 3]
    _, _, low1, high1 = report.iqm_interval(curves[:1])
    assert (low1 == high1).all()  # one seed: no band


def test_quick_mode_writes_all_four_artefacts(tmp_path):
    agents = ["dqn", "sb3_dqn", "nfq", "fqi_trees"]  # tree-based FQI beside NFQ, in the same report
    out = bench.main(["--quick", "--seeds", "0", "--steps", "300", "--agents", *agents, "--out", str(tmp_path)])
    rows = report.read_csv(out / "results.csv")
    assert [r["agent"] for r in rows] == agents
    assert all(r["env_steps"] == 300 and r["sps"] > 0 and r["peak_rss_mb"] > 50 for r in rows)
    assert tuple(rows[0]) == bench.COLUMNS
    md = (out / "results.md").read_text()
    assert "Machine:" in md and "| cartpole | nfq | 1 |" in md and "dqn / sb3_dqn env steps per second" in md
    assert "IQM [95% CI]" in md and "| `dqn` | 1 |" in md
    for name in ("curves.png", "nfq_fit.png", "profiles.png"):
        assert (out / name).stat().st_size > 10_000
    fits = report.read_csv(out / "nfq_fit.csv")
    assert {f["agent"] for f in fits} == {"nfq", "fqi_trees"}
    assert all(max(f["patterns"] for f in fits if f["agent"] == a) == 300 for a in ("nfq", "fqi_trees"))

    # the same --out again keeps the finished jobs (same overrides) and reruns a changed one
    job = out / "runs" / "cartpole_dqn_seed0.json"
    stamp = job.stat().st_mtime_ns
    again = bench.main(["--quick", "--seeds", "0", "--steps", "300", "--agents", "dqn", "--out", str(out),
                        "--set", "agent.lr=0.001"])
    assert job.stat().st_mtime_ns != stamp  # --set changed its overrides: run again
    stamp = job.stat().st_mtime_ns
    bench.main(["--quick", "--seeds", "0", "--steps", "300", "--agents", "dqn", "--out", str(again),
                "--set", "agent.lr=0.001"])
    assert job.stat().st_mtime_ns == stamp  # identical: kept
    assert json.loads(job.read_text())["overrides"][-1] == "agent.lr=0.001"

    # --report-only: the report again from the finished jobs, the run's command and machine line kept
    machine_line = next(line for line in (out / "results.md").read_text().splitlines() if "Machine:" in line)
    (out / "results.md").write_text((out / "results.md").read_text().replace("IQM [95% CI]", "old"))
    assert bench.main(["--report-only", "--out", str(out)]) == out
    md = (out / "results.md").read_text()
    assert "IQM [95% CI]" in md and machine_line in md and "`python -m benchmarks.agents --quick" in md


def test_bad_overrides_stop_the_benchmark_with_one_line_before_any_run(tmp_path):
    with pytest.raises(SystemExit, match="agent.lr = -1 is out of range; allowed: > 0"):
        bench.main(["--quick", "--set", "agent.lr=-1", "--out", str(tmp_path / "b")])
    assert not (tmp_path / "b").exists()  # nothing was started or written
    with pytest.raises(SystemExit, match="fqi_trees: agent.regressor = 'extra_trees' needs state vectors"):
        bench.main(["--env", "level1_pixels", "--quick", "--agents", "dqn", "fqi_trees", "--out", str(tmp_path / "c")])
    assert not (tmp_path / "c").exists()


def test_the_loop_profile_times_every_part_of_the_current_loop(capsys):
    """benchmarks/profile_loop wraps the loop's parts by name: a renamed part must fail here."""
    from benchmarks import profile_loop

    profile_loop.main(["experiment=cartpole_dqn", "total_steps=600", "agent.learning_starts=100",
                       "agent.gradient_steps=8", "agent.train_freq=64", "eval.every_steps=0", "eval.episodes=1"])
    out = capsys.readouterr().out
    calls = {line.split()[0]: int(line.split()[3]) for line in out.splitlines()[1:] if "calls" in line}
    assert out.startswith("600 env steps")
    assert calls["SyncVectorEnv.step"] == 600 and calls["ReplayMemory.add"] == 600
    assert calls["FastDQNAgent.learn"] == calls["FastDQNAgent.update_many"] > 0  # the speed path ran
    assert calls["RunContext.tick"] == 600 and calls["DQNAgent.act"] > 0


def test_every_time_to_threshold_variant_composes_and_a_variant_may_change_a_common_key(tmp_path):
    from benchmarks import time_to_threshold as t2t
    from orbcatch.config.compose import compose_config

    threads, freqs = {}, {}
    for task in t2t.TASKS:
        for variant in t2t.VARIANTS:
            overrides = t2t.run_overrides(task, variant, 1, ["total_steps=123"], tmp_path / variant)
            cfg = compose_config([o for o in overrides if not o.startswith("hydra.")])
            assert (cfg.seed, cfg.total_steps, cfg.eval.video) == (1, 123, False)
            threads[task, variant] = cfg.torch_threads
            freqs[task, variant] = cfg.agent.train_freq
    # COMMON pins one thread; the SB3 two-thread variant comes after it and wins
    assert threads["level1", "sb3_mainjob_t2"] == threads["level1", "sb3_mainjob_t2_tf8"] == 2
    assert threads["level1", "sb3_mainjob"] == 1
    assert {n for (_, v), n in threads.items() if "_t2" not in v} == {1}
    # the _tf8 variants, and only they, update every 8 env steps (the main job: every 4)
    assert {v for (t, v), f in freqs.items() if t == "level1" and f == 8} == {"ours_tf8", "ours_split_tf8", "sb3_mainjob_t2_tf8"}
    assert freqs["level1", "ours"] == freqs["level1", "ours_split"] == 4


def test_the_layer_split_counts_the_same_flops_as_the_whole_update_and_feeds_each_layer_its_input():
    """benchmarks.conv_layers: its layers' FLOPs in one update add up to benchmarks.flops' count of
    the whole update (5 F - F_1 with Double DQN: forwards on s, s' twice, backward 2 F less the first
    layer's input gradient), and each layer is timed on the shape the network gives it."""
    import torch

    from benchmarks import conv_layers, flops

    rows = conv_layers.measure("small_cnn_64", repeats=1, peak=80.0)
    assert [r["layer"] for r in rows] == ["conv 4->16 8x8/4 on (64, 64)", "conv 16->32 4x4/2 on (15, 15)",
                                          "linear 1152->256", "linear 256->3"]
    net = conv_layers.q_network(conv_layers.compose_config(["seed=0"]), (4, 64, 64), 3)
    per_sample, layers = flops.forward_flops(net, net.scale(torch.zeros(1, 4, 64, 64, dtype=torch.uint8)))
    batch = rows[0]["batch"]
    assert batch == 32
    whole = batch * (5 * per_sample - layers[0][1])  # 424.9 MFLOP: docs/benchmark.md's figure
    assert abs(sum(r["update_mflop"] for r in rows) * 1e6 - whole) < 1.0
    assert round(whole / 1e6, 1) == 424.9
    # one update = the online pass with its backward + two graph-free forwards (Double DQN): the
    # timed parts are summed that way (their values are timings, not checked here)
    assert all(abs(r["update_ms"] - (r["fb_ms"] + 2 * r["fwd_ms"])) < 1e-9 for r in rows)
    assert [round(r["update_mflop"] / r["mflop_fwd"], 6) for r in rows] == [4.0, 5.0, 5.0, 5.0]
