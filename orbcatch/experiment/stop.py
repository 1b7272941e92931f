"""Graceful stop: SIGTERM (SLURM preemption, a time limit, ``kill``) and SIGINT (Ctrl-C) set a
flag; the run context sees it at the next step boundary, writes ``last.pt`` and raises
``RunStopped`` (exit status 143 / 130).  A second Ctrl-C stops at once (KeyboardInterrupt)."""

from __future__ import annotations

import logging
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

log = logging.getLogger("orbcatch")
SIGNALS = (signal.SIGTERM, signal.SIGINT)


class StopFlag:
    """The signal that asked the run to stop (None: keep going)."""

    def __init__(self) -> None:
        self.signum: int | None = None

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def request(self, signum: int) -> None:
        if self.signum is not None and signum == signal.SIGINT:
            raise KeyboardInterrupt  # the second Ctrl-C: stop now, without a save
        self.signum = signum
        log.warning("%s: saving last.pt at the next step boundary and stopping (Ctrl-C again: stop at once)",
                    signal.Signals(signum).name)


@contextmanager
def stop_on_signals(flag: StopFlag) -> Iterator[StopFlag]:
    """SIGTERM/SIGINT -> ``flag`` for the duration of a run; the previous handlers afterwards.
    Outside the main thread (where Python allows no handlers) the run just has no graceful stop."""
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    for s in SIGNALS:
        signal.signal(s, lambda signum, frame: flag.request(signum))
    try:
        yield flag
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
