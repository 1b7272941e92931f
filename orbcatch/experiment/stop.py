"""Graceful stop: SIGTERM (SLURM preemption, a time limit, ``kill``), SIGINT (Ctrl-C) and the
job scheduler's preemption signal (SIGUSR2, submitit's ``SUBMITIT_PREEMPT_SIGNAL``) set a flag;
the run context sees it at the next step boundary, writes ``last.pt`` and raises ``RunStopped``
(exit status 128 + the signal: 143 / 130 / 140).  A second Ctrl-C stops at once (KeyboardInterrupt).

Requeue: under submitit the preemption signal's own handler checkpoints the job and requeues
it.  That handler is called once ``last.pt`` is written, so the requeued job -- the same
pickled call, the same run directory -- finds ``last.pt`` without ``eval.json`` and resumes
(``training.train``), losing nothing since the signal."""

from __future__ import annotations

import logging
import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

log = logging.getLogger("orbcatch")
PREEMPT = getattr(signal, "SIG" + os.environ.get("SUBMITIT_PREEMPT_SIGNAL", "USR2"), signal.SIGUSR2)
SIGNALS = tuple(dict.fromkeys((signal.SIGTERM, signal.SIGINT, PREEMPT)))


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
    """SIGTERM/SIGINT/PREEMPT -> ``flag`` for the duration of a run; the previous handlers afterwards,
    and the previous PREEMPT handler (submitit's requeue) called if that signal stopped the run.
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
        if flag.signum == PREEMPT and callable(previous[PREEMPT]):
            log.warning("%s: last.pt is saved; handing the signal to the scheduler's handler (requeue)",
                        signal.Signals(PREEMPT).name)
            previous[PREEMPT](PREEMPT, None)
