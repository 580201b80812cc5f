"""Mapping on a given pose: every valid beam ray-cast, NaN beams ignored, map versioning."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.errors import ConfigError
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN
from mazebot.msgs import LaserScan, Odometry, Pose2D
from mazebot.plugins import make_mapper


def scan(ranges: np.ndarray) -> LaserScan:
    n = len(ranges)
    return LaserScan(0.0, -0.5, -0.5 + (n - 1) * 0.01, 0.01, 0.45, 10.0, ranges)


def test_a_wall_ahead_is_occupied_and_the_way_to_it_free() -> None:
    m = make_mapper("odom", MazebotConfig(), np.random.default_rng(0))
    odom = Odometry(0.0, Pose2D(0.0, 0.0, 0.0))
    angles = -0.5 + 0.01 * np.arange(101)
    ranges = (2.0 + 0.087) / np.cos(angles)  # wall at x = 2 m from the base (laser behind)
    v0 = m.map_version
    for _ in range(3):
        m.update(odom, scan(ranges))
    g = m.grid()
    assert m.map_version > v0
    assert g.value_at(2.02, 0.0) == OCCUPIED
    assert g.value_at(1.0, 0.0) == FREE
    assert g.value_at(1.0, 0.3) == FREE
    assert g.value_at(3.0, 0.0) == UNKNOWN
    assert g.value_at(-1.0, 0.0) == UNKNOWN


def test_nan_beams_are_ignored_and_do_not_bump_the_version() -> None:
    m = make_mapper("odom", MazebotConfig(), np.random.default_rng(0))
    v0 = m.map_version
    m.update(Odometry(0.0, Pose2D()), scan(np.full(50, np.nan)))
    assert m.map_version == v0
    assert (m.grid().data == UNKNOWN).all()


def test_odom_mapper_uses_odometry_and_truth_mapper_the_truth() -> None:
    odom = Odometry(0.0, Pose2D(1.0, 0.0, math.pi / 2))
    truth = Pose2D(0.0, 1.0, 0.0)
    o = make_mapper("odom", MazebotConfig(), np.random.default_rng(0))
    t = make_mapper("truth", MazebotConfig(), np.random.default_rng(0))
    assert o.update(odom, None) == odom.pose
    assert t.update(odom, None, truth) == truth
    assert t.needs_truth and not o.needs_truth


def test_unknown_mapper_is_a_clear_error() -> None:
    with pytest.raises(ConfigError, match="did you mean 'odom'"):
        make_mapper("odm", MazebotConfig(), np.random.default_rng(0))


def test_relocalise_moves_the_odom_pose_and_later_motion_follows_from_there() -> None:
    m = make_mapper("odom", MazebotConfig(), np.random.default_rng(0))
    odom = Odometry(0.0, Pose2D(1.0, 2.0, 0.5))
    assert m.update(odom, None) == odom.pose
    m.relocalise(Pose2D(-0.3, 0.4, -1.0), odom)
    p = m.update(Odometry(0.1, odom.pose.compose(Pose2D(0.2, 0.0, 0.1))), None)
    want = Pose2D(-0.3, 0.4, -1.0).compose(Pose2D(0.2, 0.0, 0.1))
    assert (p.x_m, p.y_m, p.yaw_rad) == pytest.approx((want.x_m, want.y_m, want.yaw_rad))
