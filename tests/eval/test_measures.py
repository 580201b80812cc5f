"""The map measures on hand-made maps with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from mazebot.eval.measures import map_measures
from mazebot.eval.trajectory import ate_rmse, stuck_spans, t_reach
from mazebot.eval.truth import GroundTruth
from mazebot.mapping.grid import OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.world.model import Box, Cylinder, World

WORLD = World(
    4.0,
    3.0,
    (Box(2.0, 1.5, 1.0, 0.4, 0.0), Cylinder(3.2, 2.2, 0.25)),
    Pose2D(1.0, 1.0, 0.0),
)


@pytest.fixture(scope="module")
def truth() -> GroundTruth:
    assert WORLD.start is not None
    return GroundTruth(WORLD, WORLD.start)


def test_the_truth_itself_scores_perfectly(truth: GroundTruth) -> None:
    m = map_measures(truth, truth.as_grid())
    assert m.coverage == pytest.approx(1.0)
    assert m.wall_recall == pytest.approx(1.0)
    assert m.wall_precision == pytest.approx(1.0)
    assert m.false_free == 0.0 and m.false_free_cells == 0


def test_rotated_start_still_scores_nearly_perfectly() -> None:
    start = Pose2D(1.03, 0.97, 0.7)
    truth = GroundTruth(WORLD, start)
    m = map_measures(truth, truth.as_grid())
    assert m.coverage > 0.97
    assert m.wall_recall > 0.97
    assert m.wall_precision > 0.97
    assert m.false_free < 0.005


def test_an_empty_map_covers_nothing(truth: GroundTruth) -> None:
    empty = OccupancyGrid(0.05, -8.0, -8.0, np.full((320, 320), UNKNOWN, dtype=np.int8))
    m = map_measures(truth, empty)
    assert m.coverage == 0.0
    assert m.wall_recall == 0.0
    assert m.wall_precision == 1.0  # nothing claimed, nothing wrong


def test_shifting_the_truth_by_20cm_hurts_precision_and_false_free(truth: GroundTruth) -> None:
    g = truth.as_grid()
    shifted = OccupancyGrid(g.resolution_m, g.origin_x_m + 0.2, g.origin_y_m, g.data)
    m = map_measures(truth, shifted)
    assert m.wall_precision < 0.8
    assert m.false_free_cells > 0
    assert m.coverage < 0.97  # the cells within 0.10 m of a surface do not count


def test_occupied_cells_far_beyond_the_wall_are_imprecise(truth: GroundTruth) -> None:
    g = truth.as_grid()
    data = g.data.copy()
    r, c = g.world_to_cell(np.array(-2.5), np.array(0.0))  # 1.5 m outside the arena (map frame)
    data[int(r) - 5 : int(r) + 5, int(c) - 5 : int(c) + 5] = OCCUPIED
    m = map_measures(truth, OccupancyGrid(g.resolution_m, g.origin_x_m, g.origin_y_m, data))
    assert m.wall_precision < 0.9


def test_trajectory_measures() -> None:
    est = np.array([[0.0, 0.0], [1.0, 0.0]])
    true = np.array([[0.0, 0.0], [1.0, 2.0]])
    assert ate_rmse(est, true) == pytest.approx(np.sqrt(2.0))
    assert t_reach([0, 1, 2, 3], [0.1, 0.5, 0.96, 0.99]) == 2.0
    assert t_reach([0, 1], [0.1, 0.2]) is None
    t = np.arange(0.0, 60.0, 1.0)
    xy = np.zeros((60, 2))
    xy[30:, 0] = np.arange(30) * 0.5  # stands still 30 s, then drives
    longest, total = stuck_spans(t, xy)
    assert longest == pytest.approx(31.0)
    assert total == pytest.approx(31.0)
