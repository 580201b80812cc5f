"""What makes a strategy step spike in a long-lived process: GC pauses and second compiles.

    .venv/bin/python benchmarks/step_spikes.py [--settle] [--time 240] WORLD...

WORLD is `random:SEED` or `KIND:SEED` (`spiral`, `dense`, `corridors`). Runs the worlds one
after another in this process, as a sweep worker does (`nbv` + `slam`, run seed = world seed),
and prints every collection that took over 30 ms of wall time (which run, which generation)
and the worst strategy step of each run in CPU time (`time.thread_time`). With `--settle`,
`mazebot.heap.settle()` runs before each run, as `mazebot run`, the ROS node and the bench
worker do. Last, it lists mazebot's numba kernels compiled for more than one argument type:
each extra type is a compile in the middle of some run (hundreds of ms on a cold cache). Run it
with NUMBA_NUM_THREADS=1 on a warm numba cache.
"""

from __future__ import annotations

import argparse
import gc
import sys
import time
from typing import Any

import numpy as np

from mazebot import heap
from mazebot.config import MazebotConfig
from mazebot.plugins import make_strategy
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_kinds import kind_world
from mazebot.world.random_maze import random_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("worlds", nargs="+")
    ap.add_argument("--settle", action="store_true")
    ap.add_argument("--time", type=float, default=240.0)
    a = ap.parse_args()
    label, started, pauses = [""], [0.0], []

    def on_gc(phase: str, info: dict[str, Any]) -> None:
        if phase == "start":
            started[0] = time.perf_counter()
        elif (ms := 1e3 * (time.perf_counter() - started[0])) > 30.0:
            pauses.append((label[0] or "(settle)", info["generation"], ms))

    gc.callbacks.append(on_gc)
    cls = type(make_strategy("nbv", MazebotConfig(), np.random.default_rng(0)))
    inner, cpu = cls.step, []

    def timed(self: Any, *args: Any, **kw: Any) -> Any:
        c0 = time.thread_time()
        out = inner(self, *args, **kw)
        cpu.append(time.thread_time() - c0)
        return out

    cls.step = timed  # type: ignore[method-assign]
    for spec in a.worlds:
        kind, seed = spec.split(":")
        world = random_world(int(seed)) if kind == "random" else kind_world(kind, int(seed))
        label[0] = ""
        if a.settle:
            heap.settle()
        label[0], cpu[:] = spec, []
        r = run_episode(RunSpec(world, strategy="nbv", mapper="slam", seed=int(seed),
                                time_s=a.time))  # fmt: skip
        print(f"{spec}: {r.end_reason} at {r.robot_time_s:.0f} s, worst step {1e3 * max(cpu):.1f}"
              f" ms CPU, {len(gc.get_objects())} objects tracked", flush=True)  # fmt: skip
    print(f"collections over 30 ms ({'with' if a.settle else 'without'} settle):")
    for where, gen, ms in pauses:
        print(f"  {where}: generation {gen}, {ms:.0f} ms")
    if not pauses:
        print("  none")
    from numba.core.registry import CPUDispatcher

    twice = {
        f"{v.py_func.__module__}.{v.py_func.__name__}": len(v.signatures)
        for name, mod in list(sys.modules.items()) if name.startswith("mazebot")
        for v in vars(mod).values() if isinstance(v, CPUDispatcher) and len(v.signatures) > 1
    }  # fmt: skip
    print("kernels compiled for more than one argument type:")
    for name, n in sorted(twice.items()):
        print(f"  {name}: {n} types")
    if not twice:
        print("  none")


if __name__ == "__main__":
    main()
