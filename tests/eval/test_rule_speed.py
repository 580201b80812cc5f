"""The rule-aware bound and the rule's speed along a route, on worlds with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from mazebot.eval.explorable import lower_bound
from mazebot.eval.rule_speed import allowed_speed_mps, rule_lower_bound, rule_route_speed_mps
from mazebot.eval.truth import GroundTruth
from mazebot.msgs import Pose2D
from mazebot.world.model import Box, World

RULE = (0.25, 0.10, 0.25)  # near distance, near speed, top speed


def _rule_bound(w: World):  # type: ignore[no-untyped-def]
    gt = GroundTruth(w, w.start)  # type: ignore[arg-type]
    return lower_bound(gt.analysis), rule_lower_bound(gt.analysis, gt.sd, gt.res, 0.178, *RULE)


def test_where_every_pose_is_near_a_wall_the_rule_bound_is_the_slow_speeds() -> None:
    # a corridor 0.8 m wide (the edge is never 0.25 m from both walls) with a thin wall across
    # it leaving a 0.45 m opening: the far part is seen only after driving to the opening
    w = World(3.0, 0.8, (Box(1.5, 0.175, 0.35, 0.05, 90.0),), Pose2D(0.4, 0.4, 0.0))
    lb, rb = _rule_bound(w)
    assert lb.t95_s > 1.0
    assert rb.t95_s == pytest.approx(lb.t95_s * 0.25 / 0.10, rel=1e-6)
    assert rb.t100_s == pytest.approx(lb.t100_s * 0.25 / 0.10, rel=1e-6)


def test_in_the_open_the_rule_costs_only_the_approach_to_walls() -> None:
    # a room behind a wall with a 0.6 m gap: the way to it crosses the slow band at the gap
    t, gap = 0.05, 0.6
    h0 = (4.0 - gap) / 2
    w = World(6.0, 4.0, (Box(3.0, h0 / 2, h0, t, 90.0), Box(3.0, 4.0 - h0 / 2, h0, t, 90.0)),
              Pose2D(1.5, 2.0, 0.0))  # fmt: skip
    lb, rb = _rule_bound(w)
    assert lb.t100_s < rb.t100_s < lb.t100_s * 0.25 / 0.10 * 0.8


def test_the_route_speed_is_distance_over_the_time_at_the_cap() -> None:
    near, far = 0.1, 0.5  # edge clearances
    assert allowed_speed_mps(np.array([near, far]), *RULE).tolist() == [0.10, 0.25]
    assert rule_route_speed_mps(np.full(5, 0.01), np.full(5, near), RULE) == pytest.approx(0.10)
    assert rule_route_speed_mps(np.full(5, 0.01), np.full(5, far), RULE) == pytest.approx(0.25)
    # one metre slow and one fast: 2 m in 10 s + 4 s
    mixed = rule_route_speed_mps(np.array([1.0, 1.0]), np.array([near, far]), RULE)
    assert mixed == pytest.approx(2.0 / 14.0)
    assert rule_route_speed_mps(np.zeros(3), np.full(3, near), RULE) == 0.0
