"""Configuration: compose Hydra's config, build the shared parts from it, check it (one-line errors)."""
