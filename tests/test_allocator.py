"""orbcatch.experiment.allocator: freed heap memory is kept, so repeated big allocations stop faulting."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from orbcatch.experiment.allocator import keep_heap

# allocate and free the sizes of a small_cnn update's buffers (MB-sized), count page faults
PROBE = """
import resource, sys
import numpy as np
from orbcatch.experiment.allocator import keep_heap
if sys.argv[1] == "keep":
    assert keep_heap()
def faults():
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(3):
    a = [np.ones(s, np.uint8) for s in (2 << 20, 4 << 20, 512 << 10)]; del a
f0 = faults()
for _ in range(50):
    a = [np.ones(s, np.uint8) for s in (2 << 20, 4 << 20, 512 << 10, 6 << 20)]; del a
print((faults() - f0) / 50)
"""


def faults_per_iteration(mode: str) -> float:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}  # glibc's defaults
    done = subprocess.run([sys.executable, "-c", PROBE, mode], capture_output=True, text=True, env=env, check=True)
    return float(done.stdout.strip())


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt: Linux only")
def test_keep_heap_stops_the_page_faults_of_repeated_big_allocations():
    default, kept = faults_per_iteration("default"), faults_per_iteration("keep")
    # 12.5 MB touched per iteration = ~3,000 pages; glibc's defaults hand most back each time
    assert default > 500
    assert kept < 0.05 * default


def test_keep_heap_says_whether_it_applied():
    assert keep_heap() is sys.platform.startswith("linux")
