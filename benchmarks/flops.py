"""The limit: the FLOPs of one DQN update per network, this CPU's throughput, the update's fraction of it.

    taskset -c 1 python -m benchmarks.flops                       # every network, one torch thread
    taskset -c 1 python -m benchmarks.flops --nets small_cnn_64 --repeats 60

FLOPs of one gradient step (a multiply-add is 2 FLOPs; only convolutions and matrix products are
counted, the elementwise ops -- ReLU, bias, loss, Adam -- are a few per parameter or activation):

    F_update = F(online, s) + F(target, s') [+ F(online, s') with Double DQN] + B(online, s),
    B = 2 F - F_1 (the gradients of the activations and of the weights; the first layer F_1 needs no
    input gradient)

``F`` is counted analytically from the layer shapes (conv: 2 C_in k^2 C_out H_out W_out per sample;
linear: 2 n_in n_out) and cross-checked with ``torch.utils.flop_counter.FlopCounterMode`` around the
real ``update_many``.  Throughput at one thread: a big ``torch.mm`` (the peak), and the network alone
on a fixed float batch (online forward + backward, target forward [+ Double DQN's forward]: the same
conv/matmul shapes, nothing else).  Then the real update (``agent.learn(memory, ...)`` on a replay
memory filled from the env, as ``orbcatch/dqn/loop.py`` calls it) and where its time goes beyond
the arithmetic: sampling, the uint8 -> float conversion, the optimizer step, the rest (Python,
small ops).
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402
from torch import nn  # noqa: E402
from torch.utils.flop_counter import FlopCounterMode  # noqa: E402

from orbcatch.config.build import env_factory, vector_env  # noqa: E402
from orbcatch.config.compose import compose_config  # noqa: E402
from orbcatch.dqn.aux_state import state_targets  # noqa: E402
from orbcatch.dqn.build import dqn_agent, replay_memory  # noqa: E402
from orbcatch.dqn.networks import ConvQNetwork  # noqa: E402
from orbcatch.experiment.process import configure_process  # noqa: E402

# name: (overrides, fill steps); batch, gradient_steps and Double DQN as the preset sets them
NETS: dict[str, tuple[list[str], int]] = {
    "small_cnn_64": ([], 3000),  # the main job: gray 64x64 x 4, Double DQN, batch 32
    "small_cnn_84": (["preprocess=gray84_stack4"], 3000),
    # the main job with bigger batches: the cost per sample (a learner-bound split could update
    # half as often on twice the batch, the same samples per env step)
    "small_cnn_64_b64": (["agent.batch_size=64"], 3000),
    "small_cnn_64_b128": (["agent.batch_size=128"], 3000),
    "nature_cnn_64": (["model=nature_cnn"], 3000),
    "nature_cnn_84": (["model=nature_cnn", "preprocess=gray84_stack4"], 3000),
    "mlp_cartpole_256": (["experiment=cartpole_dqn"], 5000),  # the zoo's [256, 256], a burst of 128
    "mlp_cartpole_64": (["experiment=cartpole_dqn", "model.hidden_sizes=[64,64]"], 5000),
}


def best_seconds(fn: Callable[[], object], repeats: int, warmup: int = 3) -> float:
    """The least CPU time of this thread over ``repeats`` calls (``time.thread_time``: on a core shared
    with other processes wall-clock counts their time slices too, and the least is the call the
    others disturbed least; one torch thread computes in this thread)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.thread_time()
        fn()
        times.append(time.thread_time() - start)
    return min(times)


