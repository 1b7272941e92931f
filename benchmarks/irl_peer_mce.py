"""The peer's side of benchmarks/irl_peer.py: the `imitation` library's MCE IRL on a tabular model.

Runs inside .venv-imitation (imitation 1.0.1 pins gymnasium 0.29 and stable-baselines3 2.2, so it
cannot live in the project's .venv); imports nothing of orbcatch.  Reads a .npz with the model
(P, start), the horizon and the demonstrations (state sequences padded to the horizon with their
absorbing terminal state), trains MCEIRL with a linear reward on one-hot state observations, and
writes the learned state reward, the wall and CPU time of MCEIRL.train and its iteration count.

    .venv-imitation/bin/python benchmarks/irl_peer_mce.py in.npz out.npz
"""

import sys
import time

import numpy as np
import torch as th
from imitation.algorithms import mce_irl
from imitation.data import types
from imitation.rewards import reward_nets
from seals import base_envs


def main(src: str, dst: str) -> None:
    data = np.load(src)
    P, start, horizon = data["P"], data["start"], int(data["horizon"])
    S = P.shape[0]
    th.manual_seed(int(data["seed"]))
    env = base_envs.TabularModelPOMDP(transition_matrix=P, observation_matrix=np.eye(S, dtype=np.float32),
                                      reward_matrix=np.zeros(S), horizon=horizon, initial_state_dist=start)
    trajectories = [types.Trajectory(obs=states, acts=actions, infos=None, terminal=True)
                    for states, actions in zip(data["states"], data["actions"])]
    reward_net = reward_nets.BasicRewardNet(env.observation_space, env.action_space, hid_sizes=[],
                                            use_action=False, use_done=False, use_next_state=False)
    trainer = mce_irl.MCEIRL(trajectories, env, reward_net, rng=np.random.default_rng(int(data["seed"])),
                             optimizer_kwargs={"lr": float(data["lr"])}, discount=1.0,
                             linf_eps=float(data["linf_eps"]), log_interval=None)
    iterations = {"n": 0}
    step = trainer._train_step

    def counted(obs_mat):
        iterations["n"] += 1
        return step(obs_mat)

    trainer._train_step = counted  # count the iterations MCEIRL.train ran (it returns only the occupancy)
    begin, cpu = time.perf_counter(), time.process_time()
    trainer.train(max_iter=int(data["max_iter"]))
    wall, cpu = time.perf_counter() - begin, time.process_time() - cpu
    with th.no_grad():
        reward = reward_net(th.as_tensor(env.observation_matrix), None, None, None).numpy().reshape(-1)
    np.savez(dst, reward=reward, wall=wall, cpu=cpu, iterations=iterations["n"])


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
