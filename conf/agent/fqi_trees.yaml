# Tree-based fitted Q-iteration (Ernst, Geurts & Wehenkel 2005), orbcatch/fitted_q/trees.py:
# NFQ's loop and pattern set, a new Extra-Trees ensemble per action fitted on all of D each iteration.
# State vectors only (env=cartpole, or env.kwargs.obs_type=state model=mlp preprocess=none).
# Needs scikit-learn: pip install 'orbcatch[trees]' (./dev installs it).
defaults:
  - nfq
name: fqi_trees
regressor: extra_trees
