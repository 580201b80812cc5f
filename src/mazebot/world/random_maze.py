"""Seeded random contest mazes.

`random_world(seed)` draws a 4.87 × 4.87 m arena with 4–12 boxes (length 0.3–2.0 m, width
0.15–0.6 m, any yaw) and 0–5 cylinders (radius 0.1–0.3 m), and a random start pose. Guarantees:
- every footprint lies inside the arena; the start leaves the robot disc clear of everything;
- every cell of the configuration-space raster (0.02 m cells) where the robot disc plus a 0.05 m
  margin fits is 4-connected to the start's cell: no unreachable pockets;
- a gap between two obstacles, or an obstacle and a wall, is either closed (touching or
  overlapping; only boxes overlap boxes) or at least 2 × (robot radius + margin) wide, so the
  openings of the maze are corridors the robot fits through;
- the robot's radius is a parameter (default: the config tree's `robot.radius_m`), so a run
  with another robot gets mazes checked for that robot;
- all numbers are rounded to 3 decimals before the checks, so the world saved to a file is the
  world that was checked; the only randomness is `numpy.random.default_rng(seed)`, so a seed gives
  the same maze on every machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.msgs import Pose2D
from mazebot.world.cspace import (
    CELL_M,
    CLEARANCE_M,
    CSpaceRaster,
    clearance_for,
    clearance_raster,
    label_free,
    unreachable_free_cells,
    wall_clearance,
)
from mazebot.world.footprint import FOOTPRINT_TOL_M, arena_overflow_m, obstacle_bounds, start_fits
from mazebot.world.model import (
    ROBOT_RADIUS_M,
    Box,
    Cylinder,
    Obstacle,
    World,
    obstacle_distances,
    pose_from_deg,
)

ARENA_M = 4.87
BOX_COUNT = (4, 12)
CYLINDER_COUNT = (0, 5)
BOX_LENGTH_M = (0.3, 2.0)
BOX_WIDTH_M = (0.15, 0.6)
CYLINDER_RADIUS_M = (0.1, 0.3)
CORRIDOR_M = 2.0 * CLEARANCE_M  # narrowest gap left open (default robot; 2 × clearance_for(r))
TOUCH_M = 0.002  # gaps up to this count as touching (rounding to 1 mm)
MIN_FREE_FRACTION = 0.3  # share of the arena's cells where the robot must still fit
START_CLEARANCE_M = 0.30  # room to turn at the start
_WINDOW_M = 0.6  # raster updates are exact within this distance of a new obstacle
_ATTEMPTS = 40
_MAZES = 50
_CANDIDATES = 3
_WALL_ATTACHED_P = 0.35


@dataclass(frozen=True, slots=True)
class _Spec:
    kind: str  # "box" | "cylinder"
    half_a_m: float  # box: half length; cylinder: radius
    half_b_m: float  # box: half width; cylinder: radius


def random_world(seed: int, name: str | None = None, *, radius_m: float = ROBOT_RADIUS_M) -> World:
    """A contest maze drawn from `numpy.random.default_rng(seed)` for a robot disc of
    `radius_m`; see the module guarantees."""
    rng = np.random.default_rng(seed)
    label = name if name is not None else f"random-{seed}"
    for _ in range(_MAZES):
        world = _try_maze(rng, label, radius_m)
        if world is not None:
            return world
    raise RuntimeError(
        f"random_world({seed}): no valid maze after {_MAZES} draws"
    )  # pragma: no cover


def _r3(v: float) -> float:
    return round(float(v), 3)


def _draw_specs(rng: np.random.Generator) -> list[_Spec]:
    n_box = int(rng.integers(BOX_COUNT[0], BOX_COUNT[1] + 1))
    n_cyl = int(rng.integers(CYLINDER_COUNT[0], CYLINDER_COUNT[1] + 1))
    specs = []
    for _ in range(n_box):
        half_l = _r3(rng.uniform(*BOX_LENGTH_M) / 2)
        # thin boards are the common maze wall: skew widths towards the low end
        half_w = _r3(
            (BOX_WIDTH_M[0] + (BOX_WIDTH_M[1] - BOX_WIDTH_M[0]) * rng.uniform() ** 1.5) / 2
        )
        specs.append(_Spec("box", half_l, half_w))
    for _ in range(n_cyl):
        r = _r3(rng.uniform(*CYLINDER_RADIUS_M))
        specs.append(_Spec("cylinder", r, r))
    # largest first: they are the hardest to fit
    specs.sort(key=lambda s: -(s.half_a_m * s.half_b_m))
    return specs


def _try_maze(rng: np.random.Generator, name: str, radius_m: float) -> World | None:
    clearance_m = clearance_for(radius_m)
    raster = wall_clearance(ARENA_M, ARENA_M, CELL_M)
    min_free = MIN_FREE_FRACTION * raster.clearance_m.size
    placed: list[Obstacle] = []
    for spec in _draw_specs(rng):
        for _ in range(_ATTEMPTS):
            ob = _propose(rng, spec, raster)
            if ob is None or not _gaps_ok(ob, placed, 2.0 * clearance_m):
                continue
            updated = _add(raster, ob)
            free = updated.free(clearance_m)
            if free.sum() < min_free or label_free(free)[1] != 1:
                continue
            raster = updated
            placed.append(ob)
            break
    if sum(isinstance(o, Box) for o in placed) < BOX_COUNT[0]:
        return None
    start = _pick_start(rng, raster, None, max(START_CLEARANCE_M, clearance_m))
    if start is None:
        return None
    world = World(ARENA_M, ARENA_M, tuple(placed), start, name)
    if not start_fits(world, start, radius_m):
        return None
    if unreachable_free_cells(world, start, radius_m=radius_m) != 0:
        return None
    return world


def _nudge_inside(ob: Obstacle) -> Obstacle | None:
    """Shift by whole millimetres until the footprint is inside (rounding may poke out 0.5 mm)."""
    for _ in range(3):
        if arena_overflow_m(ob, ARENA_M, ARENA_M) <= FOOTPRINT_TOL_M:
            return ob
        x, y = ob.x_m, ob.y_m
        bounds = obstacle_bounds(ob)
        dx = 0.001 if bounds[0] < 0 else (-0.001 if bounds[2] > ARENA_M else 0.0)
        dy = 0.001 if bounds[1] < 0 else (-0.001 if bounds[3] > ARENA_M else 0.0)
        x, y = _r3(x + dx), _r3(y + dy)
        ob = (
            Box(x, y, ob.length_m, ob.width_m, ob.yaw_deg)
            if isinstance(ob, Box)
            else Cylinder(x, y, ob.radius_m)
        )
    return ob if arena_overflow_m(ob, ARENA_M, ARENA_M) <= FOOTPRINT_TOL_M else None


def _half_extent(spec: _Spec, yaw_deg: float) -> tuple[float, float]:
    """Half extents along x and y of a box footprint at a yaw."""
    c, s = abs(math.cos(math.radians(yaw_deg))), abs(math.sin(math.radians(yaw_deg)))
    return spec.half_a_m * c + spec.half_b_m * s, spec.half_a_m * s + spec.half_b_m * c


def _spread_centre(
    rng: np.random.Generator, raster: CSpaceRaster, ex: float, ey: float
) -> tuple[float, float] | None:
    """The best of a few uniform centres: the one farthest from what is already there."""
    if 2 * ex >= ARENA_M or 2 * ey >= ARENA_M:
        return None
    best, best_d = None, -math.inf
    for _ in range(_CANDIDATES):
        x, y = rng.uniform(ex, ARENA_M - ex), rng.uniform(ey, ARENA_M - ey)
        d = float(raster.clearance_m[raster.cell_of(x, y)])
        if d > best_d:
            best, best_d = (x, y), d
    return best


def _propose(rng: np.random.Generator, spec: _Spec, raster: CSpaceRaster) -> Obstacle | None:
    if spec.kind == "cylinder":
        r = spec.half_a_m
        if rng.uniform() < 0.2:  # standing against a wall
            side = int(rng.integers(4))
            along = rng.uniform(r, ARENA_M - r)
            x, y = [(r, along), (ARENA_M - r, along), (along, r), (along, ARENA_M - r)][side]
        else:
            centre = _spread_centre(rng, raster, r, r)
            if centre is None:
                return None
            x, y = centre
        return _nudge_inside(Cylinder(_r3(x), _r3(y), r))
    hl, hw = spec.half_a_m, spec.half_b_m
    if rng.uniform() < _WALL_ATTACHED_P:
        side = int(rng.integers(4))  # 0 left, 1 right, 2 bottom, 3 top
        perpendicular = rng.uniform() < 0.65
        normal_half, along_half = (hl, hw) if perpendicular else (hw, hl)
        if rng.uniform() < 0.15:  # into a corner
            along = along_half if rng.uniform() < 0.5 else ARENA_M - along_half
        else:
            along = rng.uniform(along_half, ARENA_M - along_half)
        vertical_wall = side < 2
        yaw = (
            (0.0 if perpendicular else 90.0) if vertical_wall else (90.0 if perpendicular else 0.0)
        )
        offset = normal_half if side in (0, 2) else ARENA_M - normal_half
        x, y = (offset, along) if vertical_wall else (along, offset)
    else:
        u = rng.uniform()
        if u < 0.45:
            yaw = 0.0 if rng.uniform() < 0.5 else 90.0
        elif u < 0.6:
            yaw = 45.0 if rng.uniform() < 0.5 else 135.0
        else:
            yaw = round(float(rng.uniform(0.0, 180.0)), 1)
        ex, ey = _half_extent(spec, yaw)
        centre = _spread_centre(rng, raster, ex, ey)
        if centre is None:
            return None
        x, y = centre
    return _nudge_inside(Box(_r3(x), _r3(y), 2 * hl, 2 * hw, yaw))


def _boundary_points(ob: Obstacle, step_m: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """Points along the footprint's outline, at most `step_m` apart."""
    if isinstance(ob, Cylinder):
        n = max(16, math.ceil(2 * math.pi * ob.radius_m / step_m))
        t = np.arange(n) * (2 * math.pi / n)
        return ob.x_m + ob.radius_m * np.cos(t), ob.y_m + ob.radius_m * np.sin(t)
    corners = ob.corners()
    xs, ys = [], []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        n = max(2, math.ceil(float(np.hypot(*(b - a))) / step_m))
        t = np.arange(n) / n
        xs.append(a[0] + (b[0] - a[0]) * t)
        ys.append(a[1] + (b[1] - a[1]) * t)
    return np.concatenate(xs), np.concatenate(ys)


