"""A strategy's view of the bump layer (`mazebot.explore.bumps`): its own max age, max points
and forgetting over the one layer, in the map frame; its own layer outside a Brain."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.contacts import ContactLayer
from mazebot.explore.bumps import BumpView
from mazebot.msgs import Observation, Odometry, Pose2D

R = 0.178
PRESS = (False, True, False)


class _Memory:  # the one attribute of `ObstacleMemory` a view reads
    def __init__(self) -> None:
        self.contacts = ContactLayer(R)


def _obs(t: float, bumpers=(False, False, False), odom=Pose2D(), pose=Pose2D()) -> Observation:  # type: ignore[no-untyped-def]
    return Observation(t, Odometry(t, odom), None, False, bumpers, pose)


def test_two_views_of_one_layer_answer_with_their_own_age_and_count() -> None:
    mem = _Memory()
    short, few = BumpView(R, max_age_s=10.0), BumpView(R, max_points=3)
    for v in (short, few):
        v.use_memory(mem)  # type: ignore[arg-type]
        v.observe(_obs(0.0), 0.0)  # the strategy's first step
    mem.contacts.add(Pose2D(), PRESS, 0.0, Pose2D(1.0, 0.0, 0.0))
    mem.contacts.add(Pose2D(), PRESS, 8.0, Pose2D(2.0, 0.0, 0.0))
    for v in (short, few):
        v.observe(_obs(12.0), 12.0)
    assert len(short) == 3 and np.all(short.array()[:, 0] > 2.0)  # the newer, from the map frame
    assert len(few) == 3 and np.all(few.array()[:, 0] > 2.0)  # the newest three
    assert len(mem.contacts) == 6  # one layer, queried twice


def test_forget_and_reset_drop_only_what_came_before_for_this_view() -> None:
    mem = _Memory()
    view, other = BumpView(R), BumpView(R)
    view.use_memory(mem)  # type: ignore[arg-type]
    other.use_memory(mem)  # type: ignore[arg-type]
    mem.contacts.add(Pose2D(), PRESS, 1.0)
    view.observe(_obs(1.0), 1.0)
    other.observe(_obs(1.0), 1.0)
    view.forget(1.0)  # this tick's too
    assert len(view) == 0 and len(other) == 3
    view.reset()  # the Brain restarted the strategy: the contacts felt before are gone...
    mem.contacts.add(Pose2D(), PRESS, 2.0)
    view.observe(_obs(2.0), 2.0)
    assert len(view) == 3  # ...those of the tick it restarts on are its own
    assert len(mem.contacts) == 6  # the layer (and the governor) forgot nothing


def test_outside_a_brain_the_view_folds_the_bumpers_itself() -> None:
    view = BumpView(R, max_age_s=5.0)
    view.observe(_obs(0.0, PRESS, Pose2D(), Pose2D(1.0, 1.0, math.pi)), 0.0)
    assert view.array()[1] == pytest.approx([1.0 - R - 0.02, 1.0])  # map frame
    view.observe(_obs(6.0), 6.0)
    assert len(view) == 0  # older than its max age
    assert np.all(view.array().shape == (0, 2))


def test_a_press_only_shown_counts_for_its_own_shorter_age() -> None:
    """The governor's `blocked` rule shows a press where nothing was touched: `nbv` plans round
    it for `blocked_memory_s` (15 s), a real contact for `contact_memory_s` (60 s). Held 60 s,
    a refusal at a spiral's gap kept the way in shut while the robot drove across the maze
    and back (spiral 29, held out: coverage 0.53 for 107 s). Even after retention drops the
    governor's copy of a real press, the point still counts as touched."""
    mem = _Memory()
    view = BumpView(R, max_age_s=60.0, shown_max_age_s=15.0)
    view.use_memory(mem)  # type: ignore[arg-type]
    view.observe(_obs(0.0), 0.0)
    mem.contacts.add(Pose2D(), (False,) * 3, 1.0, Pose2D(1.0, 0.0, 0.0), shown=PRESS)  # blocked
    mem.contacts.add(Pose2D(), PRESS, 2.0, Pose2D(2.0, 0.0, 0.0))  # a real press
    assert list(mem.contacts.touched()) == [False] * 3 + [True] * 3
    view.observe(_obs(10.0), 10.0)
    assert len(view) == 6
    view.observe(_obs(20.0), 20.0)
    assert len(view) == 3 and np.all(view.array()[:, 0] > 1.5)  # only the real one is left
    same = BumpView(R, max_age_s=60.0)  # no shorter age: as before, both
    same.use_memory(mem)  # type: ignore[arg-type]
    same.observe(_obs(0.0), 0.0)
    same.observe(_obs(20.0), 20.0)
    assert len(same) == 6
