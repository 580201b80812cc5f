"""The pinned escape: the heading away from what is near, and nbv driving out when pinned."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.explore.nbv_escape import (
    escape_heading,
    escape_move,
    escape_turn,
    occupied_near,
    plan_escape,
    surroundings,
)
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Odometry, Pose2D, wrap_angle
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
    assert esc is not None and abs(abs(esc.yaw_rad) - math.pi) < 0.3  # away from the wall: back


def test_the_escape_turn_slides_a_side_contact_back_never_across_the_front() -> None:
    assert escape_turn(-1.9, (False, False, True)) == pytest.approx(2 * math.pi - 1.9)
    assert escape_turn(1.9, (True, False, False)) == pytest.approx(1.9 - 2 * math.pi)
    # already turning away from the contact, or a contact ahead: the shorter way
    assert escape_turn(1.9, (False, False, True)) == 1.9
    assert escape_turn(-1.9, (True, False, False)) == -1.9
    assert escape_turn(-1.9, (False, True, False)) == -1.9
    assert escape_turn(-1.9, (True, True, True)) == -1.9


def test_pinned_with_the_right_bumper_pressed_nbv_turns_left_round_to_the_escape() -> None:
    """A block ahead and a wall on the left: the way out lies to the right-back. Turning right
    (the short way) would sweep the front bumpers over the contact on the right; the escape
    turns left, the long way, and keeps turning left once the bumper is released."""
    d = np.zeros((40, 40), np.int8)
    d[16:21, 24:27] = 100  # a block ahead of the robot
    d[23:25, 8:32] = 100  # a long wall along its left flank, touching
    g = OccupancyGrid(0.05, -1.0, -1.0, d)
    s = make_strategy("nbv", MazebotConfig(), np.random.default_rng(0))
    right = (False, False, True)
    s.step(_obs(10.0, right), g, 10.0)  # the first press: back off
    out = s.step(_obs(11.2, right), g, 11.2)  # backing off moved nothing: pinned
    esc = s.escape
    assert esc is not None and wrap_angle(esc.yaw_rad) < -0.2  # the way out turns right
    assert out.twist.linear_x == 0 and out.twist.angular_z > 0  # ... but it turns left
    out = s.step(_obs(11.3, (False,) * 3), g, 11.3)  # released: still the same way round
    assert out.twist.angular_z > 0


def test_an_escape_turns_the_planned_way_then_drives_and_is_over_when_out_or_late() -> None:
    """`plan_escape` and `escape_move`, pure: a wall ahead gives a heading behind; a right
    contact turns the long way (left) and has the extra turning time; the escape is over once
    the robot is `out_m` from where it began or its time is up."""
    pose = Pose2D(0.0, 0.0, 0.0)
    ahead = np.array([[0.25, -0.05], [0.25, 0.0], [0.25, 0.05]])
    esc = plan_escape(ahead, pose, (False, False, False), 0.178, 0.45, 1.0, 10.0)
    assert abs(abs(esc.yaw_rad) - math.pi) < 1e-6 and esc.until_s == 10.0
    assert escape_move(esc, pose, 5.0, 0.12).move == "turn"
    step = escape_move(esc, Pose2D(0.0, 0.0, esc.yaw_rad - 0.1), 5.0, 0.12)
    assert step.move == "drive" and step.err_rad == pytest.approx(0.1)
    assert escape_move(esc, Pose2D(-0.13, 0.0, math.pi), 5.0, 0.12).move == "over"
    assert escape_move(esc, pose, 10.0, 0.12).move == "over"
    right_front = np.array([[0.2, -0.2]])  # out is to the left-back; a right contact
    esc = plan_escape(right_front, pose, (False, False, True), 0.178, 0.45, 1.0, 10.0)
    assert esc.sign == 0.0 and esc.yaw_rad > 0  # the shorter way is already left: taken
    left_front = np.array([[0.2, 0.2]])  # out is to the right-back, but the contact is right
    esc = plan_escape(left_front, pose, (False, False, True), 0.178, 0.45, 1.0, 10.0)
    assert esc.sign > 0 and esc.until_s > 10.0  # the long way left, with time for it
    step = escape_move(esc, pose, 5.0, 0.12)
    assert step.move == "turn" and step.way == 1.0
