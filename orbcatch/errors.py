"""The project's own errors: what a user did and can fix.  ``train.py`` and the tools print
these as one line; any other exception (a bug, in a plug-in or in orbcatch) keeps its traceback."""


class OrbCatchError(Exception):
    """Base class: the message names the key (or file) and the allowed values."""


class ConfigError(OrbCatchError, ValueError):
    """A config value out of range; the message names the key and the allowed values."""
