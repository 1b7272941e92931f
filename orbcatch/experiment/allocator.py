"""Keep freed memory in the process: glibc malloc's trim and mmap thresholds, fixed.

Every gradient step allocates and frees the same few megabytes (the float copy of the
minibatch, activations, gradients).  With glibc's defaults, the freed top of the heap is
handed back to the operating system once it passes the (adaptive) trim threshold, so the
next update touches fresh pages again: ~800 page faults per small_cnn update measured in
the training loop, 1-2 ms of a 17 ms update.  Fixing the thresholds keeps those pages:

* ``M_MMAP_THRESHOLD`` 32 MiB (glibc's maximum): blocks below it come from the heap, which is
  reused, instead of a fresh ``mmap`` each time; the replay memory's big arrays stay mmapped;
* ``M_TRIM_THRESHOLD`` 256 MiB: the heap is shrunk only when that much of its top is free.

The same as starting Python with ``MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456``.
Applied for every agent of a run (``keep_heap: true`` in conf/config.yaml), so agent
comparisons stay like for like.  Elsewhere than glibc (macOS, Windows, musl) it does nothing.
"""

from __future__ import annotations

import ctypes
import sys

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # <malloc.h>
MMAP_THRESHOLD_BYTES = 32 << 20
TRIM_THRESHOLD_BYTES = 256 << 20


def keep_heap(mmap_bytes: int = MMAP_THRESHOLD_BYTES, trim_bytes: int = TRIM_THRESHOLD_BYTES) -> bool:
    """Set both thresholds with ``mallopt``; True if this process's malloc took them."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt  # the C library already loaded into Python
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, mmap_bytes)) and bool(mallopt(M_TRIM_THRESHOLD, trim_bytes))
