"""How the command-line front doors report a failure.

The project's own errors (``orbcatch.errors.OrbCatchError``: a bad key, a broken plug-in
interface, an unreadable checkpoint) are one line naming the key and the allowed values.
Anything else is a bug -- in a student's plug-in or in orbcatch -- and keeps its traceback, so
the file and line are on the screen, followed by a one-line summary.
"""

from __future__ import annotations

import sys
import traceback

from orbcatch.errors import OrbCatchError, RunStopped
from orbcatch.experiment.context import TrainingDiverged


def report(err: BaseException) -> int:
    """Print ``err`` the way its kind deserves; returns the exit status (2 user error or a
    machine's refusal, 3 diverged, 130/143 stopped by SIGINT/SIGTERM with last.pt saved,
    130 a second Ctrl-C (stopped at once), 1 a bug)."""
    if isinstance(err, KeyboardInterrupt):
        print("error: interrupted (a second Ctrl-C): stopped at once, nothing saved since the last checkpoint",
              file=sys.stderr)
        return 130
    if isinstance(err, OrbCatchError):
        print(f"{'stopped' if isinstance(err, RunStopped) else 'error'}: {err}", file=sys.stderr)
        return 3 if isinstance(err, TrainingDiverged) else int(getattr(err, "exit_code", 2))
    traceback.print_exception(err)
    frames = traceback.extract_tb(err.__traceback__)
    where = f" at {frames[-1].filename}:{frames[-1].lineno}" if frames else ""
    print(f"error: {type(err).__name__}{where}: {err} (a bug: the traceback above shows where)", file=sys.stderr)
    return 1
