"""The learner's side of the actor/learner split (``actor_learner.py``): loop.py's learn and sync
sections in a process of their own, on the replay memory the actor fills (shared, never copied).

``Learner.run`` makes the update due at env step g (every ``train_freq`` steps after
``learning_starts``) and the target sync due at g (every ``target_update_interval``) once the actor
has stored step g, and publishes theta every ``weight_sync_updates`` updates for the actor to act
with.  Between them it answers the actor's requests: its whole state at an evaluation, a checkpoint
or a stop, and the stop itself.  Every error goes back to the actor with its traceback
(``RemoteTraceback``); the actor re-raises it.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import pickle
import signal
import traceback
from types import SimpleNamespace
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch.dqn.build import dqn_agent
from orbcatch.dqn.shared_replay import SharedArrays, SharedReplayMemory, SharedWeights
from orbcatch.experiment.process import configure_process
from orbcatch.experiment.stop import SIGNALS
from orbcatch.plugins import linear_schedule

ACTOR_STEP, NEXT_UPDATE, STOP = 0, 1, 2  # the shared control block: what each side tells the other
POLL_S = 5e-4  # how long a waiting side sleeps between looks at the other


def threads(cfg: DictConfig) -> int:
    """One torch thread per process (a core each), unless ``torch_threads`` asks for more."""
    return int(cfg.get("torch_threads") or 1)


class RemoteTraceback(Exception):
    """The learner's traceback, as text: the ``__cause__`` of the error re-raised here."""

    def __init__(self, text: str) -> None:
        super().__init__(text)
        self.text = text

    def __str__(self) -> str:
        return f'\n"""\n{self.text}"""'


def _plain(value: Any) -> Any:
    if torch.is_tensor(value):
        value = value.detach().cpu()
        return float(value) if value.numel() == 1 else value.numpy()
    return value


class LearnerReport:
    """What ``RunContext.log_learner`` reads of the agent (``target_lag``, the gradients, Q of the
    sample), as the learner saw it: its networks live in the other process."""

    def __init__(self, agent: Any, out: dict[str, Any], obs: np.ndarray) -> None:
        self.out = {k: _plain(v) for k, v in out.items()}
        self.obs, self.q = obs, agent.q_values(obs[:256])  # (batch, *obs_shape), (batch, n_actions)
        self.lag = agent.target_lag()
        self.grads = [float(p.grad.norm()) for p in agent.q_network.parameters() if p.grad is not None]
        self.q_network = self  # for ``agent.q_network.parameters()``

    def target_lag(self) -> float:
        return self.lag

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        return self.q[:len(obs)]

    def parameters(self) -> list[SimpleNamespace]:
        return [SimpleNamespace(grad=torch.tensor(g)) for g in self.grads]


def at_step(threshold: int, start_step: int, n_envs: int) -> int:
    """The env step at which loop.py sees ``threshold`` reached (its steps go by ``n_envs``)."""
    return start_step + max(1, math.ceil((threshold - start_step) / n_envs)) * n_envs


