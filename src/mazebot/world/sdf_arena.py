"""From floor footprints of a Gazebo world to a `World`: find the walls, the arena, the obstacles.

Pure geometry, no I/O. Rules:
- wall candidates are static boxes at least `WALL_MIN_LENGTH_M` long and `WALL_MIN_ASPECT` times
  longer than wide; the arena's orientation is the longest candidate's yaw (mod 90°);
- on each side of the candidates' outer bounding box, the walls are the candidates parallel to that
  side whose outer face lies within `WALL_EDGE_TOL_M` of it; the longest such wall's inner face is
  the arena's edge; walls on a side must cover at least half of the side, or the file is rejected;
- every footprint is clipped to the arena: what lies in the walls or outside (less than
  `THIN_M` deep inside) is dropped (the walls themselves, models beyond the walls); what pokes
  out of the arena is trimmed, boxes along their length or width, cylinders by radius, so every
  obstacle lies inside [0, width] × [0, height];
- numbers are rounded (0.1 mm, 0.001°) before the final checks;
- `build_world` also returns one note per change a user should know of: a model left out beyond
  the walls, a model trimmed at a wall, an obstacle lower than `LOW_M` kept at full height, gaps
  in the walls closed, a robot start dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from mazebot.errors import WorldError
from mazebot.msgs import Pose2D
from mazebot.world.footprint import inside_arena, start_fits
from mazebot.world.model import (
    MAX_ARENA_M,
    ROBOT_RADIUS_M,
    Box,
    Cylinder,
    Obstacle,
    World,
    pose_from_deg,
)

WALL_MIN_LENGTH_M = 1.0
WALL_MIN_ASPECT = 4.0
WALL_EDGE_TOL_M = 0.1
AXIS_TOL_RAD = math.radians(2.0)
THIN_M = 0.01
LOW_M = 0.3  # obstacles lower than this are noted: the maze treats them as full height
_MARGINS_M = (2e-4, 1e-3, 5e-3)


@dataclass(frozen=True, slots=True)
class Footprint:
    """A shape's outline on the floor in the Gazebo world frame.

    kind "box": `size_a_m` length along `yaw_rad`, `size_b_m` width; kind "cylinder": both sizes
    are the radius. `z_min_m`/`z_max_m` are the shape's vertical extent.
    """

    kind: str
    x_m: float
    y_m: float
    size_a_m: float
    size_b_m: float
    yaw_rad: float
    z_min_m: float
    z_max_m: float
    model: str = ""  # "model 'name'": where it came from, for the notes


def _polygon(fp: Footprint) -> list[tuple[float, float]]:
    if fp.kind == "cylinder":
        n = 32
        return [
            (
                fp.x_m + fp.size_a_m * math.cos(2 * math.pi * k / n),
                fp.y_m + fp.size_a_m * math.sin(2 * math.pi * k / n),
            )
            for k in range(n)
        ]
    c, s = math.cos(fp.yaw_rad), math.sin(fp.yaw_rad)
    hl, hw = fp.size_a_m / 2, fp.size_b_m / 2
    return [
        (fp.x_m + c * a - s * b, fp.y_m + s * a + c * b)
        for a, b in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))
    ]


def _bounds(poly: list[tuple[float, float]]) -> tuple[float, float, float, float]:
    xs, ys = [p[0] for p in poly], [p[1] for p in poly]
    return min(xs), min(ys), max(xs), max(ys)


def _clip(poly: list[tuple[float, float]], w: float, h: float) -> list[tuple[float, float]]:
    """Sutherland–Hodgman clip of a convex polygon to [0, w] × [0, h]."""
    planes = ((1.0, 0.0, 0.0), (-1.0, 0.0, -w), (0.0, 1.0, 0.0), (0.0, -1.0, -h))  # a·p >= c
    out = poly
    for ax, ay, c in planes:
        if not out:
            break
        src, out = out, []
        for i, p in enumerate(src):
            q = src[(i + 1) % len(src)]
            dp, dq = ax * p[0] + ay * p[1] - c, ax * q[0] + ay * q[1] - c
            if dp >= 0:
                out.append(p)
            if (dp >= 0) != (dq >= 0):
                t = dp / (dp - dq)
                out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def _area(poly: list[tuple[float, float]]) -> float:
    return 0.5 * abs(
        sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(poly, poly[1:] + poly[:1], strict=True))
    )


def _transform(fp: Footprint, theta: float, ox: float, oy: float) -> Footprint:
    c, s = math.cos(theta), math.sin(theta)
    x, y = c * fp.x_m + s * fp.y_m - ox, -s * fp.x_m + c * fp.y_m - oy
    return replace(fp, x_m=x, y_m=y, yaw_rad=fp.yaw_rad - theta)


def _axis_offset(yaw: float) -> float:
    """Distance of a yaw from the nearest multiple of 90°."""
    return abs((yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4)


def _arena(
    fps: list[Footprint], source: str, skipped: int, notes: list[str]
) -> tuple[float, float, float, float, float]:
    """(theta, x0, y0, x1, y1): arena orientation and inner rectangle in the rotated frame."""
    inc = f" ({skipped} <include>d models were not read)" if skipped else ""
    fix = "a maze needs static box walls around its four sides"
    walls = [
        f
        for f in fps
        if f.kind == "box"
        and f.size_a_m >= WALL_MIN_LENGTH_M
        and f.size_a_m >= WALL_MIN_ASPECT * f.size_b_m
    ]
    if not walls:
        raise WorldError(
            f"{source}: walls: found no long thin static box to serve as an arena wall{inc}; {fix}"
        )
    longest = max(walls, key=lambda f: f.size_a_m)
    theta = (longest.yaw_rad + math.pi / 4) % (math.pi / 2) - math.pi / 4
    if abs(theta) < 1e-4:
        theta = 0.0
    rotated = [_transform(f, theta, 0.0, 0.0) for f in walls]
    aligned = [f for f in rotated if _axis_offset(f.yaw_rad) < AXIS_TOL_RAD]
    polys = [(f, _bounds(_polygon(f))) for f in aligned]
    bx0 = min(b[0] for _, b in polys)
    by0 = min(b[1] for _, b in polys)
    bx1 = max(b[2] for _, b in polys)
    by1 = max(b[3] for _, b in polys)
    horizontal = [(f, b) for f, b in polys if abs(math.cos(f.yaw_rad)) > abs(math.sin(f.yaw_rad))]
    vertical = [(f, b) for f, b in polys if abs(math.cos(f.yaw_rad)) <= abs(math.sin(f.yaw_rad))]
    sides = {
        "left": ([b for _, b in vertical if b[0] - bx0 < WALL_EDGE_TOL_M], 2, 1),
        "right": ([b for _, b in vertical if bx1 - b[2] < WALL_EDGE_TOL_M], 0, 1),
        "bottom": ([b for _, b in horizontal if b[1] - by0 < WALL_EDGE_TOL_M], 3, 0),
        "top": ([b for _, b in horizontal if by1 - b[3] < WALL_EDGE_TOL_M], 1, 0),
    }
    inner: dict[str, float] = {}
    for side, (bs, inner_idx, along) in sides.items():
        if not bs:
            raise WorldError(
                f"{source}: walls: no wall along the {side} side of the maze{inc}; {fix}"
            )
        best = max(bs, key=lambda b: b[along + 2] - b[along])
        inner[side] = best[inner_idx]
    x0, x1, y0, y1 = inner["left"], inner["right"], inner["bottom"], inner["top"]
    if x1 - x0 <= 0.5 or y1 - y0 <= 0.5:
        raise WorldError(
            f"{source}: walls: the walls enclose no arena ({x1 - x0:.2f} x {y1 - y0:.2f} m){inc}; {fix}"
        )
    for side, (bs, _, along) in sides.items():
        lo, hi = (x0, x1) if along == 0 else (y0, y1)
        covered = _covered([(b[along], b[along + 2]) for b in bs], lo, hi)
        if covered < 0.5 * (hi - lo):
            raise WorldError(
                f"{source}: walls: the {side} walls cover only {covered:.2f} of {hi - lo:.2f} m{inc}; {fix}"
            )
        if covered < hi - lo - THIN_M:
            notes.append(
                f"walls: the {side} walls cover {covered:.2f} of {hi - lo:.2f} m; "
                "the gaps are closed (the arena is the whole rectangle)"
            )
    return theta, x0, y0, x1, y1


def _covered(intervals: list[tuple[float, float]], lo: float, hi: float) -> float:
    total, reach = 0.0, lo
    for a, b in sorted(intervals):
        a, b = max(a, reach), min(b, hi)
        if b > a:
            total += b - a
            reach = b
    return total


def _trim_box(fp: Footprint, w: float, h: float, margin: float) -> Footprint | None:
    """The largest box (same yaw) inside the arena, cut along its length and/or its width."""
    c, s = math.cos(fp.yaw_rad), math.sin(fp.yaw_rad)
    u, v = (c, s), (-s, c)
    planes = (
        (1.0, 0.0, w - margin),
        (-1.0, 0.0, -margin),
        (0.0, 1.0, h - margin),
        (0.0, -1.0, -margin),
    )  # a·p <= b

    def interval(
        lo: float,
        hi: float,
        axis: tuple[float, float],
        fixed: tuple[float, float],
        other: tuple[float, float],
    ) -> tuple[float, float] | None:
        # points p = centre + s·axis + t·other for t in `fixed`; keep s in [lo, hi]
        for ax, ay, b in planes:
            au = ax * axis[0] + ay * axis[1]
            for t in fixed:
                rhs = b - (ax * (fp.x_m + t * other[0]) + ay * (fp.y_m + t * other[1]))
                if abs(au) < 1e-12:
                    if rhs < 0:
                        return None
                elif au > 0:
                    hi = min(hi, rhs / au)
                else:
                    lo = max(lo, rhs / au)
        return (lo, hi) if hi - lo > THIN_M else None

    hl, hw = fp.size_a_m / 2, fp.size_b_m / 2
    options = []
    sa = interval(-hl, hl, u, (-hw, hw), v)
    if sa:
        options.append((sa, (-hw, hw)))
    tb = interval(-hw, hw, v, (-hl, hl), u)
    if tb:
        options.append(((-hl, hl), tb))
    if tb:
        sc = interval(-hl, hl, u, tb, v)
        if sc:
            options.append((sc, tb))
    if not options:
        return None
    (s0, s1), (t0, t1) = max(options, key=lambda o: (o[0][1] - o[0][0]) * (o[1][1] - o[1][0]))
    sm, tm = (s0 + s1) / 2, (t0 + t1) / 2
    x, y = fp.x_m + sm * u[0] + tm * v[0], fp.y_m + sm * u[1] + tm * v[1]
    return replace(fp, x_m=x, y_m=y, size_a_m=s1 - s0, size_b_m=t1 - t0)


def _rounded(fp: Footprint) -> Obstacle:
    if fp.kind == "cylinder":
        return Cylinder(
            round(float(fp.x_m), 4), round(float(fp.y_m), 4), round(float(fp.size_a_m), 4)
        )
    yaw_deg = round(math.degrees(fp.yaw_rad) % 180.0, 3) % 180.0
    return Box(
        round(float(fp.x_m), 4),
        round(float(fp.y_m), 4),
        round(float(fp.size_a_m), 4),
        round(float(fp.size_b_m), 4),
        float(yaw_deg),
    )


def _obstacle(fp: Footprint, w: float, h: float) -> Obstacle | None:
    """The rounded obstacle of a footprint in arena coordinates, trimmed to lie inside."""
    ob = _rounded(fp)
    if inside_arena(ob, w, h):
        return ob
    for margin in _MARGINS_M:
        if fp.kind == "cylinder":
            r = min(
                fp.size_a_m,
                fp.x_m - margin,
                w - margin - fp.x_m,
                fp.y_m - margin,
                h - margin - fp.y_m,
            )
            if r <= THIN_M:
                return None
            cut: Footprint | None = replace(fp, size_a_m=r, size_b_m=r, yaw_rad=0.0)
        else:
            cut = _trim_box(fp, w, h, margin)
        if cut is None:
            return None
        ob = _rounded(cut)
        if inside_arena(ob, w, h):
            return ob
    return None


def build_world(
    fps: list[Footprint],
    robot: tuple[float, float, float] | None,
    source: str,
    name: str,
    skipped_includes: int = 0,
    radius_m: float = ROBOT_RADIUS_M,
) -> tuple[World, list[str]]:
    """The arena, obstacles and start pose of a Gazebo world's static footprints (see module),
    and the notes on what was left out or changed."""
    notes: list[str] = []
    theta, x0, y0, x1, y1 = _arena(fps, source, skipped_includes, notes)
    w, h = round(x1 - x0, 4), round(y1 - y0, 4)
    if max(w, h) > MAX_ARENA_M:
        raise WorldError(
            f"{source}: walls: the walls enclose {w:g} x {h:g} m, larger than mazebot simulates; "
            f"at most {MAX_ARENA_M:g} m a side"
        )
    obstacles: list[Obstacle] = []
    for fp in fps:
        local = _transform(fp, theta, x0, y0)
        clipped = _clip(_polygon(local), w, h)
        if _sliver(clipped):  # a wall, or a model beyond the walls
            if not _is_wall(fp, local, w, h):
                notes.append(f"{fp.model}: outside the walls; left out")
            continue
        ob = _obstacle(local, w, h)
        if ob is None:
            notes.append(f"{fp.model}: only a sliver lies inside the walls; left out")
            continue
        if ob != _rounded(local):
            notes.append(f"{fp.model}: reaches into a wall; trimmed to the part inside")
        if fp.z_max_m < LOW_M:
            notes.append(
                f"{fp.model}: {fp.z_max_m:.2f} m tall, kept as a full-height obstacle "
                "(the robot cannot cross it)"
            )
        obstacles.append(ob)
    world = World(w, h, tuple(obstacles), None, name)
    if robot is not None:
        c, s = math.cos(theta), math.sin(theta)
        x, y = c * robot[0] + s * robot[1] - x0, -s * robot[0] + c * robot[1] - y0
        start: Pose2D = pose_from_deg(
            round(x, 4), round(y, 4), round(math.degrees(robot[2] - theta), 3)
        )
        if 0 < start.x_m < w and 0 < start.y_m < h and start_fits(world, start, radius_m):
            world = world.with_start(start)
        else:
            notes.append(
                f"robot: its start ({start.x_m:g}, {start.y_m:g}) is not free space; "
                "no start kept (runs pick one)"
            )
    return world, notes


def _sliver(poly: list[tuple[float, float]]) -> bool:
    """True when what lies inside the arena is nothing or thinner than THIN_M."""
    if len(poly) < 3:
        return True
    area = _area(poly)
    bx0, by0, bx1, by1 = _bounds(poly)
    return area < THIN_M**2 or area / math.hypot(bx1 - bx0, by1 - by0) < THIN_M


def _is_wall(fp: Footprint, local: Footprint, w: float, h: float) -> bool:
    """A long thin box lying along one side of the arena, just outside it (a wall)."""
    if fp.kind != "box" or fp.size_a_m < WALL_MIN_LENGTH_M:
        return False
    if fp.size_a_m < WALL_MIN_ASPECT * fp.size_b_m or _axis_offset(local.yaw_rad) > AXIS_TOL_RAD:
        return False
    bx0, by0, bx1, by1 = _bounds(_polygon(local))
    tol = WALL_EDGE_TOL_M + fp.size_b_m
    return min(abs(bx1), abs(by1), abs(bx0 - w), abs(by0 - h)) < tol
