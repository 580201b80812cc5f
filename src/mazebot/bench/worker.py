"""Execute one job and return its row: the function the local pool and Ray both run.

`run_job` never raises for a run that fails: the row says `status: failed` with a one-line
reason, and the sweep goes on. Rows hold no per-tick data: the final measures of `run.json`,
the end reason, robot and wall time, the lower bound on t95 (`mazebot bound`) and t95 over it,
motion statistics, the strategy's step time (wall and CPU; kernels warmed up first), and
coverage every `SERIES_DT_S` of robot time (for the coverage bands). Everything in a row except
`TIMING_FIELDS` is a function of the job alone: identical jobs give identical rows on any
backend. `--keep` adds the run's outputs on disk.
"""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mazebot import heap
from mazebot.bench.job import Job
from mazebot.bench.results import STEP_FIELDS
from mazebot.bench.results import TIMING_FIELDS as TIMING_FIELDS
from mazebot.runner import TRAJECTORY_COLUMNS

if TYPE_CHECKING:
    from mazebot.eval.truth import GroundTruth
    from mazebot.runner import Episode, RunResult, RunSpec

SERIES_DT_S = 5.0
KEEP_CHOICES = ("none", "telemetry", "maps", "all")


def _base(job: Job) -> dict[str, Any]:
    return {
        "key": job.key,
        "world": job.world.name,
        "world_class": job.world.world_class,
        "seed": job.seed,
        "strategy": job.strategy,
        "mapper": job.mapper,
        "time_s": job.time_s,
        "config_hash": job.config_hash,
    }


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split()) or "(no message)"
    return f"{type(err).__name__}: {text}"[:500]


def failed_row(
    job: Job, reason: str, wall_s: float = 0.0, status: str = "failed"
) -> dict[str, Any]:
    """A run that did not finish: `failed` (recorded) or `interrupted` (not recorded: rerun)."""
    return {**_base(job), "status": status, "error": reason, "wall_s": round(wall_s, 3),
            "host": platform.node(), "pid": os.getpid()}  # fmt: skip


def _coverage_series(series: list[dict[str, float]]) -> list[float]:
    out: list[float] = []
    next_t = 0.0
    for s in series:
        if s["t_s"] + 1e-9 >= next_t:
            out.append(round(float(s["coverage"]), 4))
            next_t += SERIES_DT_S
    return out


def bound_stats(result: RunResult, truth: GroundTruth | None) -> dict[str, Any]:
    """The physical lower bound on t95 at the contest's top speed (`mazebot bound`), t95 over
    it, and whether the strategy said "done" before 0.99 coverage; beside them what the speed
    rule itself allows (`mazebot.eval.rule_speed`): the bound at the rule's speed, t95 over it,
    and the mean speed of the route driven had it been driven at the rule's cap throughout."""
    from mazebot.eval.explorable import lower_bound
    from mazebot.eval.rule_speed import rule_lower_bound, rule_route_speed_mps
    from mazebot.world.model import distance_to_obstacles

    m = result.measures
    cfg = result.spec.config
    con, r = cfg.contest, cfg.robot.radius_m
    t95 = m.get("t95_s")
    if truth is None:
        return {"bound_t95_s": None, "t95_over_bound": None,
                "done_below_099": result.end_reason == "done" and m["coverage"] < 0.99,
                "rule_bound_t95_s": None, "t95_over_rule_bound": None,
                "rule_route_speed_mps": None}  # fmt: skip
    b = lower_bound(truth.analysis, con.max_speed_mps).t95_s
    caps = (con.near_distance_m, con.near_speed_mps, con.max_speed_mps)
    rb = rule_lower_bound(truth.analysis, truth.sd, truth.res, r, *caps).t95_s
    tr = result.trajectory
    x = tr[:, TRAJECTORY_COLUMNS.index("true_x_m")] if len(tr) else np.zeros(0)
    y = tr[:, TRAJECTORY_COLUMNS.index("true_y_m")] if len(tr) else np.zeros(0)
    edge = distance_to_obstacles(truth.world, x, y) - r
    step = np.append(np.hypot(np.diff(x), np.diff(y)), 0.0) if len(x) else np.zeros(0)
    return {
        "bound_t95_s": round(b, 3),
        "t95_over_bound": round(t95 / b, 5) if t95 is not None and b else None,
        "done_below_099": result.end_reason == "done" and m["coverage"] < 0.99,
        "rule_bound_t95_s": round(rb, 3),
        "t95_over_rule_bound": round(t95 / rb, 5) if t95 is not None and rb else None,
        "rule_route_speed_mps": round(rule_route_speed_mps(step, edge, caps), 5),
    }


def motion_stats(trajectory: np.ndarray) -> dict[str, float]:
    """Mean true speed, share of ticks above 0.11 m/s, share turning in place (v < 0.02 m/s,
    |w| > 0.2 rad/s), over the run's ticks."""
    if not len(trajectory):
        return {"mean_speed_mps": 0.0, "fast_share": 0.0, "turn_in_place_share": 0.0}
    v = np.abs(trajectory[:, TRAJECTORY_COLUMNS.index("actual_v_mps")])
    w = np.abs(trajectory[:, TRAJECTORY_COLUMNS.index("actual_w_radps")])
    return {
        "mean_speed_mps": round(float(v.mean()), 5),
        "fast_share": round(float(np.mean(v > 0.11)), 5),
        "turn_in_place_share": round(float(np.mean((v < 0.02) & (w > 0.2))), 5),
    }


