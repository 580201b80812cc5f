"""`nbv`'s memory of places that refused it twice (`mazebot.explore.nbv_refusals`)."""

from __future__ import annotations

import numpy as np

from mazebot.explore.config import NbvConfig
from mazebot.explore.nbv_refusals import RefusalLedger
from mazebot.mapping.grid import OCCUPIED, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D

CENTRE = (False, True, False)


def _ledger() -> RefusalLedger:
    c = NbvConfig()
    return RefusalLedger(0.178, c.refusal_same_m, c.refusal_apart_s, c.refusal_hold_s,
                         c.refusal_window_m, c.refusal_changed_cells)  # fmt: skip


def _grid() -> OccupancyGrid:
    return OccupancyGrid(0.05, -2.5, -2.5, np.zeros((100, 100), np.int8))


def test_a_press_where_an_earlier_attempt_was_pressed_is_held() -> None:
    led, g = _ledger(), _grid()
    assert not led.press(Pose2D(0.0, 0.0, 0.0), CENTRE, g, 10.0)
    assert led.points(g, 11.0) == ()  # one press: the contacts alone plan round it
    # the same attempt pressing again (within apart_s) is not a second attempt
    assert not led.press(Pose2D(0.01, 0.0, 0.0), CENTRE, g, 12.0)
    # a press elsewhere is not a repeat either
    assert not led.press(Pose2D(1.0, 0.0, 0.0), CENTRE, g, 70.0)
    assert led.press(Pose2D(0.05, 0.0, 0.0), CENTRE, g, 70.5)
    pts = np.array(led.points(g, 71.0))
    assert len(pts) == 3 and np.all(pts[:, 0] > 0.2)  # ahead of the centre bumper
    # still held long after the contacts' own memory (60 s), while the map there is unchanged
    assert len(led.points(g, 250.0)) == 3
    assert led.points(g, 70.5 + led.hold_s + 1.0) == ()


def test_held_points_go_when_the_map_round_them_changes() -> None:
    led, g = _ledger(), _grid()
    led.press(Pose2D(), CENTRE, g, 0.0)
    led.press(Pose2D(), CENTRE, g, 60.0)
    assert len(led) == 1
    g.data[50, 52] = OCCUPIED  # one cell: drift noise, still held
    assert len(led.points(g, 61.0)) == 3
    g.data[45:48, 45:50] = UNKNOWN  # the map there was rebuilt
    assert led.points(g, 62.0) == () and len(led) == 0
    led.press(Pose2D(), CENTRE, g, 63.0)
    led.reset()
    assert len(led) == 0 and not led.press(Pose2D(), CENTRE, g, 200.0)