class Learner:
    """loop.py's learn and sync sections, each run once the actor has stored the step it is due at."""

    def __init__(self, agent: Any, memory: SharedReplayMemory, weights: SharedWeights, control: np.ndarray,
                 conn: Any, a: SimpleNamespace, cadence: dict[str, int], start_step: int, n_envs: int,
                 total_steps: int) -> None:
        self.agent, self.memory, self.weights, self.control, self.conn, self.a = agent, memory, weights, control, conn, a
        self.next_update, self.next_sync = cadence["next_update"], cadence["next_sync"]
        self.start_step, self.n_envs, self.total_steps = start_step, n_envs, total_steps
        self.next_log, self.next_publish, self.stopped = agent.updates + 100, agent.updates, False

    def at_step(self, threshold: int) -> int:
        return at_step(threshold, self.start_step, self.n_envs)

    def run(self) -> None:
        self.weights.publish(self.agent.q_network)
        while True:
            step = self.at_step(min(self.next_update, self.next_sync))
            if not self.wait_for(step):
                return
            if step >= self.next_update:  # --- learn (loop.py's section, on the shared D)
                self.next_update += self.a.train_freq
                if not self.learn(step):
                    return
                self.control[NEXT_UPDATE] = self.at_step(self.next_update)
            if step >= self.next_sync:  # --- sync theta^- every C env steps
                self.next_sync += self.a.target_update_interval
                self.agent.sync_target()

    def learn(self, step: int) -> bool:
        beta = linear_schedule(self.a.per_beta0, 1.0, self.total_steps, step)
        left = self.a.gradient_steps
        while left:  # in chunks, so that theta is published every weight_sync_updates updates
            n = min(left, self.a.weight_sync_updates)
            out, batch = self.agent.learn(self.memory, n, self.a.batch_size, beta)
            left -= n
            if not torch.isfinite(out["td_loss"]):
                self.conn.send(("diverged", (step, float(out["td_loss"]))))
                return False
            if self.agent.updates >= self.next_publish:
                self.weights.publish(self.agent.q_network)
                self.next_publish = self.agent.updates + self.a.weight_sync_updates
        if self.agent.updates >= self.next_log:  # every 100 updates, as loop.py
            self.next_log += 100
            self.conn.send(("report", (step, LearnerReport(self.agent, out, batch.obs))))
        return True

    def wait_for(self, step: int) -> bool:
        """Answer the actor's requests until it has stored ``step``; False: stop."""
        parent = mp.parent_process()
        while self.control[ACTOR_STEP] < step:
            if self.stopped or self.control[STOP] or (parent is not None and not parent.is_alive()):
                return False
            if self.conn.poll(POLL_S):
                # the actor stores a step, then asks: if it stored ``step`` after the check above,
                # the update due there comes first, and the request waits in the pipe until it is made
                if self.control[ACTOR_STEP] >= step:
                    break
                self.serve(self.conn.recv())
        return not self.control[STOP]

    def serve(self, message: tuple[str, ...]) -> None:
        if message[0] == "state":  # every update due so far is made: the actor mirrors this state
            self.conn.send(("state", {"agent": self.agent.state_dict(), "memory_rng": self.memory.rng.bit_generator.state,
                                      "loop": {"next_update": self.next_update, "next_sync": self.next_sync}}))
        elif message[0] == "stop":
            self.stopped = True


def learner_main(cfg: dict, obs_shape: tuple[int, ...], n_actions: int, device: str, agent_state: dict,
                 memory: SharedReplayMemory, weights: SharedWeights, control: SharedArrays, conn: Any,
                 cadence: dict[str, int], start_step: int) -> None:
    """The learner process: builds the same agent, loads the actor's state, runs ``Learner``."""
    for s in SIGNALS:  # the actor handles SIGTERM/SIGINT (a terminal sends Ctrl-C to both) and stops us
        signal.signal(s, signal.SIG_IGN)
    try:
        cfg = OmegaConf.create(cfg)
        configure_process(cfg)
        torch.set_num_threads(threads(cfg))
        agent = dqn_agent(cfg, obs_shape, n_actions, torch.device(device))
        agent.load_state_dict(agent_state)
        a = SimpleNamespace(**OmegaConf.to_container(cfg.agent, resolve=True))
        Learner(agent, memory, weights, control.arrays["control"], conn, a, cadence, start_step,
                cfg.num_envs, cfg.total_steps).run()
    except BaseException as err:  # noqa: BLE001 (every error goes to the actor, with its traceback)
        text = traceback.format_exc()
        try:
            payload = pickle.dumps(err)
            pickle.loads(payload)  # an exception that cannot be rebuilt travels as text only
        except Exception:  # noqa: BLE001
            payload = None
        try:
            conn.send(("error", (payload, f"{type(err).__name__}: {err}", text)))
        except OSError:
            pass  # the actor is gone
        raise SystemExit(1) from None
