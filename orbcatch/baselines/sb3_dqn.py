"""stable-baselines3's DQN on our own pipeline: the reference baseline, not a fork.

SB3 trains on ``DummyVecEnv([ctx.env_factory])`` -- the very env, preprocessing, seeds and
budget of our DQN -- and a callback hands every ended episode to the run context's
``log_episodes`` and calls its ``maybe_evaluate``, so evaluation, TensorBoard tags, checkpoints and ``eval.json``
are the shared ones.  Our DQN's config keys map onto SB3's arguments:

| ours (conf/agent/dqn.yaml) | SB3 ``DQN(...)`` |
|---|---|
| lr, gamma, batch_size, buffer_size, learning_starts, tau | learning_rate, gamma, batch_size, buffer_size, learning_starts, tau |
| train_freq, gradient_steps (env steps, all envs) | train_freq (vector steps = train_freq / num_envs), gradient_steps |
| target_update_interval | target_update_interval |
| exploration_fraction, initial_epsilon, final_epsilon | exploration_fraction, exploration_initial_eps, exploration_final_eps |
| max_grad_norm (null: off) | max_grad_norm (inf) |
| n_step | n_steps |
| optimizer=adam, adam_eps / rmsprop | policy_kwargs optimizer_class / optimizer_kwargs |
| model=mlp hidden_sizes | MlpPolicy, net_arch=hidden_sizes (the same layers) |
| model=nature_cnn | CnnPolicy with SB3's NatureCNN (the same layers: 3 convs, fc 512, linear) |
| model=small_cnn | CnnPolicy with ``SmallCNN`` below (our layers as an SB3 features extractor) |

SB3 DQN has no Double DQN, prioritized replay, dueling head or MSE loss (it always uses the
Huber loss): when one is asked for, the run logs a WARNING line and runs without it.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from omegaconf import DictConfig, OmegaConf
from stable_baselines3 import DQN
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import DummyVecEnv
from torch import nn

from orbcatch.config.build import env_factory
from orbcatch.errors import ConfigError
from orbcatch.experiment.context import RunContext
from orbcatch.experiment.episode_info import as_final_info
from orbcatch.plugins import epsilon_greedy

log = logging.getLogger("orbcatch")


class SmallCNN(BaseFeaturesExtractor):
    """Mnih et al. 2013 torso (16x8x8/4, 32x4x4/2, fc 256), as our ``small_cnn``."""

    def __init__(self, observation_space: spaces.Box, features_dim: int = 256) -> None:
        super().__init__(observation_space, features_dim)
        c = observation_space.shape[0]
        self.cnn = nn.Sequential(nn.Conv2d(c, 16, 8, 4), nn.ReLU(), nn.Conv2d(16, 32, 4, 2), nn.ReLU(), nn.Flatten())
        with torch.no_grad():
            n = self.cnn(torch.zeros(1, *observation_space.shape)).shape[1]
        self.linear = nn.Sequential(nn.Linear(n, features_dim), nn.ReLU())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.linear(self.cnn(observations))


def sb3_arguments(cfg: DictConfig) -> tuple[str, dict[str, Any], list[str]]:
    """(policy, DQN keyword arguments, warnings) for our config (the table above)."""
    a, m, n_envs = cfg.agent, cfg.model, int(cfg.num_envs)
    warnings = []
    target = str(m._target_).rsplit(".", 1)[-1]
    policy_kwargs: dict[str, Any] = {}
    if target == "mlp":
        policy, policy_kwargs["net_arch"] = "MlpPolicy", list(m.hidden_sizes)
    elif target in ("nature_cnn", "small_cnn"):
        policy, policy_kwargs["net_arch"] = "CnnPolicy", []
        if target == "small_cnn":
            policy_kwargs.update(features_extractor_class=SmallCNN,
                                 features_extractor_kwargs={"features_dim": int(m.get("hidden", 256))})
        elif int(m.get("hidden", 512)) != 512:
            warnings.append(f"model.hidden = {m.hidden}: SB3's NatureCNN has fc 512")
    else:
        raise ConfigError(f"model {m._target_} has no SB3 equivalent; allowed: orbcatch.dqn.networks.mlp, "
                         "nature_cnn, small_cnn")
    if m.get("dueling"):
        warnings.append("model.dueling = true: SB3 DQN has no dueling head, running a plain Q head")
    if a.double_dqn:
        warnings.append("agent.double_dqn = true: SB3 DQN has no Double DQN, running DQN targets")
    if a.prioritized:
        warnings.append("agent.prioritized = true: SB3 DQN has no prioritized replay, sampling uniformly")
    if a.get("actor_learner"):
        warnings.append("agent.actor_learner = true: SB3 DQN acts and learns in one process")
    if a.get("augment"):
        warnings.append(f"agent.augment = {a.augment}: SB3 DQN has no augmentation, learning from the frames as seen")
    if a.loss != "huber":
        warnings.append(f"agent.loss = {a.loss}: SB3 DQN always uses the Huber loss")
    if a.train_freq % n_envs:
        warnings.append(f"agent.train_freq = {a.train_freq} is not a multiple of num_envs = {n_envs}")
    if a.optimizer == "adam":
        policy_kwargs.update(optimizer_class=torch.optim.Adam, optimizer_kwargs={"eps": float(a.adam_eps)})
    else:
        policy_kwargs.update(optimizer_class=torch.optim.RMSprop,
                             optimizer_kwargs={"alpha": 0.95, "eps": 0.01, "centered": True})
    kwargs = dict(learning_rate=float(a.lr), gamma=float(a.gamma), batch_size=int(a.batch_size),
                  buffer_size=int(a.buffer_size), learning_starts=int(a.learning_starts), tau=float(a.tau),
                  train_freq=max(1, int(a.train_freq) // n_envs), gradient_steps=int(a.gradient_steps),
                  target_update_interval=int(a.target_update_interval), n_steps=int(a.n_step),
                  exploration_fraction=float(a.exploration_fraction),
                  exploration_initial_eps=float(a.initial_epsilon), exploration_final_eps=float(a.final_epsilon),
                  max_grad_norm=float(a.max_grad_norm) if a.max_grad_norm else float("inf"),
                  policy_kwargs=policy_kwargs)
    return policy, kwargs, warnings


def build_model(cfg: DictConfig, venv: Any, device: torch.device, warn: bool = True):
    policy, kwargs, warnings = sb3_arguments(cfg)
    if warn:
        for line in warnings:
            log.warning("sb3_dqn differs from our DQN: %s", line)
    return DQN(policy, venv, seed=int(cfg.seed), device=device, verbose=0, **kwargs)


class SB3Agent:
    """The agent interface (orbcatch.registry.Agent) (act, state_dict, load_state_dict, target_lag) over an SB3 DQN."""

    def __init__(self, model: Any, seed: int = 0) -> None:
        self.model, self.rng = model, np.random.default_rng(seed)
        self.n_actions = int(model.action_space.n)

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        return epsilon_greedy(lambda: self.greedy(obs), len(obs), self.n_actions, epsilon,
                              self.rng if rng is None else rng)

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        q = self.model.q_net(torch.as_tensor(obs, device=self.model.device))  # (batch, n_actions)
        return q.argmax(dim=1).cpu().numpy()

    def target_lag(self) -> float:
        with torch.no_grad():
            return float(sum(((a - b) ** 2).sum() for a, b in zip(self.model.q_net.parameters(),
                                                                    self.model.q_net_target.parameters())) ** 0.5)

    COUNTERS = ("num_timesteps", "_n_updates", "_n_calls", "_episode_num", "exploration_rate",
                "_current_progress_remaining")

    def state_dict(self) -> dict[str, Any]:
        """SB3's own state, as plain data: the policy (q_net, q_net_target), its optimiser, the
        counters its schedules read, and the action space's sampling stream."""
        m = self.model
        return {"policy": m.policy.state_dict(), "optimizer": m.policy.optimizer.state_dict(),
                "n_updates": int(m._n_updates), "counters": {k: getattr(m, k) for k in self.COUNTERS},
                "action_space_rng": m.action_space.np_random.bit_generator.state,
                "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        m = self.model
        m.policy.load_state_dict(state["policy"])
        m._n_updates = int(state["n_updates"])
        if "optimizer" in state:
            m.policy.optimizer.load_state_dict(state["optimizer"])
        for key, value in (state.get("counters") or {}).items():
            setattr(m, key, value)
        if "action_space_rng" in state:
            m.action_space.np_random.bit_generator.state = state["action_space_rng"]
        self.rng.bit_generator.state = state["rng"]


class SB3Replay:
    """SB3's replay buffer as a memory of the run context (saved with checkpoint.save_replay)."""

    ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")

    def __init__(self, model: Any) -> None:
        self.buffer = model.replay_buffer

    def state_dict(self) -> dict[str, Any]:
        rb = self.buffer
        n = rb.buffer_size if rb.full else rb.pos
        return {"pos": int(rb.pos), "full": bool(rb.full),
                **{k: getattr(rb, k)[:n] for k in self.ARRAYS if getattr(rb, k, None) is not None}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        rb = self.buffer
        for key in self.ARRAYS:
            if key in state and getattr(rb, key, None) is not None:
                getattr(rb, key)[: len(state[key])] = state[key]
        rb.pos, rb.full = int(state["pos"]), bool(state["full"])


def run_callback(ctx: RunContext, agent: SB3Agent, step0: int, replay: SB3Replay):
    class RunCallback(BaseCallback):
        """Every env step: episodes -> ctx.log_episodes; losses; progress; ctx.maybe_evaluate."""

        def _on_training_start(self) -> None:
            self.start_time, self.next_log = time.perf_counter(), 100 * (self.model._n_updates // 100 + 1)

        def _on_step(self) -> bool:
            step = self.num_timesteps  # SB3 counts on from the resumed step (reset_num_timesteps=False)
            ended = [info for info, done in zip(self.locals["infos"], self.locals["dones"]) if done]
            if ended:
                ctx.log_episodes(*as_final_info(ended), step)
            if self.model._n_updates >= self.next_log:  # every 100 updates, as our loop
                self.next_log += 100
                loss = self.model.logger.name_to_value.get("train/loss")
                if loss is not None:
                    ctx.logger.scalar("losses/td_loss", loss, step)
                ctx.logger.scalars({"losses/target_lag": agent.target_lag(), "charts/SPS": ctx.sps}, step)
            sps = (self.num_timesteps - step0) / max(time.perf_counter() - self.start_time, 1e-9)
            ctx.tick(step, epsilon=self.model.exploration_rate, sps=sps)
            ctx.maybe_evaluate(agent, step, replay, self.model.env, self.locals["new_obs"],
                               episode_starts=self.locals["dones"].tolist())
            return not ctx.training_done(step)  # SB3 would finish its train_freq rollout: stop at the budget

    return RunCallback()


def replay_bytes_per_transition(model: Any) -> float:
    rb = model.replay_buffer
    arrays = [getattr(rb, k) for k in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")
              if getattr(rb, k, None) is not None]
    return float(sum(x.nbytes for x in arrays) / rb.buffer_size)


def train_sb3_dqn(ctx: RunContext) -> dict[str, Any]:
    cfg = ctx.cfg
    venv = DummyVecEnv([ctx.env_factory for _ in range(int(cfg.num_envs))])
    model = build_model(cfg, venv, ctx.device)
    agent, replay = SB3Agent(model, cfg.seed), SB3Replay(model)
    ctx.log_start(model.q_net)
    step0 = ctx.restore(agent, replay)  # SB3's policy, optimiser, counters (and its buffer, if saved)
    if step0 and (ctx.resume_state or {}).get("envs"):  # the episodes it was in
        model._last_obs = ctx.restore_envs(venv, None)
        saved = ctx.resume_state.get("loop") or {}
        model._last_episode_starts = np.asarray(saved.get("episode_starts", [False] * int(cfg.num_envs)))
    if step0 < int(cfg.total_steps):
        model.learn(total_timesteps=int(cfg.total_steps) - step0, callback=run_callback(ctx, agent, step0, replay),
                    log_interval=None, reset_num_timesteps=not step0)
    step = int(model.num_timesteps)
    venv.close()
    return ctx.finish(agent, step, replay, extra={"updates": int(model._n_updates),
                                                "replay_bytes_per_transition": replay_bytes_per_transition(model)})


def load_sb3_agent(cfg: DictConfig, device: torch.device) -> SB3Agent:
    """An SB3Agent for a checkpointed sb3_dqn run's config (evaluation: a tiny replay buffer)."""
    venv = DummyVecEnv([env_factory(cfg)])
    with_small_buffer = OmegaConf.merge(cfg, {"agent": {"buffer_size": max(int(cfg.agent.batch_size), 64)}})
    agent = SB3Agent(build_model(with_small_buffer, venv, device, warn=False), cfg.seed)
    venv.close()
    return agent
