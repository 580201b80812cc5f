"""`nbv` steering: the arc guard (remembered scans and the map beside the view) and the pursuit
chord that must not cut a corner."""

from __future__ import annotations

import math

import numpy as np

from mazebot.explore.nbv_guard import ArcGuard
from mazebot.explore.nbv_motion import clear_chord
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Observation, Odometry, Pose2D, Twist
from mazebot.sections import LaserConfig

R = 0.178


def _guard(wall: np.ndarray) -> ArcGuard:
    g = ArcGuard(LaserConfig(), 20.0, 4, R + 0.025, R, R + 0.005)
    g.memory.scans.add(0.0, wall)  # seen earlier, now beside the 60° view
    g.t_s = 1.0
    return g


def _free_grid() -> OccupancyGrid:
    return OccupancyGrid(0.05, -2.5, -2.5, np.zeros((100, 100), np.int8))


def _obs() -> Observation:
    return Observation(1.0, Odometry(1.0, Pose2D()), None, False, (False,) * 3, Pose2D())


def _wall(x0: float, x1: float, y: float) -> np.ndarray:
    xs = np.arange(x0, x1, 0.01)
    return np.column_stack([xs, np.full(len(xs), y)])


def test_an_arc_into_a_remembered_wall_beside_the_view_is_bent_away() -> None:
    g = _guard(_wall(-0.5, 1.0, 0.21))  # a wall on the left, 3 cm from the edge
    out = g.steer(_obs(), _free_grid(), np.zeros((0, 2)), Twist(0.1, 0.8), 0.5, 1.2, 0.3)
    assert out.linear_x == 0.1 and out.angular_z < 0.8
    # the arc it chose keeps the edge 2.5 cm off the wall
    assert g.nearest_m(Pose2D(), 0.05, out.angular_z / 0.1) >= R + 0.025
    # the same arc with nothing remembered is left alone
    free = _guard(np.zeros((0, 2)))
    out = free.steer(_obs(), _free_grid(), np.zeros((0, 2)), Twist(0.1, 0.8), 0.5, 1.2, 0.3)
    assert out == Twist(0.1, 0.8)


def test_blocked_every_way_it_turns_on_the_spot_towards_the_target() -> None:
    wall = np.column_stack([np.full(100, 0.21), np.linspace(-0.5, 0.5, 100)])  # just ahead
    g = _guard(wall)
    out = g.steer(_obs(), _free_grid(), np.zeros((0, 2)), Twist(0.1, 0.0), 0.5, 1.2, -0.2)
    assert out.linear_x == 0.0 and out.angular_z == -1.2


def test_an_occupied_map_cell_in_the_arc_counts_as_well() -> None:
    grid = _free_grid()
    grid.data[50:52, 53:60] = 100  # cells 0.15-0.5 m ahead, beside the centre line
    g = _guard(np.zeros((0, 2)))
    out = g.steer(_obs(), grid, np.zeros((0, 2)), Twist(0.1, 0.0), 0.5, 1.2, 0.1)
    assert out.linear_x == 0.0 or out.angular_z != 0.0
    # a remembered contact point does too
    hit = np.array([[0.22, 0.0]])
    out = g.steer(_obs(), _free_grid(), hit, Twist(0.1, 0.0), 0.5, 1.2, 0.1)
    assert out.linear_x == 0.0 and out.angular_z > 0


class _PointObstacle:
    """A plan stand-in: clearance to one point obstacle."""

    def __init__(self, x: float, y: float) -> None:
        self.x, self.y = x, y

    def obstacle_clearance_at(self, x_m: float, y_m: float) -> float:
        return math.hypot(x_m - self.x, y_m - self.y)


def test_the_pursuit_chord_does_not_cut_the_corner_round_a_wall_end() -> None:
    plan = _PointObstacle(0.2, 0.25)  # the wall end inside the route's corner
    route = [(0.05 * i, 0.0) for i in range(9)] + [(0.4, 0.05 * i) for i in range(1, 9)]
    pts = np.asarray(route)
    j = clear_chord(plan, 0.0, 0.0, pts, 0, len(pts) - 1, 0.3, 0.2)  # type: ignore[arg-type]
    assert 0 < j < len(pts) - 1  # not the far end: its chord passes 5 cm from the wall end
    tx, ty = pts[j]
    least = min(plan.obstacle_clearance_at(tx * s, ty * s) for s in np.linspace(0, 1, 50))
    route_least = min(plan.obstacle_clearance_at(x, y) for x, y in route[: j + 1])
    assert least >= route_least - 0.02 - 1e-9