def _gaps_ok(ob: Obstacle, placed: list[Obstacle], corridor_m: float) -> bool:
    """Every gap to a wall or an obstacle is either closed or a robot-wide corridor.

    Only boxes may overlap boxes (compound walls), and never swallow each other's centres.
    """
    px, py = _boundary_points(ob)
    walls = (px, ARENA_M - px, py, ARENA_M - py)
    for d in walls:
        g = float(d.min())
        if TOUCH_M < g < corridor_m:
            return False
    if not placed:
        return True
    gaps = obstacle_distances(World(ARENA_M, ARENA_M, tuple(placed)), px, py).min(axis=1)
    centre = obstacle_distances(
        World(ARENA_M, ARENA_M, tuple(placed)), np.array([ob.x_m]), np.array([ob.y_m])
    )[:, 0]
    for other, g, dc in zip(placed, gaps, centre, strict=True):
        if TOUCH_M < g < corridor_m:
            return False
        if g <= TOUCH_M:
            if not (isinstance(ob, Box) and isinstance(other, Box)) and g < -TOUCH_M:
                return False
            if dc <= 0.0 or _centre_inside(other, ob):
                return False
    return True


def _centre_inside(container: Obstacle, ob: Obstacle) -> bool:
    d = obstacle_distances(
        World(ARENA_M, ARENA_M, (ob,)), np.array([container.x_m]), np.array([container.y_m])
    )
    return bool(d[0, 0] <= 0.0)


