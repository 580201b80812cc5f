"""A run's record and the measures computed from it.

The run loop only steps and records: one trajectory row per tick (`TRAJECTORY_COLUMNS`, read
back by name through `col`), the 1 s series of map measures, and the counts of collisions and
speed-rule violations. `run_measures` turns that record into the end-of-run measures of
`run.json` (the map measures of the final map, t95, ATE, time stuck, distance) and
`recovery_measures` the fault and recovery ones, so anything that has the record — the run loop,
a benchmark, a test — computes them the same way. `trajectory_row` builds a row by name.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from mazebot.eval.measures import MapMeasures
from mazebot.eval.recovery import recovery_delays
from mazebot.eval.trajectory import ate_rmse, stuck_spans, t_reach
from mazebot.msgs import Pose2D

TRAJECTORY_COLUMNS = (
    "t_s",
    "true_x_m", "true_y_m", "true_yaw_rad",  # world frame
    "odom_x_m", "odom_y_m", "odom_yaw_rad",  # odom frame (= start pose)
    "est_x_m", "est_y_m", "est_yaw_rad",  # map frame (= start pose)
    "cmd_v_mps", "cmd_w_radps", "actual_v_mps", "actual_w_radps",
)  # fmt: skip
_INDEX = {name: i for i, name in enumerate(TRAJECTORY_COLUMNS)}


def trajectory_row(**values: float) -> tuple[float, ...]:
    """One trajectory row from its named values (every column of `TRAJECTORY_COLUMNS`)."""
    if values.keys() != _INDEX.keys():
        raise ValueError(f"trajectory row: columns {sorted(set(values) ^ set(_INDEX))}")
    return tuple(values[n] for n in TRAJECTORY_COLUMNS)


def col(*names: str) -> int | list[int]:
    """The column index of one name, or the list of indices of several."""
    idx = [_INDEX[n] for n in names]
    return idx[0] if len(idx) == 1 else idx


def run_measures(
    trajectory: np.ndarray,
    start: Pose2D,
    series: Sequence[dict[str, float]],
    final: MapMeasures,
    collisions: int,
    violations: int,
    max_penetration_m: float,
) -> dict[str, Any]:
    """The end-of-run measures from the record (`trajectory` rows in `TRAJECTORY_COLUMNS`)."""
    traj = np.asarray(trajectory, dtype=np.float64).reshape(-1, len(TRAJECTORY_COLUMNS))
    t = traj[:, col("t_s")]
    true_world = traj[:, col("true_x_m", "true_y_m", "true_yaw_rad")]
    true_map = [Pose2D(*r).relative_to(start) for r in true_world]
    true_xy = np.array([[p.x_m, p.y_m] for p in true_map]).reshape(-1, 2)
    est_xy = traj[:, col("est_x_m", "est_y_m")]
    tx, ty = traj[:, col("true_x_m")], traj[:, col("true_y_m")]
    longest, total = stuck_spans(t, traj[:, col("true_x_m", "true_y_m")])
    times = [s["t_s"] for s in series]
    return {
        **final.as_dict(),
        "t95_s": t_reach(times, [s["coverage"] for s in series], 0.95),
        "collisions": collisions,
        "violations": violations,
        "max_penetration_m": max_penetration_m,
        "ate_m": ate_rmse(est_xy, true_xy),
        "longest_stuck_s": longest,
        "stuck_s": total,
        "distance_m": float(np.sum(np.hypot(np.diff(tx), np.diff(ty)))) if len(traj) > 1 else 0.0,
    }


def recovery_measures(
    trajectory: np.ndarray,
    end_s: float,
    schedule: Sequence[dict[str, Any]] | None,
    fault_log: Sequence[dict[str, Any]],
    maps_lost: Sequence[dict[str, Any]],
    relocalisations: Sequence[dict[str, Any]],
) -> dict[str, Any]:
    """The fault and recovery measures of `run.json` from the record: maps lost, re-localisation
    attempts and those accepted, faults injected (`schedule` None: none were) and the recovery
    delays of the isolated ones (`mazebot.eval.recovery`)."""
    out: dict[str, Any] = {
        "maps_lost": len(maps_lost),
        "relocalisations": len(relocalisations),
        "relocalised": sum(1 for r in relocalisations if r["accepted"]),
        "reloc_restarts": sum(len(r.get("restarts", ())) for r in relocalisations),
    }
    traj = np.asarray(trajectory, dtype=np.float64).reshape(-1, len(TRAJECTORY_COLUMNS))
    if schedule is None or len(traj) == 0:
        return out | {"faults_injected": 0, "fault_recoveries": 0, "fault_recovery_max_s": None}
    rec = recovery_delays(
        schedule, traj[:, col("t_s")], traj[:, col("actual_v_mps")],
        traj[:, col("actual_w_radps")], end_s,
    )  # fmt: skip
    return out | {
        "faults_injected": sum(1 for n in fault_log if n["phase"] == "start"),
        "fault_recoveries": len(rec),
        "fault_recovery_max_s": round(max(rec), 3) if rec else None,
    }
