"""The lectures' tabular methods: explicit MDPs, dynamic programming, TD learning (issue 5).

Read in this order: ``mdp.py`` (the MDP), ``gridworlds.py`` (the slides' worlds), ``dp.py`` (DP as
on the slides), ``dp_vectorised.py`` and ``async_dp.py``, then ``prediction.py`` (MC, TD(0),
TD(lambda)), ``control.py`` (SARSA, Q-learning), ``replay.py``, ``shaping.py``, ``model_based.py``.
``runner.py`` is the front door used by ``train.py``.
"""

from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.sparse import SparseMDP, to_sparse

__all__ = ["MDP", "SparseMDP", "to_sparse"]
