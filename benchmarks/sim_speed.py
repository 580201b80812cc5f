"""Simulator speed: wall time of a full 480 s contest run with `wander` and the `odom` mapper.

Requirement (issue 2): ≤ 4 s of wall time on one core (≥ 120× real time). One process, one
thread; numba kernels are compiled (and cached) by a short warm-up run first, so the figure is
the steady-state cost of a run. Usage:

    .venv/bin/python benchmarks/sim_speed.py [--seeds 1-5] [--strategy wander] [--mapper odom]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

from bench_common import parse_seeds

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("1-5"))
    ap.add_argument("--strategy", default="wander")
    ap.add_argument("--mapper", default="odom")
    ap.add_argument("--time", type=float, default=480.0)
    args = ap.parse_args()
    run_episode(RunSpec(random_world(0), strategy=args.strategy, mapper=args.mapper, time_s=5.0))
    walls = []
    for seed in args.seeds:
        spec = RunSpec(random_world(seed), strategy=args.strategy, mapper=args.mapper, seed=seed,
                       time_s=args.time)  # fmt: skip
        t0 = time.perf_counter()
        r = run_episode(spec)
        wall = time.perf_counter() - t0
        walls.append(wall)
        print(f"seed {seed:3d}: {wall:6.2f} s wall for {r.robot_time_s:.0f} s robot time "
              f"({r.robot_time_s / wall:5.0f}x), coverage {r.measures['coverage']:.3f}")  # fmt: skip
    med = statistics.median(walls)
    print(f"\n{platform.node()} {os.cpu_count()} cores, python {platform.python_version()}")
    print(f"{args.strategy}/{args.mapper}, {args.time:.0f} s runs: median {med:.2f} s wall, "
          f"worst {max(walls):.2f} s, median speed {args.time / med:.0f}x real time")  # fmt: skip


if __name__ == "__main__":
    main()
