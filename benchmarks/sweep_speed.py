"""Sweep throughput: points per minute with one and two local workers, the overhead per
point outside the optimisation, and the size of the sweep file per point.

The study is the default launcher (each point a checked optimisation, about 6 s), swept
over six payloads without continuation, so that every point is one optimisation. One
worker runs the points in this process; two workers are a spawned process pool, so their
time includes starting it. Overhead = sweep wall time per point (one worker) minus the
optimisation's own time.
"""

import os
import tempfile
import time
from pathlib import Path

from mdo.sweep import run_sweep

ROOT = Path(__file__).resolve().parents[1]
VARY = {"mission.payload_mass": "200:700:6"}


def main():
    text = (ROOT / "studies/small_launcher.toml").read_text()
    with tempfile.TemporaryDirectory() as folder:
        rates = {}
        for workers in (1, 2):
            out = os.path.join(folder, f"w{workers}.h5")
            started = time.perf_counter()
            result = run_sweep(text, VARY, workers=workers, out=out, progress=False,
                               continuation=False)
            wall = time.perf_counter() - started
            points = len(result.points)
            rates[workers] = points / wall * 60.0
            solve = sum(row["solve_time"] for row in result.points) / points
            print(f"{workers} worker(s): {points} points in {wall:.1f} s = "
                  f"{rates[workers]:.1f} points/min; driver {solve:.2f} s per point")
            if workers == 1:
                print(f"  overhead per point outside the driver: {wall / points - solve:.2f} s"
                      f"  (of which in the worker: "
                      f"{sum(r['wall_time'] - r['solve_time'] for r in result.points) / points:.2f} s)")
                print(f"  file size per point: {os.path.getsize(out) / points / 1024:.0f} KiB")
        print(f"speed-up with two workers: {rates[2] / rates[1]:.2f} (target >= 1.7)")


if __name__ == "__main__":
    main()
