"""The pinned escape: the heading away from what is near, and nbv driving out when pinned."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.nbv_escape import escape_heading, occupied_near, surroundings
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Odometry, Pose2D
from mazebot.plugins import make_strategy


def test_heading_points_away_from_the_one_near_point() -> None:
    pts = np.array([[0.25, 0.0]])  # just ahead
    assert abs(escape_heading(pts, 0.178, 0.45, 0.0)) == pytest.approx(math.pi)
    pts = np.array([[0.0, -0.22]])  # on the right
    assert escape_heading(pts, 0.178, 0.45, 0.0) == pytest.approx(math.pi / 2)


def test_a_wedge_opens_to_its_mouth_and_the_nearest_side_dominates() -> None:
    # walls ahead-left and ahead-right, symmetric: out is straight back
    pts = np.array([[0.2, 0.1], [0.2, -0.1]])
    assert abs(abs(escape_heading(pts, 0.178, 0.45, 0.0)) - math.pi) < 1e-6
    # the right one nearer: out leans left of straight back
    pts = np.array([[0.2, 0.12], [0.19, -0.08]])
    yaw = escape_heading(pts, 0.178, 0.45, 0.0)
    assert math.pi / 2 < yaw < math.pi


def test_nothing_near_or_a_balanced_ring_gives_the_fallback() -> None:
    assert escape_heading(np.zeros((0, 2)), 0.178, 0.45, 1.0) == 1.0
    assert escape_heading(np.array([[1.0, 0.0]]), 0.178, 0.45, 1.0) == 1.0
    a = np.linspace(0, 2 * math.pi, 8, endpoint=False)
    ring = 0.3 * np.column_stack([np.cos(a), np.sin(a)])
    assert escape_heading(ring, 0.178, 0.45, -2.0) == -2.0


def test_occupied_near_lists_only_the_cells_in_reach() -> None:
    d = np.zeros((40, 40), np.int8)
    d[20, 24] = 100  # centre (0.225, 0.025) from a robot at (0, 0)
    d[20, 39] = 100  # 0.975 m away
    g = OccupancyGrid(0.05, -1.0, -1.0, d)
    pts = occupied_near(g, Pose2D(0.0, 0.0, 0.0), 0.45)
    assert pts.shape == (1, 2) and pts[0] == pytest.approx([0.225, 0.025])


def test_surroundings_puts_cells_contacts_and_odometry_returns_in_one_map_frame() -> None:
    d = np.zeros((40, 40), np.int8)
    d[20, 24] = 100  # the cell centred (0.225, 0.025) in the map
    g = OccupancyGrid(0.05, -1.0, -1.0, d)
    pose = Pose2D(0.0, 0.0, math.pi / 2)  # the map says the robot faces +y
    odom = Pose2D(5.0, 5.0, 0.0)  # odometry says it faces +x: the frames differ by 90°
    contacts = np.array([[0.0, -0.2]])
    ahead_in_odom = np.array([[0.3, 0.0]])  # a return 0.3 m ahead, as odometry saw it
    pts = surroundings(g, pose, odom, contacts, ahead_in_odom, 0.45)
    assert pts.shape == (3, 2)
    assert pts[0] == pytest.approx([0.225, 0.025])
    assert pts[1] == pytest.approx([0.0, -0.2])
    assert pts[2] == pytest.approx([0.0, 0.3], abs=1e-12)  # ahead is +y in the map frame
    assert surroundings(g, pose, odom, np.zeros((0, 2)), np.zeros((0, 2)), 0.45).shape == (1, 2)


def _obs(t: float, bumpers: tuple[bool, bool, bool]) -> Observation:
    p = Pose2D(0.0, 0.0, 0.0)
    return Observation(t, Odometry(t, p), None, False, bumpers, p)


def test_pinned_nbv_turns_away_then_drives_out_instead_of_backing_into_the_wedge() -> None:
    """Two bumps at the same place within the pin window (backing off moved nothing): the
    robot faces away from the wall ahead and drives out forward."""
    d = np.zeros((40, 40), np.int8)
    d[17:24, 24] = 100  # a wall 0.2 m ahead of the centre
    g = OccupancyGrid(0.05, -1.0, -1.0, d)
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    front = (False, True, False)
    out = s.step(_obs(10.0, front), g, 10.0)
    assert out.twist.linear_x < 0  # the first bump: back off
    out = s.step(_obs(11.2, front), g, 11.2)  # backing off did not move it: pinned
    assert out.status == "bumper"
    assert out.twist.linear_x == 0 and abs(out.twist.angular_z) > 0  # turning to face out
    esc = s.escape
    assert esc is not None and abs(abs(esc[0]) - math.pi) < 0.3  # away from the wall: back
