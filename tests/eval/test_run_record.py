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
