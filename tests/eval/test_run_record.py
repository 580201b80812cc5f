"""End-of-run measures from a run's record, read by column name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.eval.measures import MapMeasures
from mazebot.eval.run_record import TRAJECTORY_COLUMNS, col, run_measures
from mazebot.msgs import Pose2D

FINAL = MapMeasures(0.9, 0.8, 1.0, 0.0, 0)


def _record(n: int, start: Pose2D, est_offset_m: float) -> np.ndarray:
    """A straight drive along the start heading at 0.1 m/s, one row per 0.1 s."""
    traj = np.zeros((n, len(TRAJECTORY_COLUMNS)))
    t = 0.1 * np.arange(n)
    d = 0.1 * t
    traj[:, col("t_s")] = t
    traj[:, col("true_x_m")] = start.x_m + d * math.cos(start.yaw_rad)
    traj[:, col("true_y_m")] = start.y_m + d * math.sin(start.yaw_rad)
    traj[:, col("true_yaw_rad")] = start.yaw_rad
    traj[:, col("est_x_m")] = d + est_offset_m  # the map frame is the start pose
    return traj


def test_columns_are_read_by_name() -> None:
    assert col("t_s") == 0
    assert col("est_x_m", "est_y_m") == [7, 8]
    assert TRAJECTORY_COLUMNS[col("cmd_w_radps")] == "cmd_w_radps"  # type: ignore[index]


def test_measures_come_from_the_record() -> None:
    start = Pose2D(1.0, 2.0, math.pi / 2)
    series = [{"t_s": 0.0, "coverage": 0.1}, {"t_s": 1.0, "coverage": 0.96}]
    m = run_measures(_record(101, start, 0.0), start, series, FINAL, 2, 0, 0.0)
    assert m["distance_m"] == pytest.approx(1.0)
    assert m["ate_m"] == pytest.approx(0.0, abs=1e-9)
    assert m["t95_s"] == 1.0 and m["collisions"] == 2 and m["coverage"] == 0.9
    off = run_measures(_record(101, start, 0.05), start, series, FINAL, 0, 0, 0.0)
    assert off["ate_m"] == pytest.approx(0.05)


def test_an_empty_record_has_zero_measures() -> None:
    m = run_measures(np.zeros((0, len(TRAJECTORY_COLUMNS))), Pose2D(), [], FINAL, 0, 0, 0.0)
    assert m["distance_m"] == 0.0 and m["ate_m"] == 0.0 and m["t95_s"] is None


def test_a_row_is_built_by_name_and_a_missing_column_is_refused() -> None:
    from mazebot.eval.run_record import TRAJECTORY_COLUMNS, col, trajectory_row

    values = {n: float(i) for i, n in enumerate(TRAJECTORY_COLUMNS)}
    row = trajectory_row(**values)
    assert row[col("est_yaw_rad")] == values["est_yaw_rad"] and len(row) == len(values)
    del values["cmd_v_mps"]
    with pytest.raises(ValueError, match="cmd_v_mps"):
        trajectory_row(**values)


def test_the_recovery_measures_come_from_the_record() -> None:
    from mazebot.eval.run_record import TRAJECTORY_COLUMNS, col, recovery_measures

    t = np.arange(0.0, 30.0, 0.1)
    traj = np.zeros((len(t), len(TRAJECTORY_COLUMNS)))
    traj[:, col("t_s")] = t
    traj[t >= 12.0, col("actual_v_mps")] = 0.1  # moves 2 s after the fault's end
    schedule = [{"kind": "dropout", "start_s": 5.0, "duration_s": 5.0}]
    log = [{"phase": "start"}, {"phase": "end"}]
    relocs = [{"accepted": True, "restarts": [{"t_s": 3.0}, {"t_s": 4.0}]}, {"accepted": False}]
    m = recovery_measures(traj, 30.0, schedule, log, [{"t_s": 1.0}], relocs)
    assert m == {
        "maps_lost": 1, "relocalisations": 2, "relocalised": 1, "reloc_restarts": 2,
        "faults_injected": 1, "fault_recoveries": 1, "fault_recovery_max_s": 2.0,
    }  # fmt: skip
    none = recovery_measures(traj, 30.0, None, [], [], [])
    assert none["faults_injected"] == 0 and none["fault_recovery_max_s"] is None
