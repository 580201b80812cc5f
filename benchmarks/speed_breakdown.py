"""Where an exploring run's distance and time go: the rule, the strategy or the governor.

    .venv/bin/python benchmarks/speed_breakdown.py [--worlds contest:3,contest:5,dense:3]
        [--strategy nbv] [--mapper slam] [--time 480] [--config FILE] [--jobs 2]

Runs each world (`KIND:SEED`, kinds as `mazebot world random --kind`) to its end and sorts
every exploring tick (the run before "done") by the true edge clearance the simulator measures
(`min_obstacle_edge_m`) and by what set the speed:

- distance driven where the rule holds the robot to 0.1 m/s (edge < `contest.near_distance_m`);
- distance where the rule allows the top speed, split into: driven fast (> 0.11 m/s), the
  strategy asked for the slow speed, the strategy asked for the top speed and the governor
  held it back;
- the share of exploring ticks turning on the spot, by the strategy's mode (`go`: following a
  route, `look`: a look around), and how many such turns of `go` there were.

The shares are of the run's exploring distance (and ticks). One process per world
(`NUMBA_NUM_THREADS=1` each), printed as a table with the totals over all worlds.
"""

from __future__ import annotations

import argparse
import os
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

BANDS = ("rule slow", "fast", "strategy slow", "governor slow")


class _Tally:
    """A frame sink that sorts the exploring ticks (`mazebot.telemetry.FrameSink`)."""

    def __init__(self, near_m: float, dt_s: float) -> None:
        self.near_m, self.dt_s = near_m, dt_s
        self.dist: Counter[str] = Counter()
        self.ticks: Counter[str] = Counter()
        self.turns = 0
        self._turning = False

    def on_frame(self, f: Any) -> None:
        if f.status == "done" or f.min_obstacle_edge_m is None:
            return
        self.ticks["all"] += 1
        v = abs(f.velocity.linear_x)
        if v < 0.01:
            turning = abs(f.cmd.angular_z) > 0.05
            mode = f.strategy_state.get("mode", "?")
            if turning:
                self.ticks[f"turn {mode}"] += 1
                if mode == "go" and not self._turning:
                    self.turns += 1
            self._turning = turning and mode == "go"
            return
        self._turning = False
        if f.min_obstacle_edge_m < self.near_m:
            band = "rule slow"
        elif v > 0.11:
            band = "fast"
        elif f.desired.linear_x <= 0.11:
            band = "strategy slow"
        else:
            band = "governor slow"
        self.dist[band] += v * self.dt_s

    def close(self) -> None:
        pass


def _one(job: tuple[str, str, str, float, str | None]) -> dict[str, Any]:
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from mazebot.config import load_config
    from mazebot.runner import RunSpec, run_episode
    from mazebot.world.random_kinds import kind_world

    world_id, strategy, mapper, time_s, config = job
    kind, seed = world_id.split(":")
    cfg = load_config(Path(config) if config else None)  # the built-in settings without one
    world = kind_world(kind, int(seed), radius_m=cfg.robot.radius_m)
    spec = RunSpec(world, cfg, strategy=strategy, mapper=mapper, seed=int(seed), time_s=time_s)
    tally = _Tally(spec.config.contest.near_distance_m, spec.config.sim.dt_s)
    r = run_episode(spec, sinks=[tally])
    return {
        "world": world_id, "end": r.end_reason, "t_s": r.robot_time_s,
        "coverage": r.measures["coverage"], "t95_s": r.measures["t95_s"],
        "dist": dict(tally.dist), "ticks": dict(tally.ticks), "turns": tally.turns,
        "dt_s": tally.dt_s,
    }  # fmt: skip


def _row(
    name: str, dist: Counter[str], ticks: Counter[str], turns: int, extra: str, dt_s: float
) -> str:
    total = sum(dist.values()) or 1.0
    n = ticks["all"] or 1
    speed = sum(dist.values()) / (n * dt_s)
    shares = " | ".join(f"{dist[b] / total:.2f}" for b in BANDS)
    return (
        f"| {name} | {extra} | {speed:.3f} | {shares} | {ticks['turn go'] / n:.2f} ({turns}) | "
        f"{ticks['turn look'] / n:.2f} |"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", default="contest:3,contest:5,contest:12,contest:20,dense:3")
    ap.add_argument("--strategy", default="nbv")
    ap.add_argument("--mapper", default="slam")
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--config", default=None, help="YAML config file (overrides)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    jobs = [(w, a.strategy, a.mapper, a.time, a.config) for w in a.worlds.split(",") if w]
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        rows = list(pool.map(_one, jobs))
    print(
        "| world | end, t95 | mean exploring speed m/s | distance: rule slow | fast | "
        "strategy slow | governor slow | ticks turning: following (turns) | looking |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    dist_all: Counter[str] = Counter()
    ticks_all: Counter[str] = Counter()
    turns_all = 0
    for r in rows:
        d, t = Counter(r["dist"]), Counter(r["ticks"])
        dist_all.update(d)
        ticks_all.update(t)
        turns_all += r["turns"]
        end = f"{r['end']}@{r['t_s']:.0f}, {r['t95_s']}"
        print(_row(r["world"], d, t, r["turns"], end, r["dt_s"]))
    print(_row("all", dist_all, ticks_all, turns_all, "", rows[0]["dt_s"] if rows else 0.1))


if __name__ == "__main__":
    main()
