"""The project's own errors: what a user did and can fix, or what the machine refused (a full
disk, an unwritable folder).  ``train.py`` and the tools print these as one line and exit with
``exit_code``; any other exception (a bug, in a plug-in or in orbcatch) keeps its traceback."""

from __future__ import annotations


class OrbCatchError(Exception):
    """Base class: the message names the key (or file) and the allowed values."""

    exit_code = 2


class ConfigError(OrbCatchError, ValueError):
    """A config value out of range; the message names the key and the allowed values."""


class CheckpointError(OrbCatchError, ValueError):
    """A checkpoint that is missing, corrupt, unsafe, of an old format, or not an orbcatch checkpoint."""


class RunDirError(OrbCatchError, OSError):
    """The run directory cannot be written (full disk, no permission) or is in use by another run."""


class RunStopped(OrbCatchError):
    """SIGTERM or SIGINT: the run saved ``last.pt`` at a step boundary and stopped (``resume=`` goes on).
    Exit status 128 + the signal number, as a shell reports a run killed by it: 130 (SIGINT), 143 (SIGTERM)."""

    def __init__(self, signum: int, step: int, checkpoint: str) -> None:
        import signal
        from pathlib import Path

        self.signum, self.step, self.checkpoint = signum, step, checkpoint
        self.exit_code = 128 + int(signum)
        run_dir = Path(checkpoint).parent.parent
        super().__init__(f"stopped by {signal.Signals(signum).name} at step {step}; saved {checkpoint}; "
                         f"continue with: python train.py resume={run_dir}")
