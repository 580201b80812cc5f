"""The live mapper's wall compass: its reference, its cost, and a run's heading error over time.

    .venv/bin/python benchmarks/compass_check.py reference WORLD... [--seeds 1-3] [--time 10]
    .venv/bin/python benchmarks/compass_check.py cost [--seed 3] [--time 120] [--repeat 2]
    .venv/bin/python benchmarks/compass_check.py trace RUN_DIR [--every 20]

`reference`: runs each world (a file, or `random:N` for a contest maze) from each seed's start
for `--time` s and prints the reference `WallCompass` learnt against the direction of the
world's axis-aligned walls in the start frame (-start yaw, modulo 90°). `cost`: process CPU of
`nbv` + `slam` on random maze SEED with the compass off and on, `--repeat` times each,
alternating. `trace`: from a run's `trajectory.csv`, the estimate's and the odometry's heading
and position error against the truth (in the start frame) every `--every` s.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from mazebot.config import MazebotConfig, with_overrides
from mazebot.runner import Episode, RunSpec, run_episode
from mazebot.slam.wall_compass import fold
from mazebot.world.io import load_world
from mazebot.world.model import ROBOT_RADIUS_M, World
from mazebot.world.random_maze import random_world
from mazebot.world.resolve import with_seeded_start


def _world(source: str, seed: int) -> World:
    if source.startswith("random:"):
        return random_world(int(source.split(":", 1)[1]))
    return with_seeded_start(load_world(source), seed, ROBOT_RADIUS_M, Path(source))


def reference(worlds: list[str], seeds: list[int], time_s: float) -> None:
    for source in worlds:
        for seed in seeds:
            w = _world(source, seed)
            assert w.start is not None
            ep = Episode(RunSpec(w, MazebotConfig(), "nbv", "slam", seed))
            while ep.t_s < time_s and not ep.done:
                ep.step()
            c = ep.mapper.compass
            axis = math.degrees(fold(-w.start.yaw_rad))
            got = "off" if c.reference_rad is None else f"{math.degrees(c.reference_rad):.2f}°"
            off = "" if c.reference_rad is None else f", {abs(math.degrees(fold(c.reference_rad - math.radians(axis)))):.2f}° off"  # fmt: skip
            print(
                f"{Path(source).stem} seed {seed}: axis walls at {axis:.2f}°, reference {got}{off}"
            )


def cost(seed: int, time_s: float, repeat: int) -> None:
    w = random_world(seed)
    for _ in range(repeat):
        for sigma in (0.0, MazebotConfig().slam.live.compass_sigma_rad):
            cfg = with_overrides(MazebotConfig(), {"slam.live.compass_sigma_rad": sigma})
            c0 = time.process_time()
            run_episode(RunSpec(w, cfg, "nbv", "slam", seed, time_s=time_s))
            print(
                f"random {seed}, {time_s:g} s, compass σ {sigma}: CPU {time.process_time() - c0:.2f} s"
            )


def trace(run_dir: Path, every_s: float) -> None:
    a = np.genfromtxt(run_dir / "trajectory.csv", delimiter=",", names=True)
    x0, y0, th0 = a["true_x_m"][0], a["true_y_m"][0], a["true_yaw_rad"][0]
    c, s = math.cos(-th0), math.sin(-th0)
    dx, dy = a["true_x_m"] - x0, a["true_y_m"] - y0
    tx, ty, tth = c * dx - s * dy, s * dx + c * dy, a["true_yaw_rad"] - th0

    def err(p: str) -> tuple[np.ndarray, np.ndarray]:
        yaw = np.degrees(np.remainder(a[f"{p}_yaw_rad"] - tth + math.pi, 2 * math.pi) - math.pi)
        return np.hypot(a[f"{p}_x_m"] - tx, a[f"{p}_y_m"] - ty), yaw

    (e, eh), (o, oh) = err("est"), err("odom")
    for t in np.arange(0.0, a["t_s"][-1], every_s):
        i = int(np.searchsorted(a["t_s"], t))
        print(
            f"{t:5.0f} s  estimate {e[i]:.3f} m {eh[i]:+6.2f}°  odometry {o[i]:.3f} m {oh[i]:+6.2f}°"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("reference")
    r.add_argument("worlds", nargs="+")
    r.add_argument("--seeds", default="1-3")
    r.add_argument("--time", type=float, default=10.0)
    c = sub.add_parser("cost")
    c.add_argument("--seed", type=int, default=3)
    c.add_argument("--time", type=float, default=120.0)
    c.add_argument("--repeat", type=int, default=2)
    t = sub.add_parser("trace")
    t.add_argument("run_dir", type=Path)
    t.add_argument("--every", type=float, default=20.0)
    a = ap.parse_args()
    if a.what == "reference":
        lo, _, hi = a.seeds.partition("-")
        reference(a.worlds, list(range(int(lo), int(hi or lo) + 1)), a.time)
    elif a.what == "cost":
        cost(a.seed, a.time, a.repeat)
    else:
        trace(a.run_dir, a.every)


if __name__ == "__main__":
    main()