class _Walls:
    """A plan stand-in: clearance to a set of wall points."""

    def __init__(self, pts: np.ndarray) -> None:
        self.pts = pts

    def obstacle_clearance_at(self, x_m: float, y_m: float) -> float:
        return float(np.min(np.hypot(self.pts[:, 0] - x_m, self.pts[:, 1] - y_m)))


def test_the_pursuit_chord_keeps_to_the_middle_of_a_gap_the_route_keeps_to() -> None:
    """Gap A (0.50 m) then gap B (0.40 m) on a straight route; the robot 6 cm beside it. A
    chord held only to the route's least clearance (gap B's) may cross gap A 4 cm off its
    middle; held to the route beside it, it may not."""
    xa, xb = np.arange(0.30, 0.46, 0.01), np.arange(0.70, 0.81, 0.01)
    walls = np.vstack([np.column_stack([x, np.full(len(x), y)])
                       for x, y in ((xa, 0.25), (xa, -0.25), (xb, 0.20), (xb, -0.20))])  # fmt: skip
    plan = _Walls(walls)
    pts = np.array([(0.05 * i, 0.0) for i in range(19)])
    j = clear_chord(plan, 0.0, 0.06, pts, 0, len(pts) - 1, 0.35, 0.19)  # type: ignore[arg-type]
    tx, ty = pts[j]
    for s in np.linspace(0.1, 1.0, 40):
        x, y = tx * s, 0.06 + (ty - 0.06) * s
        beside = plan.obstacle_clearance_at(round(x / 0.05) * 0.05, 0.0)
        assert plan.obstacle_clearance_at(x, y) >= min(beside, 0.35) - 0.02 - 1e-9
    assert j < 6  # it aims at the route before gap A, not across it


def test_a_gap_the_planner_chose_is_entered_down_to_its_clearance() -> None:
    """Wall ends 0.215 m either side of the way ahead (a 0.43 m gap): nearer than the guard's
    4 cm margin, so without the route it turns on the spot; told the route's clearance it
    drives in, and still not where the edge would touch."""
    ends = np.array([[0.03, 0.215], [0.03, -0.215]])
    g = ArcGuard(LaserConfig(), 20.0, 4, R + 0.04, R, R + 0.005)
    g.memory.scans.add(0.0, ends)
    g.t_s = 1.0
    obs, grid, none = _obs(), _free_grid(), np.zeros((0, 2))
    assert g.steer(obs, grid, none, Twist(0.1, 0.0), 0.5, 1.2, 0.0).linear_x == 0.0
    assert g.steer(obs, grid, none, Twist(0.1, 0.0), 0.5, 1.2, 0.0, 0.21) == Twist(0.1, 0.0)
    tight = np.array([[0.03, 0.18], [0.03, -0.18]])  # 0.36 m: the robot does not fit
    g.memory.scans.add(0.5, tight)
    assert g.steer(obs, grid, none, Twist(0.1, 0.0), 0.5, 1.2, 0.0, 0.21).linear_x == 0.0


def test_unknown_cells_no_beam_crossed_are_the_unseen_ones() -> None:
    from mazebot.seen_memory import SeenMemory

    grid = _free_grid()
    grid.data[45:55, 52:56] = -1  # unknown cells 0.1-0.3 m ahead
    g = _guard(np.zeros((0, 2)))
    assert len(g.unseen_near(grid, Pose2D(), Pose2D(), 0.4)) == 0  # no seen layer: none
    g.memory.seen = SeenMemory(30.0, 6.0, 0.05, 3.0, 1)
    unseen = g.unseen_near(grid, Pose2D(), Pose2D(), 0.4)
    assert len(unseen) == 40 and np.all(unseen[:, 0] > 0.1)
    # a beam crossed the lower half a moment ago (odometry frame = map frame here)
    g.memory.seen.seen_t[55:60, 62:66] = 0.5  # raster of 120 cells, origin -3 m
    left = g.unseen_near(grid, Pose2D(), Pose2D(), 0.4)
    assert len(left) == 20 and np.all(left[:, 1] > 0.0)


def _unseen_guard() -> ArcGuard:
    from mazebot.seen_memory import SeenMemory

    g = ArcGuard(LaserConfig(), 20.0, 4, R + 0.025, R, R + 0.005, 0.01)
    g.memory.seen = SeenMemory(30.0, 6.0, 0.05, 3.0, 1)  # nothing seen yet
    g.t_s = 1.0
    return g


def _unseen(g: ArcGuard, grid: OccupancyGrid) -> np.ndarray:
    return g.unseen_near(grid, Pose2D(), Pose2D(), 0.5, looked=True)


