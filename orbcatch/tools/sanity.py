"""``python -m orbcatch.tools.sanity [overrides]``: the classic DQN checks in under a minute, pass/fail each.

    python -m orbcatch.tools.sanity                         # the default configuration
    python -m orbcatch.tools.sanity env=level3 model=nature_cnn
    python -m orbcatch.tools.sanity agent.lr=1e-9           # fails: loss_decreases

* ``config``         -- the values check_dqn accepts (the same one-line errors as train.py);
* ``plugins``        -- reward fn, wrappers, network and exploration pass their interface checks;
* ``overfit_batch``  -- the network fits fixed random targets on one batch of distinct states
  (at most 16, Adam, lr 3e-3): it can tell the observations apart and gradients reach its weights;
* ``loss_decreases`` -- with the agent's own optimiser, loss and lr, the TD loss on one fixed
  replay sample falls: L(theta) = E[(y - Q(s, a; theta))^2] with theta^- fixed, so y is fixed;
* ``target_network`` -- theta^- differs from theta between syncs and equals it right after a hard
  sync (theta^- <- tau theta + (1 - tau) theta^- for Polyak), and the run syncs at least once;
* ``random_agent``, ``always_left`` -- baselines of the chosen level on the evaluation seeds:
  "better than chance" means a game score above both.
Exit status 0 when every check passes, 1 otherwise.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf, open_dict

from orbcatch.config.build import env_factory, q_network
from orbcatch.config.checks import check_common
from orbcatch.config.compose import compose_config
from orbcatch.dqn.build import check_dqn, dqn_agent, replay_memory
from orbcatch.errors import OrbCatchError
from orbcatch.experiment.evaluation import evaluate
from orbcatch.experiment.seeding import resolve_device, seed_everything
from orbcatch.plugins.build import target_of
from orbcatch.plugins.checks import check_plugins
from orbcatch.plugins.exploration import build_exploration
from orbcatch.tools.errors import report as report_error


@dataclass(frozen=True)
class CheckResult:
    name: str
    status: str  # PASS | FAIL | INFO
    detail: str

    def line(self) -> str:
        return f"{self.status:<5} {self.name:<15} {self.detail}"


def collect(cfg: DictConfig, factory, steps: int):
    """A replay memory of ``steps`` random-policy transitions of the run's env and preprocessing."""
    small = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    with open_dict(small):
        small.agent.buffer_size = steps + 64
    env, rng = factory(), np.random.default_rng(cfg.seed)
    memory = replay_memory(small, env.observation_space, 1)
    obs, _ = env.reset(seed=cfg.seed)
    for _ in range(steps):
        aux = env.unwrapped.state_vector()[None] if memory.aux_dim else None  # x(s), dqn/aux_state.py
        action = int(rng.integers(env.action_space.n))
        next_obs, reward, terminated, truncated, _ = env.step(action)
        memory.add(obs[None], np.array([action]), np.array([reward], np.float32), next_obs[None],
                   np.array([terminated]), np.array([truncated]), aux)
        obs = env.reset()[0] if terminated or truncated else next_obs
    env.close()
    return memory, env.observation_space, int(env.action_space.n)


def overfit_batch(cfg: DictConfig, obs: np.ndarray, n_actions: int, device, steps: int) -> CheckResult:
    states = np.unique(obs, axis=0)[:16]  # identical states with different targets cannot be fitted
    net = q_network(cfg, states.shape[1:], n_actions).to(device)
    x = torch.as_tensor(states, device=device)
    y = torch.as_tensor(np.random.default_rng(0).uniform(-1, 1, (len(states), n_actions)), dtype=torch.float32,
                        device=device)
    optimizer = torch.optim.Adam(net.parameters(), lr=3e-3)
    first = last = None
    for step in range(1, steps + 1):
        loss = torch.nn.functional.mse_loss(net(x), y)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        first, last = first if first is not None else loss.item(), loss.item()
        if last < 0.01 * first:
            break
    ok = last <= 0.05 * first
    why = "" if ok else "; expected < 5% of the start: does forward() use its input, do gradients reach every layer?"
    return CheckResult("overfit_batch", "PASS" if ok else "FAIL",
                       f"MSE to random targets on {len(states)} distinct states: {first:.4g} -> {last:.4g} "
                       f"in {step} Adam steps (lr 3e-3){why}")


def loss_decreases(cfg: DictConfig, agent, batch, updates: int) -> CheckResult:
    losses = [float(agent.update(batch)["td_loss"]) for _ in range(updates)]
    ok = np.isfinite(losses[-1]) and losses[-1] < 0.5 * losses[0]
    why = "" if ok else f"; expected < 50% of the start: is agent.lr = {cfg.agent.lr} too small, or the loss broken?"
    return CheckResult("loss_decreases", "PASS" if ok else "FAIL",
                       f"TD loss on one fixed replay sample of {len(batch.actions)}: {losses[0]:.4g} -> "
                       f"{losses[-1]:.4g} after {updates} updates (agent.lr={cfg.agent.lr}, {cfg.agent.optimizer}, "
                       f"{cfg.agent.loss}){why}")


