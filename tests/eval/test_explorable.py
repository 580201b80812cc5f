"""The explorable cells and the lower bound on hand-made worlds with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.eval.explorable import lower_bound
from mazebot.eval.truth import GroundTruth
from mazebot.msgs import Pose2D
from mazebot.world.model import Box, World


def _wall_with_gap(gap_m: float) -> World:
    """A 4 x 2 m arena split at x = 2 by a thin wall with one opening of `gap_m` at its middle."""
    t = 0.05
    h0 = (2.0 - gap_m) / 2
    return World(4.0, 2.0, (Box(2.0, h0 / 2, h0, t, 90.0), Box(2.0, 2.0 - h0 / 2, h0, t, 90.0)),
                 Pose2D(1.0, 1.0, 0.0))  # fmt: skip


def test_empty_arena_bound_is_the_distance_to_see_everything() -> None:
    w = World(3.0, 3.0, (), Pose2D(1.5, 1.5, 0.0))
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    lb = lower_bound(gt.analysis)
    # everything is in sight from the start: no travel needed
    assert lb.t100_s == 0.0
    # only cells >= 0.10 m from the walls count
    assert gt.n_explorable == pytest.approx((2.8 / 0.05) ** 2, rel=0.03)


def test_a_room_behind_a_passable_gap_counts_and_costs_travel() -> None:
    w = _wall_with_gap(0.5)
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    right = (gt.cx > 2.2) & (gt.sd >= 0.10)
    assert gt.explorable[right].mean() > 0.95
    lb = lower_bound(gt.analysis)
    # the far corners behind the wall are seen only from near the gap (≥ ~0.8 m of travel)
    assert 0.5 / 0.25 < lb.t100_s < 1.6 / 0.25


def test_a_room_seen_through_a_too_narrow_gap_counts_without_being_entered() -> None:
    w = _wall_with_gap(0.30)  # the robot (0.356 m) cannot pass; the sensor sees through it
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    right = (gt.cx > 2.2) & (gt.sd >= 0.10)
    assert not gt.analysis.reachable[right].any()
    # seen through the gap from the poses next to it, although never entered
    assert gt.explorable[right].mean() > 0.5


def test_closed_room_is_not_explorable() -> None:
    w = World(4.0, 2.0, (Box(2.0, 1.0, 2.0, 0.05, 90.0),), Pose2D(1.0, 1.0, 0.0))
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    assert not gt.explorable[gt.cx > 2.1].any()
    assert gt.explorable[(gt.cx < 1.9) & (gt.sd >= 0.10)].mean() > 0.99


def test_travel_is_a_lower_bound_of_the_straight_line() -> None:
    w = World(4.0, 4.0, (), Pose2D(0.5, 0.5, 0.0))
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    tr = gt.analysis.travel_m
    ok = np.isfinite(tr)
    straight = np.hypot(gt.cx - 0.5, gt.cy - 0.5)
    assert np.all(tr[ok] <= straight[ok] + 0.05 * math.sqrt(2))
    assert np.all(tr[ok] >= 0.95 * straight[ok] - 0.05)
