"""Timing helper shared by the benchmarks."""

import statistics
import time


def median_time(function, repeat=5):
    """Median wall time (s) of `repeat` calls of function()."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return statistics.median(times)
