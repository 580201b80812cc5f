"""`nbv`'s planning hot spots on a real plan: the view gains, the whole plan, the tour's search.

    .venv/bin/python benchmarks/plan_kernels.py [--world dense:18] [--time 200] [--repeat 30]

Runs one `nbv` + `slam` episode (run seed = world seed; WORLD is `random:SEED` or
`KIND:SEED`), keeps the arguments of the `plan_views` call that had the most candidate
viewpoints, then times on them, in CPU time of this process (`time.process_time`, median and
best of `--repeat`): the view-gain kernel alone, the whole `plan_views`, and the tour's
open-path search over 7 regions (seeded random travel times). Works on commits from before
the rays had their own module (it imports the kernel from wherever it lives). Run it with
NUMBA_NUM_THREADS=1 on a warm numba cache, on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import mazebot.explore.nbv as nbv
from mazebot.explore.nbv_plan import ray_steps
from mazebot.explore.nbv_tour import best_path_by_first
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_kinds import kind_world
from mazebot.world.random_maze import random_world

try:
    from mazebot.explore.nbv_rays import view_gains
except ImportError:  # before the rays had their own module
    from mazebot.explore.nbv_plan import view_gains  # type: ignore[attr-defined,no-redef]


def _world(spec: str) -> tuple[Any, int]:
    kind, _, seed = spec.partition(":")
    s = int(seed)
    return (random_world(s) if kind == "random" else kind_world(kind, s)), s


def _times_ms(f: Callable[[], Any], repeat: int) -> tuple[float, float]:
    out = []
    for _ in range(repeat):
        t0 = time.process_time()
        f()
        out.append((time.process_time() - t0) * 1e3)
    return statistics.median(out), min(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="dense:18")
    ap.add_argument("--time", type=float, default=200.0)
    ap.add_argument("--repeat", type=int, default=30)
    a = ap.parse_args()
    world, seed = _world(a.world)
    inner = nbv.plan_views
    kept: dict[str, Any] = {"n": -1}

    def keep(*args: Any, **kw: Any) -> Any:
        plan = inner(*args, **kw)
        n = 0 if plan.cand is None else len(plan.cand)
        if n > kept["n"]:
            kept.update(n=n, args=args, kw=kw, plan=plan)
        return plan

    nbv.plan_views = keep  # type: ignore[assignment]
    run_episode(RunSpec(world, strategy="nbv", mapper="slam", seed=seed, time_s=a.time))
    nbv.plan_views = inner  # type: ignore[assignment]
    plan, params = kept["plan"], kept["args"][2]
    steps = ray_steps(params, plan.res_m)  # the planner's own ray steps
    cand = np.ascontiguousarray(plan.cand, dtype=np.int64)

    def gains() -> Any:
        return view_gains(plan.state, plan.dud_bits, cand, params.rays, *steps)

    def whole() -> Any:
        return inner(*kept["args"], **kept["kw"])

    rng = np.random.default_rng(0)
    xy = rng.uniform(0.0, 60.0, (7, 2))
    between = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    start = rng.uniform(5.0, 60.0, 7)
    gains(), whole(), best_path_by_first(start, between)  # compiled before timing
    print(f"{a.world}, {a.time:g} s: plan with {kept['n']} candidates on {plan.state.size} cells")
    print("| kernel | median ms | best ms |\n|---|---|---|")
    for name, f in (
        ("view gains", gains),
        ("plan_views", whole),
        ("tour path search (7 regions)", lambda: best_path_by_first(start, between)),
    ):
        med, best = _times_ms(f, a.repeat)
        print(f"| {name} | {med:.2f} | {best:.2f} |")


if __name__ == "__main__":
    main()
