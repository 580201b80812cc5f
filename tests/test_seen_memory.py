"""The seen layer: cells a beam crossed, cells under the robot, forgetting, the raster's edge."""

from __future__ import annotations

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.msgs import Pose2D
from mazebot.seen_memory import SeenMemory
from mazebot.sim.laser import scan_from_config

LA = MazebotConfig().laser


def test_a_beam_marks_the_cells_it_crossed_up_to_one_short_of_its_return() -> None:
    seen = SeenMemory(30.0, 8.0, 0.05, 3.0, 1)
    seen.mark(0.0, Pose2D(), scan_from_config(LA, 0.0, np.full(LA.beams, 1.0)))
    assert seen.seen(0.5, 0.0, 0.0) and seen.seen(0.9, 0.0, 0.0)
    assert not seen.seen(1.0, 0.0, 0.0)  # the return's own cell: the wall is there
    assert not seen.seen(0.5, 0.6, 0.0)  # outside the 60° view
    assert not seen.seen(-0.3, 0.0, 0.0)  # behind
    assert not seen.seen(0.5, 0.0, 31.0)  # forgotten after the horizon


def test_no_return_marks_nothing_and_the_reach_bounds_a_long_beam() -> None:
    seen = SeenMemory(30.0, 8.0, 0.05, 2.0, 1)
    seen.mark(0.0, Pose2D(), scan_from_config(LA, 0.0, np.full(LA.beams, np.nan)))
    assert not seen.seen(0.5, 0.0, 0.0)
    seen.mark(0.0, Pose2D(), scan_from_config(LA, 0.0, np.full(LA.beams, 3.5)))
    assert seen.seen(1.9, 0.0, 0.0) and not seen.seen(2.5, 0.0, 0.0)


def test_the_robots_disc_marks_the_cells_wholly_under_it() -> None:
    seen = SeenMemory(30.0, 8.0, 0.05, 3.0, 1)
    seen.mark_footprint(0.0, 1.0, 1.0, 0.178)
    assert seen.seen(1.0, 1.0, 0.0) and seen.seen(1.1, 1.0, 0.0)
    assert not seen.seen(1.17, 1.0, 0.0)  # a cell the disc covers only in part


def test_off_the_raster_nothing_was_seen() -> None:
    seen = SeenMemory(30.0, 2.0, 0.05, 3.0, 1)
    seen.mark(0.0, Pose2D(), scan_from_config(LA, 0.0, np.full(LA.beams, 3.0)))
    assert seen.seen(0.9, 0.0, 0.0) and not seen.seen(1.5, 0.0, 0.0)
    seen.mark_footprint(0.0, 5.0, 5.0, 0.178)  # wholly off: no error, nothing marked
    assert not seen.seen(5.0, 5.0, 0.0)
