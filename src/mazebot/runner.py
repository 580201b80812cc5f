"""The run loop: simulator → mapper → strategy → safety governor → simulator, one tick at a time.

The loop only steps and records (a trajectory row per tick in `eval.run_record`'s named
columns, the 1 s series, the counts); the end-of-run measures are `eval.run_record.run_measures`
of that record.

`Episode` is the pure, steppable loop (robot time only; Gymnasium-like `step()`); `run_episode`
drives it to the end, feeds every telemetry `Frame` to the sinks, and measures wall time (the
one place a clock is read, for reporting and optional real-time pacing). A KeyboardInterrupt
ends the run cleanly: the result up to that tick is returned, flagged `interrupted`.

Seeding: `mazebot.brain.seed_streams(seed)` gives the simulator, the mapper and the strategy
their own generators (the same split as on the robot), so a run is reproducible from its seed.
The run's length is the config's `contest.time_limit_s` (the one limit the loop, the governor,
the strategies and the dashboard read); `RunSpec(time_s=...)` is an override of it.

Faults (`config.faults`, `mazebot.sim.fault_injector`): the faults' two streams of
`seed_streams` draw the schedule and drive the injector, so a run without faults is unchanged. The brain receives the injector's view of each step, or nothing under lag
(then the brain is skipped for the tick and the base keeps its last command until its timeout),
while collisions, violations and the measures come from the true step.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import InitVar, dataclass, field
from typing import Any

import numpy as np

from mazebot.brain import Brain, seed_streams
from mazebot.config import MazebotConfig, with_overrides
from mazebot.eval.measures import map_measures
from mazebot.eval.run_record import (
    TRAJECTORY_COLUMNS,
    recovery_measures,
    run_measures,
    trajectory_row,
)
from mazebot.eval.truth import GroundTruth
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import BumperEvent, Pose2D, Twist
from mazebot.plugins import DEFAULT_MAPPER, DEFAULT_STRATEGY, simulator_sections
from mazebot.sim.fault_injector import FaultInjector
from mazebot.sim.faults import schedule_for
from mazebot.sim.simulator import SimStep, Simulator
from mazebot.telemetry import Frame, FrameSink
from mazebot.world.model import World


@dataclass(frozen=True, slots=True)
class RunSpec:
    world: World
    config: MazebotConfig = field(default_factory=MazebotConfig)
    strategy: str = DEFAULT_STRATEGY
    mapper: str = DEFAULT_MAPPER
    seed: int = 0
    time_s: InitVar[float | None] = None  # an override of config.contest.time_limit_s

    def __post_init__(self, time_s: float | None) -> None:
        if time_s is not None:
            cfg = with_overrides(self.config, {"contest.time_limit_s": time_s}, "--time")
            object.__setattr__(self, "config", cfg)

    @property
    def duration_s(self) -> float:
        """The run's length: the config's `contest.time_limit_s`."""
        return self.config.contest.time_limit_s


@dataclass(frozen=True, slots=True, eq=False)
class RunResult:
    spec: RunSpec
    measures: dict[str, Any]
    series: list[dict[str, float]]
    trajectory: np.ndarray  # (n, len(TRAJECTORY_COLUMNS))
    grid: OccupancyGrid
    robot_time_s: float
    wall_time_s: float
    end_reason: str  # "time", "done", "interrupted", "stopped"
    faults: dict[str, Any] = field(default_factory=dict)  # schedule, log, maps lost (or {})


class Episode:
    """One run, stepped tick by tick. Pure: no clock, no I/O."""

    def __init__(self, spec: RunSpec) -> None:
        self.spec = spec
        cfg = spec.config
        self.sim = Simulator(spec.world, simulator_sections(cfg), seed_streams(spec.seed).sim)
        self.brain = Brain(cfg, spec.strategy, spec.mapper, spec.seed)
        assert spec.world.start is not None
        self.start = spec.world.start
        self.truth = GroundTruth(spec.world, self.start)
        self.rows: list[tuple[float, ...]] = []
        self.series: list[dict[str, float]] = []
        self.collisions = 0
        self.violations = 0
        self.max_penetration_m = 0.0
        self.done = False
        self.coverage = 0.0
        self._last: SimStep = self.sim.reset()  # the true state now
        self.faults: FaultInjector | None = None
        if cfg.faults.preset != "none" or cfg.faults.file:
            streams = seed_streams(spec.seed)
            schedule = schedule_for(cfg.faults, spec.duration_s, streams.fault_schedule)
            self.faults = FaultInjector(schedule, self.sim, streams.fault_injector)
        self._seen: SimStep = self._last  # what the brain last received
        self._idle = False  # lag: the brain received nothing this tick
        self._frame: Frame | None = None
        self._est = self._sense(self._last)
        self._next_series_s = 0.0

    @property
    def mapper(self):
        return self.brain.mapper

    @property
    def strategy(self):
        return self.brain.strategy

    @property
    def governor(self):
        return self.brain.governor

    def _sense(self, st: SimStep) -> Pose2D:
        truth = st.true_pose.relative_to(self.start) if self.brain.needs_truth else None
        return self.brain.sense(st.odom, st.scan, truth)

    @property
    def t_s(self) -> float:
        return self._last.t_s

    def step(self) -> Frame:
        """Decide at the current tick, act for one tick; returns the frame of the decision."""
        st, seen = self._last, self._seen
        if st.t_s + 1e-9 >= self._next_series_s:
            self._record_series(st.t_s, self.mapper.grid())
            self._next_series_s += 1.0
        if self._idle and self._frame is not None:
            frame, cmd = self._idle_frame(st), None
        else:
            frame = self._decide(st, seen)
            cmd = frame.cmd
        self.rows.append(self._row(st, seen, frame.cmd))
        if self.done:
            return frame
        raw = self.sim.step(cmd)
        self.collisions += sum(1 for e in raw.bumper_events if e.state == BumperEvent.PRESSED)
        self.violations += int(raw.violation)
        self.max_penetration_m = max(self.max_penetration_m, raw.penetration_m)
        delivered = [raw] if self.faults is None else self.faults.sense(raw)
        for s in delivered:
            self._est = self._sense(s)
        self._idle = not delivered
        if delivered:
            self._seen = delivered[-1]
        self._last = raw
        return frame

    def _decide(self, st: SimStep, seen: SimStep) -> Frame:
        tried, lost = len(self.brain.relocalisations), len(self.brain.maps_lost)
        d = self.brain.decide(st.t_s, seen.odom, seen.bumpers)
        if len(self.brain.relocalisations) > tried and lost == 0:
            # judged against the truth, for the record, while the map frame is the start's
            truth = st.true_pose.relative_to(self.start)
            found = Pose2D(*self.brain.relocalisations[-1]["found"])
            err = found.relative_to(truth)
            self.brain.relocalisations[-1].update(
                error_m=round(math.hypot(err.x_m, err.y_m), 3),
                error_deg=round(math.degrees(abs(err.yaw_rad)), 1),
            )
        out, gov = d.output, d.governor
        frame = Frame(
            t_s=st.t_s,
            time_limit_s=self.spec.duration_s,
            tick_s=self.spec.config.sim.dt_s,
            pose=self._est,
            odom_pose=d.obs.odom.pose,
            cmd=gov.twist,
            desired=out.twist,
            velocity=seen.odom.twist,
            scan=d.obs.scan,
            scan_is_new=d.obs.scan_is_new,
            bumpers=seen.bumpers,
            strategy=self.spec.strategy,
            status=out.status,
            strategy_state=out.telemetry,
            safety_state={"state": gov.state, "reason": gov.reason, **gov.telemetry},
            grid=d.grid,
            map_version=self.brain.map_version,
            robot_radius_m=self.spec.config.robot.radius_m,
            laser_mount_x_m=self.spec.config.laser.mount_x_m,
            true_pose_map=st.true_pose.relative_to(self.start),
            coverage=self.coverage,
            violation=st.violation,
            min_obstacle_edge_m=st.min_edge_m,
            extra=self._extra(brain="ran"),
        )
        self._frame = frame
        if out.status == "done":
            self.done = True
        return frame

    def _idle_frame(self, st: SimStep) -> Frame:
        """The tick the brain skipped (lag): its last frame, with the true state of now."""
        assert self._frame is not None
        return dataclasses.replace(
            self._frame,
            t_s=st.t_s,
            scan_is_new=False,
            true_pose_map=st.true_pose.relative_to(self.start),
            coverage=self.coverage,
            violation=st.violation,
            min_obstacle_edge_m=st.min_edge_m,
            extra=self._extra(brain="skipped (lag): the base keeps the last command"),
        )

    def _extra(self, brain: str) -> dict[str, Any]:
        relocs, restarts = self.brain.relocalisations, self.brain.reloc_restarts
        if self.faults is None and not self.brain.maps_lost and not relocs and not restarts:
            return {}
        out: dict[str, Any] = {"brain": brain, "maps_lost": len(self.brain.maps_lost)}
        if relocs:
            out["relocalised"] = f"{sum(1 for r in relocs if r['accepted'])} of {len(relocs)}"
        if restarts:  # moved again during a re-localisation turn: it began again
            out["reloc_restarts"] = restarts
        if self.faults is not None:
            out["faults"] = self.faults.telemetry()
        return out

    def _row(self, st: SimStep, seen: SimStep, cmd: Twist) -> tuple[float, ...]:
        tp, op, ep, v = st.true_pose, seen.odom.pose, self._est, st.true_velocity
        return trajectory_row(
            t_s=st.t_s, true_x_m=tp.x_m, true_y_m=tp.y_m, true_yaw_rad=tp.yaw_rad,
            odom_x_m=op.x_m, odom_y_m=op.y_m, odom_yaw_rad=op.yaw_rad,
            est_x_m=ep.x_m, est_y_m=ep.y_m, est_yaw_rad=ep.yaw_rad,
            cmd_v_mps=cmd.linear_x, cmd_w_radps=cmd.angular_z,
            actual_v_mps=v.linear_x, actual_w_radps=v.angular_z,
        )  # fmt: skip

    def _record_series(self, t_s: float, grid: OccupancyGrid) -> None:
        m = map_measures(self.truth, grid)
        self.coverage = m.coverage
        self.series.append(
            {
                "t_s": round(t_s, 3),
                **{k: round(float(v), 5) for k, v in m.as_dict().items()},
                "collisions": self.collisions,
                "violations": self.violations,
            }
        )

    def finish(self, wall_time_s: float, end_reason: str) -> RunResult:
        grid = self.mapper.grid()
        self._record_series(self.t_s, grid)
        traj = np.array(self.rows, dtype=np.float64).reshape(-1, len(TRAJECTORY_COLUMNS))
        measures = run_measures(
            traj,
            self.start,
            self.series,
            map_measures(self.truth, grid),
            self.collisions,
            self.violations,
            self.max_penetration_m,
        )
        f = self.faults
        measures.update(
            recovery_measures(
                traj,
                self.t_s,
                None if f is None else f.schedule.as_list(),
                [] if f is None else f.log,
                self.brain.maps_lost,
                self.brain.relocalisation_record(self.t_s),
            )
        )
        measures["distance_m"] = measures.pop("distance_m")  # last, as run.json always had it
        return RunResult(
            spec=self.spec,
            measures=measures,
            series=self.series,
            trajectory=traj,
            grid=grid,
            robot_time_s=self.t_s,
            wall_time_s=wall_time_s,
            end_reason=end_reason,
            faults=self._fault_record(),
        )

    def _fault_record(self) -> dict[str, Any]:
        relocs = self.brain.relocalisation_record(self.t_s)
        if self.faults is None and not self.brain.maps_lost and not relocs:
            return {}
        f = self.faults
        return {
            "preset": None if f is None else f.schedule.name,
            "schedule": [] if f is None else f.schedule.as_list(),
            "log": [] if f is None else f.log,
            "maps_lost": self.brain.maps_lost,
            "relocalisations": relocs,
        }


def run_episode(
    spec: RunSpec,
    sinks: Sequence[FrameSink] = (),
    realtime: bool = False,
    speed: float = 1.0,
    should_stop: Callable[[], bool] | None = None,
    on_tick: Callable[[Episode], None] | None = None,
) -> RunResult:
    """Run an episode to its end (time limit, strategy done, stop request or Ctrl-C)."""
    t0 = time.perf_counter()
    ep = Episode(spec)
    reason = "time"
    n_ticks = int(round(spec.duration_s / spec.config.sim.dt_s))
    try:
        for _ in range(n_ticks):
            frame = ep.step()
            for sink in sinks:
                sink.on_frame(frame)
            if on_tick is not None:
                on_tick(ep)
            if ep.done:
                reason = "done"
                break
            if should_stop is not None and should_stop():
                reason = "stopped"
                break
            if realtime and speed > 0:
                lag = ep.t_s / speed - (time.perf_counter() - t0)
                if lag > 0:
                    time.sleep(lag)
    except KeyboardInterrupt:
        reason = "interrupted"
    except SystemError as err:  # Ctrl-C inside a compiled kernel arrives wrapped
        if not _caused_by_interrupt(err):
            raise
        reason = "interrupted"
    return ep.finish(time.perf_counter() - t0, reason)


def _caused_by_interrupt(err: BaseException | None) -> bool:
    while err is not None:
        if isinstance(err, KeyboardInterrupt):
            return True
        err = err.__cause__ or err.__context__
    return False
