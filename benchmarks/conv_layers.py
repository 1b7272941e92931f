"""Why an update stays above the FLOP limit: each layer's own throughput, at the update's batch.

    taskset -c 1 python -m benchmarks.conv_layers                      # the main job's small_cnn, 64x64
    taskset -c 1 python -m benchmarks.conv_layers --nets small_cnn_64 nature_cnn_84 --repeats 60

``benchmarks.flops`` compares one whole update with the limit (its FLOPs at the ``torch.mm`` peak).
This script splits the network alone into its layers, each timed on its own with the shapes and the
memory layout (channels_last) a run gives it, in the two ways one DQN update uses it:

* forward without a graph (the target network on s', Double DQN's online argmax on s'), and
* forward and backward (the online network on s): the weight gradient, and the input gradient for
  every layer but the first (the frames need none), ``B = 2 F - F_1`` as in ``benchmarks.flops``.

The update's arithmetic is then ``sum(fwd+bwd) + k * sum(fwd)`` with k = 2 (Double DQN) or 1, which
is the network alone less the ReLUs, flatten and the Q head's tiny output layer.  A layer's GFLOP/s
against the peak tells what no code around the network can recover: when every layer runs below
the peak, the update cannot reach the limit however little the rest costs.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import torch  # noqa: E402
from torch import nn  # noqa: E402

from benchmarks.flops import NETS, best_seconds, forward_flops, prepared_cli  # noqa: E402
from orbcatch.config.build import env_factory, q_network  # noqa: E402
from orbcatch.config.compose import compose_config  # noqa: E402


def layer_inputs(net: nn.Module, example: torch.Tensor) -> list[tuple[nn.Module, torch.Tensor]]:
    """Every conv and linear layer of ``net`` (a ``ConvQNetwork``) with the input it gets on
    ``example`` (a float batch from ``net.scale``): the torso's convolutions in order, then the Q
    head's two linear layers (the head calls ``F.linear`` on their weights, so they are fed here)."""
    seen: list[tuple[nn.Module, torch.Tensor]] = []

    def hook(module: nn.Module, inputs: tuple[torch.Tensor, ...]) -> None:
        seen.append((module, inputs[0].detach().clone(memory_format=torch.preserve_format)))

    handles = [m.register_forward_pre_hook(hook) for m in net.torso if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        z = net.torso(example)
        for h in handles:
            h.remove()
        for linear in (net.head.fc, net.head.out):
            seen.append((linear, z.clone()))
            z = torch.relu(linear(z))
    return seen


def measure(name: str, repeats: int, peak: float) -> list[dict]:
    overrides, _ = NETS[name]
    cfg = compose_config([*overrides, "seed=0", f"torch_threads={torch.get_num_threads()}"])
    env = env_factory(cfg)()
    obs_shape, n_actions = env.observation_space.shape, int(env.action_space.n)
    env.close()
    net = q_network(cfg, obs_shape, n_actions)
    batch = int(cfg.agent.batch_size)
    frames = torch.randint(0, 256, (batch, *obs_shape), dtype=torch.uint8)
    example = net.scale(frames)
    forwards = 2 if cfg.agent.get("double_dqn") else 1
    rows, per_sample = [], [f for _, f in forward_flops(net, example)[1]]  # the same order as the layers
    for i, (module, x) in enumerate(layer_inputs(net, example)):
        f = per_sample[i] * batch
        x_grad = x.clone(memory_format=torch.preserve_format).requires_grad_(i > 0)

        def fwd(module=module, x=x) -> None:
            with torch.no_grad():
                module(x)

        def fwd_bwd(module=module, x_grad=x_grad) -> None:
            module.zero_grad(set_to_none=True)
            x_grad.grad = None
            module(x_grad).sum().backward()

        bwd_flops = 2 * f if i > 0 else f  # weights' gradient, and the input's but for the first layer
        t_fwd, t_fb = best_seconds(fwd, repeats), best_seconds(fwd_bwd, repeats)
        what = (f"conv {module.in_channels}->{module.out_channels} {module.kernel_size[0]}x{module.kernel_size[1]}"
                f"/{module.stride[0]} on {tuple(x.shape[2:])}" if isinstance(module, nn.Conv2d)
                else f"linear {module.in_features}->{module.out_features}")
        rows.append({"net": name, "layer": what, "batch": batch, "mflop_fwd": f / 1e6, "fwd_ms": 1e3 * t_fwd,
                     "fwd_gflops": f / t_fwd / 1e9, "fb_ms": 1e3 * t_fb, "fb_gflops": (f + bwd_flops) / t_fb / 1e9,
                     "update_ms": 1e3 * (t_fb + forwards * t_fwd),
                     "update_mflop": (f + bwd_flops + forwards * f) / 1e6, "peak": peak})
    return rows


def report(rows: list[dict]) -> None:
    peak = rows[0]["peak"]
    print(f"\n{rows[0]['net']}, batch {rows[0]['batch']} (mm peak {peak:.1f} GFLOP/s)")
    print("| layer | MFLOP forward | forward | forward GFLOP/s (of peak) | forward+backward | its GFLOP/s (of peak) "
          "| in one update (ms) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['layer']} | {r['mflop_fwd']:.1f} | {r['fwd_ms']:.2f} ms | {r['fwd_gflops']:.0f} "
              f"({r['fwd_gflops'] / peak:.0%}) | {r['fb_ms']:.2f} ms | {r['fb_gflops']:.0f} ({r['fb_gflops'] / peak:.0%}) "
              f"| {r['update_ms']:.2f} |")
    total_ms = sum(r["update_ms"] for r in rows)
    total_mflop = sum(r["update_mflop"] for r in rows)
    limit_ms = total_mflop / peak
    print(f"| **the layers in one update** | {total_mflop:.0f} MFLOP | | | | {total_mflop / total_ms:.0f} "
          f"({total_mflop / total_ms / peak:.0%}) | **{total_ms:.2f}** = {total_ms / limit_ms:.2f}x the limit "
          f"({limit_ms:.2f} ms) |")


def main() -> None:
    args, peak = prepared_cli(__doc__.splitlines()[0], [n for n in NETS if "cnn" in n], ["small_cnn_64"])
    print(f"torch {torch.__version__}, {args.threads} thread(s); CPU time per call, the least of --repeats; "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    for name in args.nets:
        report(measure(name, args.repeats, peak))


if __name__ == "__main__":
    main()
