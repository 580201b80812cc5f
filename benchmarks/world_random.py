"""Random maze generation speed: wall time of `random_world(seed)` over many seeds.

Requirement (issue 2, section 2): < 0.5 s per maze typical. One process; the first call (imports,
caches) is excluded by a warm-up. Also reports how many boxes and cylinders the mazes got.
Usage:

    .venv/bin/python benchmarks/world_random.py [--seeds 0-199]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

from bench_common import parse_seeds
from mazebot.world.random_maze import random_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=parse_seeds, default=parse_seeds("0-199"))
    args = ap.parse_args()
    random_world(10_000)  # warm-up
    times, boxes, cylinders = [], [], []
    for seed in args.seeds:
        t0 = time.perf_counter()
        w = random_world(seed)
        times.append(time.perf_counter() - t0)
        boxes.append(len(w.boxes))
        cylinders.append(len(w.cylinders))
    q = statistics.quantiles(times, n=20, method="inclusive")
    print(
        f"python {platform.python_version()}, {len(times)} seeds {args.seeds[0]}..{args.seeds[-1]}"
    )
    print(
        f"wall per maze: median {statistics.median(times):.3f} s, p95 {q[18]:.3f} s, max {max(times):.3f} s"
    )
    print(
        f"boxes: mean {statistics.mean(boxes):.1f} (min {min(boxes)}, max {max(boxes)}); "
        f"cylinders: mean {statistics.mean(cylinders):.1f} (min {min(cylinders)}, max {max(cylinders)})"
    )


if __name__ == "__main__":
    main()
