"""The obstacle memory (`mazebot.obstacle_memory`): its layers in their frames, the seen-free
memory, the governor's and a strategy's queries."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.contacts import CONTACT_OUT_M
from mazebot.mapping.grid import FREE, UNKNOWN, OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.obstacle_memory import GridQuery, Motion, ObstacleMemory, ScanGeometry
from mazebot.seen_memory import SeenMemory
from mazebot.sim.laser import scan_from_config

R = 0.178


def _map(value: int) -> OccupancyGrid:
    """A 6 m grid of one value, centred on the origin, 5 cm cells."""
    return OccupancyGrid(0.05, -3.0, -3.0, np.full((120, 120), value, dtype=np.int8))


STILL = Motion(0.0, 0.0, 0.0, 0.0, 0.0, 1)


def test_the_memory_remembers_scans_and_contacts_in_its_own_frame() -> None:
    cfg = MazebotConfig()
    la = cfg.laser
    g = ScanGeometry(la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
                     la.mount_x_m, True)  # fmt: skip
    mem = ObstacleMemory(R, g, scan_horizon_s=30.0, scan_stride=4)
    scan = scan_from_config(la, 0.0, np.full(la.beams, 1.0))
    mem.observe(Pose2D(), scan, True, (False, False, False), 0.0)
    free = _map(FREE)
    q = GridQuery(1.0, R, True)
    d = mem.nearest_obstacle_along(STILL, STILL, free, q, 0.0)
    assert d.scan_m == pytest.approx(1.0 - 0.087, abs=0.01) and d.memory_m == pytest.approx(
        d.scan_m, abs=0.01
    )
    # turned away, no scan now: the memory still holds the wall ahead of where it was
    mem.observe(Pose2D(0.0, 0.0, math.pi), None, False, (False, True, False), 1.0)
    d = mem.nearest_obstacle_along(STILL, STILL, free, q, 1.0)
    assert math.isinf(d.scan_m) and d.memory_m == pytest.approx(0.913, abs=0.01)
    assert d.contacts_m == pytest.approx(R + CONTACT_OUT_M)
    assert mem.clearance_m(Pose2D(), Pose2D(), free, q, 1.0) == pytest.approx(R + CONTACT_OUT_M)
    mem.reset()
    assert math.isinf(mem.nearest_obstacle_along(STILL, STILL, free, q, 1.0).nearest_m)


def test_unknown_cells_a_beam_crossed_or_the_robot_covered_do_not_count() -> None:
    cfg = MazebotConfig()
    la = cfg.laser
    g = ScanGeometry(la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
                     la.mount_x_m, True)  # fmt: skip
    seen = SeenMemory(30.0, 8.0, 0.05, 3.0, 4)
    mem = ObstacleMemory(R, g, 30.0, 4, seen)
    unknown = _map(UNKNOWN)
    q = GridQuery(0.8, R, True)
    ahead = Motion(0.0, 0.0, 0.0, 0.3, 0.0, 4)
    before = mem.nearest_obstacle_along(ahead, ahead, unknown, q, 0.0).map_unknown_m
    # a scan with returns 2 m ahead: the view ahead is crossed, the flanks are not
    scan = scan_from_config(la, 0.0, np.full(la.beams, 2.0))
    mem.observe(Pose2D(), scan, True, (False, False, False), 0.0)
    assert seen.seen(1.0, 0.0, 0.0) and not seen.seen(0.0, 0.5, 0.0)
    assert seen.seen(0.05, 0.05, 0.0)  # under the robot's disc
    after = mem.nearest_obstacle_along(ahead, ahead, unknown, q, 0.0).map_unknown_m
    assert before < R + 0.05 and R - 0.05 < after < R + 0.05  # the flanks still count...
    # ...but in a corridor seen end to end, nothing unknown is left on the way
    data = _map(UNKNOWN).data.copy()
    rows_y = -3.0 + (np.arange(data.shape[0]) + 0.5) * 0.05
    data[np.abs(rows_y) > 0.6, :] = 100  # the corridor's walls
    corridor = OccupancyGrid(0.05, -3.0, -3.0, data)
    for k in range(8):  # drove 0.8 m along it, looking ahead
        mem.observe(Pose2D(-0.8 + 0.1 * k, 0.0, 0.0), scan, True, (False, False, False), 0.1 * k)
    d = mem.nearest_obstacle_along(ahead, ahead, corridor, q, 0.8)
    assert d.map_unknown_m > 0.35 and d.map_occupied_m > 0.45
    # forgotten after the horizon
    assert not seen.seen(1.0, 0.0, 40.0)
    seen.clear()
    assert not seen.seen(1.0, 0.0, 0.8)


def test_too_close_beams_count_for_the_governor_but_are_no_return_for_a_strategy() -> None:
    """`nan_is_near` beams are kept apart: `nearest_obstacle_along` (the governor) counts them
    at range_min, `returns_nearest_along` (a strategy's query) counts measured returns only,
    within the max age asked for (at most the horizon)."""
    la = MazebotConfig().laser
    g = ScanGeometry(la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
                     la.mount_x_m, True)  # fmt: skip
    mem = ObstacleMemory(R, g, scan_horizon_s=30.0, scan_stride=1)
    r = np.full(la.beams, 1.0)
    r[: la.beams // 2] = np.nan  # the right half too close to measure
    mem.observe(Pose2D(), scan_from_config(la, 0.0, r), True, (False,) * 3, 0.0)
    free = _map(FREE)
    q = GridQuery(1.0, R, True)
    assert mem.nearest_obstacle_along(STILL, STILL, free, q, 0.0).memory_m < 0.45
    assert mem.returns_nearest_along(STILL, 0.0, 30.0, 1.5) == pytest.approx(0.913, abs=0.01)
    assert mem.returns_nearest_along(STILL, 25.0, 30.0, 1.5) == pytest.approx(0.913, abs=0.01)
    assert math.isinf(mem.returns_nearest_along(STILL, 25.0, 20.0, 1.5))  # older than asked
    assert math.isinf(mem.returns_nearest_along(STILL, 31.0, 60.0, 1.5))  # past the horizon
    mem.observe(Pose2D(), None, False, (False, True, False), 5.0)
    assert mem.contacts_nearest_along(STILL, 6.0, 2.0) == pytest.approx(R + CONTACT_OUT_M)
    assert math.isinf(mem.contacts_nearest_along(STILL, 8.0, 2.0))


def test_a_ghost_the_next_scan_sees_through_is_forgotten_a_wall_is_not() -> None:
    cfg = MazebotConfig()
    la, sc = cfg.laser, cfg.safety
    g = ScanGeometry(la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
                     la.mount_x_m, True)  # fmt: skip
    free, q = _map(FREE), GridQuery(3.0, R, True)
    ghost = np.full(la.beams, 2.5)
    ghost[300:340] = 0.8  # a leg 0.8 m ahead of the laser, walls 2.5 m off
    after = np.full(la.beams, 2.5)  # gone: the beams pass where it stood
    for margin, kept in ((sc.memory_clear_margin_m, False), (None, True)):
        mem = ObstacleMemory(R, g, 30.0, 4, clear_margin_m=margin)
        mem.observe(Pose2D(), scan_from_config(la, 0.0, ghost), True, (False,) * 3, 0.0)
        mem.observe(Pose2D(), scan_from_config(la, 0.1, after), True, (False,) * 3, 0.1)
        d = mem.nearest_obstacle_along(STILL, STILL, free, q, 0.1).memory_m
        assert d == pytest.approx(0.8 - 0.087, abs=0.02) if kept else d > 2.3
        assert mem.cleared == (0 if kept else 10)  # every 4th of the 40 beams
    # a wall keeps being seen: its returns are never forgotten
    mem = ObstacleMemory(R, g, 30.0, 4, clear_margin_m=sc.memory_clear_margin_m)
    for k in range(5):
        mem.observe(Pose2D(), scan_from_config(la, 0.1 * k, ghost), True, (False,) * 3, 0.1 * k)
    mem.observe(Pose2D(0.0, 0.0, math.pi), None, False, (False,) * 3, 1.0)  # turned away
    d = mem.nearest_obstacle_along(STILL, STILL, free, q, 1.0).memory_m
    assert d == pytest.approx(0.8 - 0.087, abs=0.02) and mem.cleared == 0


def test_the_kernels_get_one_array_type_whatever_array_the_scan_came_with(monkeypatch) -> None:
    """Numba compiles a second machine-code version for a writable (or float32, or strided)
    ranges array: a scan of the other kind must not reach the kernels as it came."""
    import mazebot.obstacle_memory as om
    import mazebot.scan_memory as sm
    import mazebot.seen_memory as sem

    got: list[np.ndarray] = []

    def spy(kernel, index):  # records the ranges argument, then calls the real kernel
        def call(*args):
            got.append(args[index])
            return kernel(*args)

        return call

    monkeypatch.setattr(om, "scan_points", spy(om.scan_points, 0))
    monkeypatch.setattr(sm, "_clear_through", spy(sm._clear_through, 9))
    monkeypatch.setattr(sem, "_mark", spy(sem._mark, 9))
    cfg = MazebotConfig()
    la = cfg.laser
    g = ScanGeometry(la.angle_min_rad, la.angle_increment_rad, la.range_min_m, la.range_max_m,
                     la.mount_x_m, True)  # fmt: skip
    seen = SeenMemory(30.0, 8.0, 0.05, 3.0, 4)
    mem = ObstacleMemory(R, g, 30.0, 4, seen=seen, clear_margin_m=0.1)
    writable = np.full(la.beams, 1.5)
    frozen = writable.copy()
    frozen.flags.writeable = False
    strided = np.full(2 * la.beams, 1.5)[::2]
    for k, ranges in enumerate((writable, frozen, writable.astype(np.float32), strided)):
        mem.observe(Pose2D(), scan_from_config(la, 0.1 * k, ranges), True, (False,) * 3, 0.1 * k)
    assert len(got) == 12  # three kernels, four scans
    for r in got:
        assert r.dtype == np.float64 and r.flags.c_contiguous and not r.flags.writeable
    assert writable.flags.writeable  # the scan's own array is left as it was
