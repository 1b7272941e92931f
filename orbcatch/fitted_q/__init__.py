"""Fitted Q-iteration (lecture 002): targets.py, pattern_set.py, nfq.py (Riedmiller 2005, Rprop), trees.py (Ernst et al. 2005), loop.py."""
