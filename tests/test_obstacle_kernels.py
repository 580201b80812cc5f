"""The obstacle memory's compiled kernels (`mazebot.obstacle_kernels`): the map layer along a
motion, points along a motion, scan points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.mapping.grid import FREE, UNKNOWN
from mazebot.obstacle_kernels import (
    GridQuery,
    Motion,
    ScanGeometry,
    SeenView,
    grid_nearest_along,
    points_nearest_along,
    scan_points,
)

R = 0.178


def _grid(value: int, size_m: float = 6.0) -> np.ndarray:
    n = int(size_m / 0.05)
    return np.full((n, n), value, dtype=np.int8)


def _centres(data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    xs = -3.0 + (np.arange(data.shape[1]) + 0.5) * 0.05
    ys = -3.0 + (np.arange(data.shape[0]) + 0.5) * 0.05
    return np.meshgrid(xs, ys)


STILL = Motion(0.0, 0.0, 0.0, 0.0, 0.0, 1)
NONE = SeenView(np.full((1, 1), -np.inf), 0.0, 1.0, math.inf, 1.0, 0.0, 0.0, 0.0)  # no seen layer


def test_unknown_cells_count_as_obstacles_but_not_under_the_footprint() -> None:
    unknown = _grid(UNKNOWN)
    occ, unk = grid_nearest_along(unknown, -3.0, -3.0, 0.05, STILL, GridQuery(0.8, R, True), NONE)
    assert math.isinf(occ) and R - 0.05 < unk < R + 0.05
    data = _grid(FREE)
    xs, ys = _centres(data)
    data[np.hypot(xs, ys) < R] = UNKNOWN
    assert math.isinf(
        grid_nearest_along(data, -3.0, -3.0, 0.05, STILL, GridQuery(0.8, R, True), NONE)[1]
    )
    assert math.isinf(
        grid_nearest_along(unknown, -3.0, -3.0, 0.05, STILL, GridQuery(0.8, R, False), NONE)[1]
    )


def test_the_map_layer_measures_along_the_motion_and_only_within_reach() -> None:
    data = _grid(FREE)
    xs, ys = _centres(data)
    data[(xs > 1.0) & (xs < 1.2) & (np.abs(ys) < 0.5)] = 100  # a box 1 m ahead
    q = GridQuery(2.0, R, True)
    ahead = Motion(0.0, 0.0, 0.0, 0.5, 0.0, 4)
    back = Motion(0.0, 0.0, 0.0, -0.5, 0.0, 4)
    assert grid_nearest_along(data, -3.0, -3.0, 0.05, ahead, q, NONE)[0] == pytest.approx(
        0.5, abs=0.04
    )
    assert grid_nearest_along(data, -3.0, -3.0, 0.05, back, q, NONE)[0] == pytest.approx(
        1.0, abs=0.04
    )
    far = GridQuery(0.6, R, True)  # the box lies beyond the reach of the start
    assert math.isinf(grid_nearest_along(data, -3.0, -3.0, 0.05, ahead, far, NONE)[0])
    # off the grid: nothing is known; unknown counts as near
    off = Motion(50.0, 50.0, 0.0, 0.1, 0.0, 2)
    occ, unk = grid_nearest_along(data, -3.0, -3.0, 0.05, off, q, NONE)
    assert math.isinf(occ) and unk == -math.inf


def test_a_turning_motion_follows_its_arc() -> None:
    pts = np.array([[0.0, 1.0], [1.0, 0.0]])  # beside, and straight ahead
    t = np.zeros(2)
    # a quarter circle of radius 1 to the left, centred on (0, 1), ends at (1, 1)
    arc = Motion(0.0, 0.0, 0.0, math.pi / 2, 1.0, 32)
    d = points_nearest_along(pts, t, 0.0, arc)
    assert d == pytest.approx(math.sqrt(2) - 1, abs=0.01)  # both points: the arc passes between
    line = Motion(0.0, 0.0, 0.0, math.pi / 2, 0.0, 32)
    assert points_nearest_along(pts, t, 0.0, line) == pytest.approx(0.0, abs=1e-9)


def test_points_older_than_asked_and_nan_points_are_skipped() -> None:
    pts = np.array([[0.5, 0.0], [np.nan, np.nan], [2.0, 0.0]])
    t = np.array([1.0, 5.0, 5.0])
    assert points_nearest_along(pts, t, 0.0, STILL) == pytest.approx(0.5)
    assert points_nearest_along(pts, t, 2.0, STILL) == pytest.approx(2.0)
    assert math.isinf(points_nearest_along(pts[:0], t[:0], 0.0, STILL))


def test_scan_points_place_returns_and_nan_beams_as_configured() -> None:
    g = ScanGeometry(-0.5, 0.5, 0.45, 10.0, -0.087, True)
    ranges = np.array([1.0, np.nan, 20.0])
    pts = scan_points(ranges, g, 1.0, 2.0, math.pi / 2)
    # the middle beam points straight ahead (+y in the world): NaN counts at range_min
    assert pts[1] == pytest.approx([1.0, 2.0 - 0.087 + 0.45])
    assert np.isnan(pts[2]).all()  # beyond range_max: no obstacle
    assert math.hypot(pts[0][0] - 1.0, pts[0][1] - 2.0 + 0.087) == pytest.approx(1.0)
    g2 = g._replace(nan_is_near=False)
    assert np.isnan(scan_points(ranges, g2, 1.0, 2.0, 0.0)[1]).all()
