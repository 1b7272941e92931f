"""A training run: context (run dir, env factory, logger, evaluation, checkpoints), record, hooks (curriculum), seeding."""