def _add(raster: CSpaceRaster, ob: Obstacle) -> CSpaceRaster:
    """The raster with one more obstacle, recomputed within `_WINDOW_M` of it.

    Cells farther away keep their old value: it is exact wherever it is below `_WINDOW_M`, so every
    threshold below that (all the generator uses) gives the same mask as a full recomputation.
    """
    x0, y0, x1, y1 = obstacle_bounds(ob)
    cols = (raster.xs_m >= x0 - _WINDOW_M) & (raster.xs_m <= x1 + _WINDOW_M)
    rows = (raster.ys_m >= y0 - _WINDOW_M) & (raster.ys_m <= y1 + _WINDOW_M)
    gx, gy = np.meshgrid(raster.xs_m[cols], raster.ys_m[rows])
    d_new = obstacle_distances(World(ARENA_M, ARENA_M, (ob,)), gx, gy)[0]
    clearance = raster.clearance_m.copy()
    idx = np.ix_(rows, cols)
    clearance[idx] = np.minimum(clearance[idx], d_new)
    return CSpaceRaster(raster.cell_m, raster.xs_m, raster.ys_m, clearance)


def random_start(
    world: World, rng: np.random.Generator, radius_m: float = ROBOT_RADIUS_M
) -> Pose2D | None:
    """A random collision-free start for any world, in its largest free region; None if no room.

    Drawn like the generator's starts: a cell with `START_CLEARANCE_M` of room (or, when a world
    has none, the robot disc plus margin), a jitter within the cell, a random heading.
    """
    raster = clearance_raster(world)
    for clearance in (max(START_CLEARANCE_M, clearance_for(radius_m)), clearance_for(radius_m)):
        labels, n = label_free(raster.free(clearance))
        if n == 0:
            continue
        sizes = np.bincount(labels.ravel())[1:]
        region = labels == int(np.argmax(sizes)) + 1
        start = _pick_start(rng, raster, region, clearance)
        if start is not None and start_fits(world, start, radius_m):
            return start
    return None


def _pick_start(
    rng: np.random.Generator,
    raster: CSpaceRaster,
    region: np.ndarray | None = None,
    clearance_m: float = START_CLEARANCE_M,
) -> Pose2D | None:
    """A start in a cell with `clearance_m` of room (within `region` when given)."""
    ok = raster.clearance_m >= clearance_m
    if region is not None:
        ok &= region
    rows, cols = np.nonzero(ok)
    if len(rows) == 0:
        return None
    for _ in range(10):
        i = int(rng.integers(len(rows)))
        half = raster.cell_m / 2
        x = _r3(raster.xs_m[cols[i]] + rng.uniform(-half, half))
        y = _r3(raster.ys_m[rows[i]] + rng.uniform(-half, half))
        yaw_deg = round(float(rng.uniform(-180.0, 180.0)), 1)
        if ok[raster.cell_of(x, y)]:
            return pose_from_deg(x, y, yaw_deg)
    return None