def target_network(cfg: DictConfig, agent, obs: np.ndarray) -> CheckResult:
    a = cfg.agent
    x = torch.as_tensor(obs, device=agent.device)
    with torch.no_grad():
        between = agent.target_lag(), bool((agent.q_network(x) != agent.target_network(x)).any())
        agent.sync_target()
        after, same = agent.target_lag(), bool((agent.q_network(x) == agent.target_network(x)).all())
    syncs = (cfg.total_steps - a.learning_starts) // a.target_update_interval
    problems = []
    if not (between[0] > 0 and between[1]):
        problems.append("theta^- equals theta between syncs (it must stay fixed while theta learns)")
    if a.tau >= 1 and not (after == 0 and same):
        problems.append(f"after a hard sync ||theta - theta^-|| = {after:.3g}, expected 0")
    if a.tau < 1 and not after <= (1 - a.tau) * between[0] * (1 + 1e-4):
        problems.append(f"a Polyak sync moved theta^- by less than tau = {a.tau}")
    if syncs < 1:
        problems.append(f"the target network never syncs: agent.target_update_interval = "
                        f"{a.target_update_interval} > total_steps - learning_starts = "
                        f"{cfg.total_steps - a.learning_starts}")
    detail = (f"||theta - theta^-|| = {between[0]:.3g} between syncs, {after:.3g} after one (tau {a.tau}); "
              f"{max(syncs, 0)} syncs after learning starts")
    return CheckResult("target_network", "FAIL" if problems else "PASS",
                       "; ".join(problems) + f" ({detail})" if problems else detail)


def baselines(cfg: DictConfig, factory, n_actions: int, episodes: int) -> list[CheckResult]:
    rng = np.random.default_rng(cfg.seed)
    left = 1 if cfg.env.get("family") == "orbcatch" else 0
    out = []
    for name, policy in (("random_agent", lambda obs: rng.integers(0, n_actions, len(obs))),
                         ("always_left", lambda obs: np.full(len(obs), left))):
        r = evaluate(policy, factory, episodes, cfg.eval.seed)
        rate = f", catch rate {r['catch_rate']:.1%}" if "catch_rate" in r else ""
        out.append(CheckResult(name, "INFO", f"game score {r['return_mean']:.2f} +- {r['return_std']:.2f}{rate}, "
                                             f"length {r['length_mean']:.0f} ({episodes} episodes, seeds "
                                             f"{cfg.eval.seed}..)"))
    return out


def plugged(cfg: DictConfig) -> dict[str, str]:
    """The four plug-in slots and what fills them."""
    wrappers = OmegaConf.select(cfg, "preprocess.wrappers") or {}
    names = [target_of(w) for w in (wrappers.values() if OmegaConf.is_dict(wrappers) else wrappers)]
    return {"reward.fn": target_of(OmegaConf.select(cfg, "reward.fn")) or "none",
            "wrappers": ", ".join(n for n in names if n) or "none", "model": str(cfg.model.get("_target_")),
            "exploration": target_of(cfg.get("exploration")) or "the agent's epsilon-greedy"}


def run_sanity(cfg: DictConfig, episodes: int = 3, updates: int = 150, report=print) -> list[CheckResult]:
    """Run the checks in order, ``report`` each line as it comes; returns the results."""
    results: list[CheckResult] = []

    def add(result: CheckResult) -> None:
        results.append(result)
        report(result.line())

    if cfg.agent.get("family") != "online":
        raise OrbCatchError(f"agent.family = {cfg.agent.get('family')!r}; allowed: online (dqn, double_dqn, rainbow_lite)")
    torch.set_num_threads(int(cfg.torch_threads) if cfg.get("torch_threads") else torch.get_num_threads())
    seed_everything(cfg.seed)
    try:
        check_common(cfg)
        check_dqn(cfg)
        add(CheckResult("config", "PASS", "check_dqn accepts every value"))
    except OrbCatchError as err:
        add(CheckResult("config", "FAIL", str(err)))
    device = resolve_device(cfg.device)
    try:
        factory = env_factory(cfg)
        memory, space, n_actions = collect(cfg, factory, max(4 * cfg.agent.batch_size, 256))
        agent = dqn_agent(cfg, space.shape, n_actions, device)
        check_plugins(cfg, factory, agent.q_network, build_exploration(cfg), n_actions)
        add(CheckResult("plugins", "PASS", f"env {space.shape} {space.dtype}, {n_actions} actions; "
                                           + ", ".join(f"{k} {v}" for k, v in plugged(cfg).items())))
    except OrbCatchError as err:
        add(CheckResult("plugins", "FAIL", str(err)))
        return results
    batch = memory.sample(cfg.agent.batch_size)
    add(overfit_batch(cfg, batch.obs, n_actions, device, steps=500))
    add(loss_decreases(cfg, agent, batch, updates))
    add(target_network(cfg, agent, batch.obs))
    for result in baselines(cfg, factory, n_actions, episodes):
        add(result)
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orbcatch.tools.sanity", description=__doc__.split("\n")[0])
    parser.add_argument("overrides", nargs="*", help="Hydra overrides, as for train.py")
    parser.add_argument("--episodes", type=int, default=3, help="episodes of each baseline")
    parser.add_argument("--updates", type=int, default=150, help="updates of loss_decreases")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        cfg = compose_config(args.overrides)
    except Exception as err:  # an override Hydra refuses (unknown group option or key): one line
        print(f"error: {str(err).splitlines()[0]}", file=sys.stderr)
        return 2
    try:
        print(f"orbcatch sanity: env {cfg.env.id} {OmegaConf.select(cfg, 'env.kwargs.level.name') or ''}, "
              f"model {cfg.model._target_}, agent {cfg.agent.name}")
        results = run_sanity(cfg, args.episodes, args.updates)
    except Exception as err:  # our errors as one line, like train.py; a bug keeps its traceback
        return report_error(err)
    checks = [r for r in results if r.status != "INFO"]
    failed = [r.name for r in checks if r.status == "FAIL"]
    print(f"{len(checks) - len(failed)} of {len(checks)} checks passed"
          f"{' (failed: ' + ', '.join(failed) + ')' if failed else ''} in {time.perf_counter() - start:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
