"""CPU time of one strategy step in a real run (the strategy's share of a 10 Hz tick).

    .venv/bin/python benchmarks/strategy_step.py [--strategy nbv] [--mapper slam] [--seed 3]
        [--time 200]

Runs one episode on random contest maze SEED and times every call of the strategy's `step`
with `time.process_time` (CPU time of this process: honest on a loaded machine, where wall
time measures the queue for a core) and `time.perf_counter` (wall). Prints mean, p99 and worst
of both, and the load average.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

import numpy as np

from mazebot.plugins import make_strategy
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--strategy", default="nbv")
    ap.add_argument("--mapper", default="slam")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--time", type=float, default=200.0)
    a = ap.parse_args()
    from mazebot.config import MazebotConfig

    cls = type(make_strategy(a.strategy, MazebotConfig(), np.random.default_rng(0)))
    cpu: list[float] = []
    wall: list[float] = []
    inner = cls.step

    def timed(self: Any, *args: Any, **kw: Any) -> Any:
        c0, w0 = time.process_time(), time.perf_counter()
        out = inner(self, *args, **kw)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
        return out

    cls.step = timed  # type: ignore[method-assign]
    load0 = os.getloadavg()[0]
    r = run_episode(
        RunSpec(random_world(a.seed), strategy=a.strategy, mapper=a.mapper, seed=a.seed,
                time_s=a.time)
    )  # fmt: skip
    c, w = np.array(cpu) * 1e3, np.array(wall) * 1e3
    print(
        f"{a.strategy}/{a.mapper} random maze {a.seed}, {a.time:g} s ({r.end_reason}), "
        f"{len(c)} steps, load {load0:.1f} -> {os.getloadavg()[0]:.1f}\n"
        f"CPU ms: mean {c.mean():.2f}, p99 {np.percentile(c, 99):.1f}, worst {c.max():.1f}\n"
        f"wall ms: mean {w.mean():.2f}, p99 {np.percentile(w, 99):.1f}, worst {w.max():.1f}"
    )


if __name__ == "__main__":
    main()