class _Watch:
    """The episode's ground truth (for the bound) and the time of the strategy's `step`: wall
    time and this thread's CPU time (timing fields: they vary with the machine; CPU time is the
    one a loaded machine does not inflate, and the one the step targets are judged by)."""

    def __init__(self) -> None:
        self.wall_s: list[float] = []
        self.cpu_s: list[float] = []
        self.truth: GroundTruth | None = None

    def __call__(self, ep: Episode) -> None:
        if self.truth is not None:
            return
        self.truth = ep.truth
        inner = ep.strategy.step

        def step(*args: Any, **kwargs: Any) -> Any:
            t0, c0 = time.perf_counter(), time.thread_time()
            out = inner(*args, **kwargs)
            self.cpu_s.append(time.thread_time() - c0)
            self.wall_s.append(time.perf_counter() - t0)
            return out

        ep.strategy.step = step  # type: ignore[method-assign]

    def stats(self) -> dict[str, float]:
        wall, cpu = self.wall_s[1:], self.cpu_s[1:]  # the first step includes one-off set-up
        if not wall:
            return dict.fromkeys(STEP_FIELDS, 0.0)
        return {"step_mean_ms": round(1e3 * sum(wall) / len(wall), 4),
                "step_max_ms": round(1e3 * max(wall), 4),
                "step_cpu_mean_ms": round(1e3 * sum(cpu) / len(cpu), 4),
                "step_cpu_max_ms": round(1e3 * max(cpu), 4)}  # fmt: skip


WARM_S = 20.0
_warmed: set[tuple[str, str]] = set()  # (strategy, mapper) pairs this process has run


def _warm_up(spec: RunSpec) -> None:
    """Once per process and (strategy, mapper): the same run for `WARM_S` of robot time,
    untimed and discarded. Numba compiles a kernel (or loads it from its cache) at its first
    call in a process: seconds on a cold cache, a tenth of one on a warm one — the process's
    cost, not a step of the run. 3 s was too short: kernels first met when the robot drives
    (the obstacle memory's) compiled in the timed run (1.8 s and 0.27 s steps, the 116-run
    sweep on a fresh checkout). A kernel first met later still (re-localisation) compiles in
    its run. Runs are pure functions of their job, so the warm-up changes no row's result."""
    from mazebot.runner import RunSpec, run_episode

    if (spec.strategy, spec.mapper) in _warmed:
        return
    run_episode(RunSpec(spec.world, spec.config, spec.strategy, spec.mapper, spec.seed, WARM_S))
    _warmed.add((spec.strategy, spec.mapper))


def run_job(job: Job, keep: str = "none", keep_dir: str | None = None) -> dict[str, Any]:
    """One full run of `job` through the runner's public API; its row (never raises)."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        from mazebot.config import config_from_dict
        from mazebot.runner import RunSpec, run_episode

        config = config_from_dict(job.config, "job config")  # time limit included
        world = job.world.resolve(job.seed, config.robot.radius_m)
        spec = RunSpec(world, config, job.strategy, job.mapper, job.seed)
        _warm_up(spec)
        out = Path(keep_dir) / job.slug if keep_dir is not None and keep != "none" else None
        sinks: list[Any] = []
        if out is not None and keep in ("telemetry", "all"):
            from mazebot.record.telemetry import TelemetryRecorder

            out.mkdir(parents=True, exist_ok=True)
            meta = {"seed": job.seed, "world": world.name, "mapper": job.mapper, "key": job.key}
            sinks.append(TelemetryRecorder(out, meta=meta))
        timer = _Watch()
        heap.settle()  # as `mazebot run` does: no full collection of the set-up in a step
        result = run_episode(spec, sinks=sinks, on_tick=timer)
        for sink in sinks:
            sink.close()
        if result.end_reason == "interrupted":
            return failed_row(job, "interrupted", time.perf_counter() - t0, "interrupted")
        if out is not None and keep in ("maps", "all"):
            from mazebot.record.run_output import write_run

            write_run(result, out, extra={"key": job.key})
    except Exception as err:  # a failing run is a row, not the end of the sweep
        return failed_row(job, _one_line(err), time.perf_counter() - t0)
    return {
        **_base(job),
        "status": "ok",
        "error": None,
        "end_reason": result.end_reason,
        "robot_time_s": round(result.robot_time_s, 3),
        **result.measures,
        **motion_stats(result.trajectory),
        **bound_stats(result, timer.truth),
        "coverage_series": _coverage_series(result.series),
        "series_dt_s": SERIES_DT_S,
        **timer.stats(),
        "wall_s": round(time.perf_counter() - t0, 3),
        "cpu_s": round(time.process_time() - c0, 3),
        "host": platform.node(),
        "pid": os.getpid(),
    }
