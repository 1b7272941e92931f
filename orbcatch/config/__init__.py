"""Configuration: compose Hydra's config, build the shared parts from it, check it (one-line errors)."""

from orbcatch.config import resolvers  # noqa: F401  (registers ${orbcatch.dirname:...} for conf/config.yaml)