def test_no_arc_brings_the_centre_within_the_margin_of_never_seen_cells() -> None:
    grid = _free_grid()
    grid.data[54:61, 44:63] = -1  # unknown cells on the left, centres from y = 0.225 m
    g = _unseen_guard()
    need = R + 0.05 * math.sqrt(0.5) + 0.01  # the edge 1 cm off the cells' surface
    want = Twist(0.2, 0.8)  # the arc bends toward them: its centre would come to ≈ 0.205 m
    out = g.steer(_obs(), grid, np.zeros((0, 2)), want, 0.5, 2.0, 0.3)
    assert out.linear_x == 0.2 and out.angular_z < 0.8
    cells = _unseen(g, grid)
    assert g.unseen_nearest_m(cells, Pose2D(), 0.1, 0.8 / 0.2) < need
    assert g.unseen_nearest_m(cells, Pose2D(), 0.1, out.angular_z / 0.2) >= need
    # the same cells crossed by a beam a moment ago hide nothing: the arc is left alone
    g.memory.seen.seen_t[:] = 0.5
    assert g.steer(_obs(), grid, np.zeros((0, 2)), want, 0.5, 2.0, 0.3) == want
    # and without the unseen test (unseen_m 0) the map's unknown cells do not count
    off = ArcGuard(LaserConfig(), 20.0, 4, R + 0.025, R, R + 0.005)
    assert off.steer(_obs(), grid, np.zeros((0, 2)), want, 0.5, 2.0, 0.3) == want


def _scan_obs(yaw_rad: float) -> Observation:
    from mazebot.msgs import LaserScan

    la = LaserConfig()
    n = la.beams
    scan = LaserScan(
        1.0,
        la.angle_min_rad,
        la.angle_min_rad + (n - 1) * la.angle_increment_rad,
        la.angle_increment_rad,
        la.range_min_m,
        la.range_max_m,
        np.full(n, np.nan),
    )  # fmt: skip  (every beam too near: no return)
    pose = Pose2D(0.0, 0.0, yaw_rad)
    return Observation(1.0, Odometry(1.0, pose), scan, True, (False,) * 3, pose)


def test_refused_only_by_never_seen_cells_beside_the_view_it_turns_to_look() -> None:
    grid = _free_grid()
    grid.data[38:48, 52:62] = -1  # unknown ahead-right: nearest centres at -35° and -55°
    g = _unseen_guard()
    out = g.steer(_obs(), grid, np.zeros((0, 2)), Twist(0.2, -1.0), 0.5, 1.2, 0.3)
    assert out == Twist(0.0, -1.2)  # toward them, not toward the target on the left
    assert g.look_rad is not None and -math.pi / 2 < g.look_rad < 0.0  # a turn to face them
    # looked at, every beam too near (no return: a surface nearer than the minimum range):
    # still unseen, still refused, but no second look; the turn is toward the target
    g.observe(_scan_obs(-0.7), 1.0)
    assert len(_unseen(g, grid)) < len(grid.data[38:48, 52:62].ravel())  # the looked ones
    out = g.steer(_obs(), grid, np.zeros((0, 2)), Twist(0.2, -1.0), 0.5, 1.2, 0.3)
    assert out == Twist(0.0, 1.2) and g.look_rad is None
    # the same block straight ahead, inside the 60° view: no look needed, toward the target
    grid = _free_grid()
    grid.data[45:55, 54:60] = -1
    g = _unseen_guard()
    out = g.steer(_obs(), grid, np.zeros((0, 2)), Twist(0.2, 0.0), 0.5, 1.2, 0.3)
    assert out == Twist(0.0, 1.2) and g.look_rad is None


def test_the_scan_reaches_the_kernel_read_only_whatever_array_it_came_with(monkeypatch) -> None:
    """A writable ranges array would make numba compile the kernel again mid-run."""
    import mazebot.explore.nbv_guard as nbv_guard
    from mazebot.sim.laser import scan_from_config

    got: list[np.ndarray] = []
    kernel = nbv_guard.scan_points
    monkeypatch.setattr(
        nbv_guard, "scan_points", lambda r, *rest: got.append(r) or kernel(r, *rest)
    )
    la = LaserConfig()
    g = ArcGuard(la, 20.0, 4, R + 0.025, R, R + 0.005)
    for k, ranges in enumerate((np.full(la.beams, 1.5), np.full(la.beams, 1.5, np.float32))):
        scan = scan_from_config(la, 0.1 * k, ranges)
        obs = Observation(0.1 * k, Odometry(0.1 * k, Pose2D()), scan, True, (False,) * 3, Pose2D())
        g.observe(obs, 0.1 * k)
    assert len(got) == 2
    assert all(r.dtype == np.float64 and not r.flags.writeable for r in got)
