"""The bump layer (`mazebot.contacts`): the bumper geometry in one place, retention, the two
frames and the two kinds of contact."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.contacts import (
    BUMPER_SPANS_RAD,
    CONTACT_OUT_M,
    PRESSED,
    SHOWN,
    ContactLayer,
    contact_points,
)
from mazebot.msgs import Pose2D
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
    assert len(layer.array(PRESSED)) == kept  # the governor forgets them
    assert len(layer.map_array(SHOWN)) == kept  # a strategy's view that forgets too
    assert len(layer.map_array(SHOWN, seen_through=True)) == 3  # one that keeps them


def test_points_outside_the_view_are_kept() -> None:
    cfg = MazebotConfig()
    layer = ContactLayer(R)
    layer.add(Pose2D(), (False, True, False), 0.0)
    scan = scan_from_config(cfg.laser, 1.0, np.full(cfg.laser.beams, 3.0))
    layer.forget_seen_through(scan, Pose2D(-0.5, 0.0, math.pi))  # looking away
    assert len(layer) == 3


def test_each_point_is_kept_in_both_frames_and_for_whom() -> None:
    """A plain press is the governor's and the strategy's; a press only shown (the governor's
    `blocked`) is the strategy's alone, one really pressed but hidden (stuck) the governor's."""
    layer = ContactLayer(R)
    odom, map_pose = Pose2D(), Pose2D(2.0, 1.0, math.pi / 2)
    layer.add(odom, (False, True, False), 0.0, map_pose)
    assert layer.array(PRESSED)[1] == pytest.approx([R + CONTACT_OUT_M, 0.0])
    assert layer.map_array(SHOWN)[1] == pytest.approx([2.0, 1.0 + R + CONTACT_OUT_M])
    layer.add(odom, (False, False, False), 1.0, map_pose, shown=(True, False, False))  # blocked
    layer.add(odom, (False, False, True), 2.0, map_pose, shown=(False, False, False))  # stuck
    assert len(layer) == 9
    assert list(layer.times(PRESSED)) == [0.0] * 3 + [2.0] * 3
    assert list(layer.times(SHOWN)) == [0.0] * 3 + [1.0] * 3


def test_a_tick_is_folded_once_and_unpressed_scans_forget_what_they_see_through() -> None:
    la = MazebotConfig().laser
    layer = ContactLayer(R)
    press = (False, True, False)
    layer.observe(Pose2D(), Pose2D(), press, press, None, False, 1.0)
    layer.observe(Pose2D(), Pose2D(), press, press, None, False, 1.0)  # the governor's, again
    assert len(layer) == 3
    far = scan_from_config(la, 2.0, np.full(la.beams, 3.0))
    back, turned = Pose2D(-0.5, 0.0, 0.0), Pose2D(-0.5, 0.0, math.pi)
    layer.observe(turned, turned, press, press, far, True, 2.0)  # pressed: nothing forgotten
    assert len(layer) == 6
    layer.observe(back, back, (False,) * 3, (False,) * 3, far, True, 3.0)
    assert len(layer.array(PRESSED)) == 3  # those 0.5 m ahead were seen through; behind not


def test_a_new_map_forgets_the_map_frame_copies_the_governors_stay() -> None:
    layer = ContactLayer(R)
    layer.add(Pose2D(), (True, False, False), 0.0, shown=(True, False, False))
    layer.add(Pose2D(), (False, False, False), 1.0, shown=(False, True, False))
    layer.new_map()
    assert len(layer.map_array(SHOWN)) == 0
    assert len(layer.array(PRESSED)) == 3 and len(layer) == 3


def test_retention_is_per_kind_so_strategy_points_never_crowd_out_the_governors() -> None:
    layer = ContactLayer(R, max_points=6)
    layer.add(Pose2D(), (True, False, False), 0.0)
    for k in range(5):  # many presses shown to the strategy only
        layer.add(Pose2D(k, 0.0, 0.0), (False,) * 3, 1.0 + k, shown=(False, True, False))
    assert len(layer.array(PRESSED)) == 3  # the governor's first press is still there
    assert list(layer.times(SHOWN)) == [4.0] * 3 + [5.0] * 3  # the newest 6 of the strategy's


def test_a_broken_odometry_pose_places_nothing() -> None:
    layer = ContactLayer(R)
    layer.add(Pose2D(math.nan, 0.0, 0.0), (True, True, True), 0.0)
    assert len(layer) == 0
