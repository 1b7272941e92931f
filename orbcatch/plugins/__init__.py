"""The four plug-ins of the assignment (docs/assignment.md), their interfaces and early checks.

A student's reward function, preprocessing wrapper, Q-network and exploration policy live in
their own file and are picked with one ``_target_`` override; nothing in the package changes:

    python train.py reward.fn._target_=my_reward.my_reward                   # r = fn(transition)
    python train.py preprocess.wrappers.student._target_=my_wrapper.MyWrapper # env -> env
    python train.py model._target_=my_net.MyQNetwork                          # (obs_shape, n_actions)
    python train.py exploration._target_=my_policy.MyPolicy                   # (q, step, rng) -> a

This package is the student's contract, and depends on nothing else of orbcatch.  Each one is checked on a real observation before any training time is spent
(``orbcatch.plugins.checks.check_plugins``); a broken one stops the run with one line naming the plug-in, what it
gave and what is allowed (``PluginError``).
"""

from orbcatch.plugins.build import PluginError
from orbcatch.plugins.exploration import (
           ExplorationPolicy,
           LinearEpsilonGreedy,
           epsilon_greedy,
           linear_schedule,
)
from orbcatch.plugins.reward import RewardFunction, Transition

__all__ = ["ExplorationPolicy", "LinearEpsilonGreedy", "PluginError", "RewardFunction", "Transition",
           "epsilon_greedy", "linear_schedule"]
