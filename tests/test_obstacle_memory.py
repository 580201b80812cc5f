"""The obstacle memory: the bumper geometry in one place, the contact layer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.msgs import Pose2D
from mazebot.obstacle_memory import (
    BUMPER_SPANS_RAD,
    CONTACT_OUT_M,
    ContactLayer,
    contact_points,
)
from mazebot.sim.laser import scan_from_config

R = 0.178


@pytest.mark.parametrize("which", [0, 1, 2])
def test_contact_points_lie_on_the_pressed_bumpers_span_just_outside_the_edge(which: int) -> None:
    pose = Pose2D(1.0, 2.0, math.radians(30.0))
    bumpers = tuple(i == which for i in range(3))
    pts = contact_points(pose, bumpers, R)  # type: ignore[arg-type]
    assert len(pts) == 3
    lo, hi = BUMPER_SPANS_RAD[which]
    for x, y in pts:
        assert math.hypot(x - 1.0, y - 2.0) == pytest.approx(R + CONTACT_OUT_M)
        rel = math.atan2(y - 2.0, x - 1.0) - pose.yaw_rad
        assert lo < rel < hi


def test_no_bumper_pressed_no_contact() -> None:
    assert contact_points(Pose2D(), (False, False, False), R) == []


def test_the_layer_keeps_the_newest_points_within_its_horizon() -> None:
    layer = ContactLayer(R, horizon_s=10.0, max_points=4)
    layer.add(Pose2D(), (False, True, False), 0.0)
    assert len(layer) == 3
    layer.add(Pose2D(1.0, 0.0, 0.0), (True, False, False), 5.0)
    assert len(layer) == 4  # capped: the oldest two went
    assert layer.points()[-1][0] > 1.0 - R  # the newest kept
    layer.add(Pose2D(2.0, 0.0, 0.0), (False, False, False), 12.0)
    assert len(layer) == 3  # the points of t = 0 are past the horizon
    assert layer.array().shape == (3, 2)
    layer.reset()
    assert len(layer) == 0 and layer.array().shape == (0, 2)


@pytest.mark.parametrize(("range_m", "kept"), [(3.0, 0), (0.3, 3), (math.nan, 3)])
def test_points_the_scan_sees_past_are_forgotten(range_m: float, kept: int) -> None:
    cfg = MazebotConfig()
    layer = ContactLayer(R)
    layer.add(Pose2D(), (False, True, False), 0.0)
    scan = scan_from_config(cfg.laser, 1.0, np.full(cfg.laser.beams, range_m))
    layer.forget_seen_through(scan, Pose2D(-0.5, 0.0, 0.0))
    assert len(layer) == kept


def test_points_outside_the_view_are_kept() -> None:
    cfg = MazebotConfig()
    layer = ContactLayer(R)
    layer.add(Pose2D(), (False, True, False), 0.0)
    scan = scan_from_config(cfg.laser, 1.0, np.full(cfg.laser.beams, 3.0))
    layer.forget_seen_through(scan, Pose2D(-0.5, 0.0, math.pi))  # looking away
    assert len(layer) == 3