def forward_flops(net: nn.Module, example: torch.Tensor) -> tuple[int, list[tuple[str, int]]]:
    """Analytic FLOPs of one forward pass per sample, and per layer, from the layers' shapes."""
    layers: list[tuple[str, int]] = []

    def hook(module: nn.Module, inputs: tuple[torch.Tensor, ...], output: torch.Tensor) -> None:
        c_in, (kh, kw) = module.in_channels // module.groups, module.kernel_size
        _, c_out, h, w = output.shape
        layers.append((f"conv {c_out}x{kh}x{kw}/{module.stride[0]} -> {h}x{w}", 2 * c_in * kh * kw * c_out * h * w))

    handles = [m.register_forward_hook(hook) for m in net.modules() if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        net(example[:1])
    for h in handles:
        h.remove()
    # the Q head and the MLP call F.linear on the weights (no module call, no hook): from the shapes
    layers += [(f"linear {m.in_features}->{m.out_features}", 2 * m.in_features * m.out_features)
               for m in net.modules() if isinstance(m, nn.Linear)]
    return sum(f for _, f in layers), layers


def peak_mm(n: int = 2048, repeats: int = 5) -> float:
    """GFLOP/s of an n x n by n x n float32 product (the CPU's achievable peak at this thread count)."""
    a, b = torch.randn(n, n), torch.randn(n, n)
    return 2 * n ** 3 / best_seconds(lambda: torch.mm(a, b), repeats, warmup=2) / 1e9


def filled_memory(cfg, steps: int):
    """A replay memory filled by random play on the run's own env (real frames, not random bytes:
    the same update ran 20 vs 15.5 ms on random vs real stacks, docs/benchmark.md)."""
    envs = vector_env(env_factory(cfg), 1)
    memory = replay_memory(cfg, envs.single_observation_space, 1)
    obs, _ = envs.reset(seed=cfg.seed)
    aux = state_targets(envs) if memory.aux_dim else None  # the aux state loss's x(s), as the loop stores it
    rng = np.random.default_rng(0)
    for _ in range(steps):
        actions = rng.integers(0, envs.single_action_space.n, 1)
        next_obs, rewards, terminated, truncated, infos = envs.step(actions)
        real_next = next_obs.copy() if "_final_obs" in infos else next_obs
        if "_final_obs" in infos:
            for i in np.flatnonzero(infos["_final_obs"]):
                real_next[i] = infos["final_obs"][i]
        memory.add(obs, actions, rewards, real_next, terminated, truncated, aux)
        obs = next_obs
        aux = state_targets(envs) if memory.aux_dim else None
    envs.close()
    return memory, envs.single_observation_space.shape, int(envs.single_action_space.n)


def as_float_input(net: nn.Module, obs: np.ndarray) -> torch.Tensor:
    """The network's own input layout, prepared once (what ``forward`` does to the bytes)."""
    return net.scale(torch.as_tensor(obs)) if isinstance(net, ConvQNetwork) else torch.as_tensor(obs).float()


def body(net: nn.Module, x: torch.Tensor) -> torch.Tensor:
    """Q-values from float input: the convolutions and products only (no byte conversion)."""
    return net.head(net.torso(x)) if isinstance(net, ConvQNetwork) else net(x)


def measure(name: str, repeats: int, peak: float) -> dict:
    overrides, fill = NETS[name]
    cfg = compose_config([*overrides, "seed=0", f"torch_threads={torch.get_num_threads()}"])
    configure_process(cfg)  # as a run: the thread count, and keep_heap (without it: page faults per update)
    a = cfg.agent
    batch_size, n_updates, double = int(a.batch_size), int(a.gradient_steps), bool(a.double_dqn)
    memory, obs_shape, n_actions = filled_memory(cfg, fill)
    agent = dqn_agent(cfg, obs_shape, n_actions, torch.device("cpu"))
    net, target = agent.q_network, agent.target_network
    batch = memory.sample(n_updates * batch_size)

    # --- FLOPs: analytic, and counted on the real update
    per_sample, layers = forward_flops(net, torch.as_tensor(batch.obs))
    f = per_sample * batch_size
    # online F + target F [+ Double DQN's F] + backward 2F, less the first layer's input gradient
    analytic = f * (4 + (1 if double else 0)) - layers[0][1] * batch_size
    with FlopCounterMode(display=False) as counter:
        agent.update_many(batch, n_updates)
    counted = counter.get_total_flops() / n_updates

    # --- the network alone on a fixed float batch: the same shapes, nothing else
    # as update_many computes: one target forward on every s' of the burst, then per step the
    # online forward and backward on s (and Double DQN's online forward on s')
    x = as_float_input(net, batch.obs).split(batch_size)
    x_next = as_float_input(net, batch.next_obs)
    x_next_k = x_next.split(batch_size)

    def network_alone() -> None:
        with torch.no_grad():
            body(target, x_next)
        for k in range(n_updates):
            if double:
                with torch.no_grad():
                    body(net, x_next_k[k])
            body(net, x[k]).sum().backward()

    t_net = best_seconds(network_alone, max(3, repeats // n_updates)) / n_updates
    agent.optimizer.zero_grad()

    # --- the real update, as the loop calls it (sampling included), per gradient step
    t_learn = best_seconds(lambda: agent.learn(memory, n_updates, batch_size), max(3, repeats // n_updates)) / n_updates
    t_sample = best_seconds(lambda: memory.sample(n_updates * batch_size), repeats) / n_updates
    t_update = best_seconds(lambda: agent.update_many(batch, n_updates), max(3, repeats // n_updates)) / n_updates
    obs_bytes = torch.as_tensor(batch.obs[:batch_size])
    t_convert = 0.0
    if isinstance(net, ConvQNetwork):  # ConvQNetwork.scale's byte -> float copy and layout change:
        # per step s (online) and s' (once for the burst, for both networks with Double DQN)
        t_convert = 2 * best_seconds(lambda: net.scale(obs_bytes), repeats)
    t_step = best_seconds(agent.optimizer.step, repeats)
    t_clip = best_seconds(agent.clip_gradient, repeats)
    params = sum(p.numel() for p in net.parameters())
    return {"name": name, "batch": batch_size, "n_updates": n_updates, "double": double, "params": params,
            "layers": layers, "per_sample": per_sample, "analytic": analytic, "counted": counted,
            "t_limit": analytic / (peak * 1e9), "t_net": t_net, "t_learn": t_learn, "t_sample": t_sample,
            "t_update": t_update, "t_convert": t_convert, "t_step": t_step, "t_clip": t_clip}


def report(r: dict, peak: float) -> None:
    ms = 1e3
    print(f"\n== {r['name']}: batch {r['batch']}, {r['n_updates']} gradient step(s) per learn, "
          f"Double DQN {'on' if r['double'] else 'off'}, {r['params']:,} parameters")
    for layer, flops in r["layers"]:
        print(f"   {layer:34s} {flops / 1e6:9.3f} MFLOP per sample (forward)")
    print(f"   forward {r['per_sample'] / 1e6:.3f} MFLOP per sample; one update (analytic) "
          f"{r['analytic'] / 1e6:.2f} MFLOP; FlopCounterMode on update_many {r['counted'] / 1e6:.2f} MFLOP")
    rest = r["t_update"] - r["t_net"] - r["t_convert"] - r["t_step"] - r["t_clip"]
    print(f"   limit at the mm peak ({peak:.1f} GFLOP/s)      {r['t_limit'] * ms:8.3f} ms")
    print(f"   network alone (same shapes, float input)    {r['t_net'] * ms:8.3f} ms  "
          f"({r['analytic'] / r['t_net'] / 1e9:.1f} GFLOP/s)")
    print(f"   real update per gradient step (learn)       {r['t_learn'] * ms:8.3f} ms  "
          f"({r['analytic'] / r['t_learn'] / 1e9:.1f} GFLOP/s): {r['t_learn'] / r['t_limit']:.1f}x the limit, "
          f"{r['t_learn'] / r['t_net']:.2f}x the network alone")
    print(f"     replay sampling                           {r['t_sample'] * ms:8.3f} ms")
    print(f"     update_many on a sampled batch            {r['t_update'] * ms:8.3f} ms, of which:")
    print(f"       convolutions/products (network alone)   {r['t_net'] * ms:8.3f} ms")
    print(f"       uint8 -> float, channels-last           {r['t_convert'] * ms:8.3f} ms")
    print(f"       optimizer step (fused Adam)             {r['t_step'] * ms:8.3f} ms")
    print(f"       gradient norm / clipping                {r['t_clip'] * ms:8.3f} ms")
    print(f"       the rest (Python, loss, targets, ops)   {rest * ms:8.3f} ms")


def prepared_cli(description: str, nets: list[str], default: list[str]) -> tuple[argparse.Namespace, float]:
    """The options of this script and of ``benchmarks.conv_layers`` (--nets, --repeats, --threads),
    the thread count set, and this CPU's mm peak at it (GFLOP/s)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--nets", nargs="+", default=default, choices=nets)
    parser.add_argument("--repeats", type=int, default=40, help="timed calls per figure (the least is kept)")
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    return args, max(peak_mm(1024), peak_mm(2048))


def main() -> None:
    args, peak = prepared_cli(__doc__.splitlines()[0], list(NETS), list(NETS))
    print(f"torch {torch.__version__}, {args.threads} thread(s); peak: torch.mm float32 (the better of 1024^2 "
          f"and 2048^2) {peak:.1f} GFLOP/s; CPU time per call, the least of --repeats; "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    rows = []
    for name in args.nets:
        r = measure(name, args.repeats, peak)
        report(r, peak)
        rows.append(r)
    print("\n| network | input | batch | MFLOP per update | mm peak limit ms | network alone ms | real update ms | "
          "update / limit (fraction of the peak) | update / network alone | sampling ms | not conv/matmul ms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        net, _, size = r["name"].split("_b")[0].rpartition("_")
        inp = f"{size}x{size}x4" if "cnn" in net else "4 floats"
        print(f"| {net if 'cnn' in net else r['name']} | {inp} | {r['batch']} | {r['analytic'] / 1e6:.2f} ({r['counted'] / 1e6:.2f} counted) | "
              f"{r['t_limit'] * 1e3:.3f} | {r['t_net'] * 1e3:.3f} | {r['t_learn'] * 1e3:.3f} | "
              f"{r['t_learn'] / r['t_limit']:.1f}x ({r['t_limit'] / r['t_learn']:.0%}) | {r['t_learn'] / r['t_net']:.2f}x | {r['t_sample'] * 1e3:.3f} | "
              f"{(r['t_learn'] - r['t_net']) * 1e3:.3f} |")
    print(f"\nload average at the end {', '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
