"""A short memory of scan returns in the odometry frame, for the safety governor.

Points older than `horizon_s` are forgotten. Storage is one circular buffer that grows (doubling)
only when it would overwrite points still inside the horizon, so a 10 Hz or a 30 Hz laser both
fit. The buffer is cut into chunks of `CHUNK` slots, each with its bounding box and newest time
(`boxes`: x_min, x_max, y_min, y_max, t_max), so a query near the robot skips the chunks that lie
far away or hold only forgotten points (adjacent beams land in one chunk: chunks are compact).
Writes and the nearest-point query are compiled passes, with no per-tick copying.

`clear_seen_through` forgets the points a new scan's beams passed through: a point is dropped
when every beam within `width_m` of it (sideways, at its distance) measured a return more than
`margin_m` beyond it. A depth camera's finite return at r means nothing stood on the ray before
r, even nearer than its minimum range (there it reads NaN), so such a point was a short spurious
return (a leg, a cable) or has moved. A real surface keeps being seen where it is (the beams end
on it, not beyond), and the points outside the current view, or behind a beam that did not
return (NaN, +inf), stay. Pure: time arrives with each call.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mazebot.angles import wrap_angle
from mazebot.msgs import readonly_f64

CHUNK = 16  # slots per chunk
X0, X1, Y0, Y1, T_MAX = range(5)  # the columns of `boxes`


_wrap = numba.njit(cache=True)(wrap_angle)  # `mazebot.angles`, compiled


@numba.njit(cache=True)
def _min_dist(
    pts: np.ndarray, t: np.ndarray, t_min: float, x: float, y: float
) -> float:  # pragma: no cover
    best = math.inf
    for i in range(pts.shape[0]):
        if t[i] >= t_min:
            dx, dy = pts[i, 0] - x, pts[i, 1] - y
            d = dx * dx + dy * dy
            if d < best:
                best = d
    return math.sqrt(best)


@numba.njit(cache=True)
def _reboxed(pts: np.ndarray, t: np.ndarray, boxes: np.ndarray, k: int) -> None:  # pragma: no cover
    x0, x1, y0, y1, tm = math.inf, -math.inf, math.inf, -math.inf, -math.inf
    for j in range(k * CHUNK, (k + 1) * CHUNK):
        if pts[j, 0] == pts[j, 0]:
            x0, x1 = min(x0, pts[j, 0]), max(x1, pts[j, 0])
            y0, y1 = min(y0, pts[j, 1]), max(y1, pts[j, 1])
            tm = max(tm, t[j])
    boxes[k, X0], boxes[k, X1], boxes[k, Y0], boxes[k, Y1], boxes[k, T_MAX] = x0, x1, y0, y1, tm


@numba.njit(cache=True)
def _write(
    pts: np.ndarray, t: np.ndarray, boxes: np.ndarray, head: int, new: np.ndarray, t_s: float
) -> int:  # pragma: no cover
    cap = t.shape[0]
    n = new.shape[0]
    for i in range(n):
        j = (head + i) % cap
        pts[j, 0], pts[j, 1], t[j] = new[i, 0], new[i, 1], t_s
    first, last = head // CHUNK, (head + n - 1) // CHUNK
    for k in range(first, last + 1):
        _reboxed(pts, t, boxes, k % (cap // CHUNK))
    return (head + n) % cap


@numba.njit(cache=True)
def _any_live(t: np.ndarray, head: int, n: int, t_min: float) -> bool:  # pragma: no cover
    cap = t.shape[0]
    for i in range(n):  # noqa: SIM110 (a compiled loop: no generators)
        if t[(head + i) % cap] >= t_min:
            return True
    return False


@numba.njit(cache=True)
def _clear_through(
    pts: np.ndarray, t: np.ndarray, boxes: np.ndarray, t_min: float, lx: float, ly: float,
    yaw: float, angle_min: float, inc: float, ranges: np.ndarray, range_min: float,
    range_max: float, margin_m: float, width_m: float,
) -> int:  # pragma: no cover - compiled  # fmt: skip
    n = ranges.shape[0]
    half_fov = 0.5 * inc * (n - 1)
    mid = angle_min + half_fov
    cleared = 0
    for k in range(boxes.shape[0]):
        if boxes[k, T_MAX] < t_min:
            continue
        # skip a chunk whose box lies wholly outside the view (boxes are small: adjacent beams)
        cx, cy = 0.5 * (boxes[k, X0] + boxes[k, X1]), 0.5 * (boxes[k, Y0] + boxes[k, Y1])
        rad = 0.5 * math.hypot(boxes[k, X1] - boxes[k, X0], boxes[k, Y1] - boxes[k, Y0])
        dc = math.hypot(cx - lx, cy - ly)
        if dc > rad + 1e-9:
            bc = math.atan2(cy - ly, cx - lx) - yaw - mid
            bc = _wrap(bc)
            if abs(bc) - math.asin(min(1.0, rad / dc)) > half_fov + inc:
                continue
        changed = False
        for j in range(k * CHUNK, (k + 1) * CHUNK):
            if t[j] < t_min or pts[j, 0] != pts[j, 0]:
                continue
            dx, dy = pts[j, 0] - lx, pts[j, 1] - ly
            d = math.hypot(dx, dy)
            b = math.atan2(dy, dx) - yaw - angle_min
            b = _wrap(b)  # relative to the first beam
            if b < -0.5 * inc:
                b += 2 * math.pi
            i = int(round(b / inc))
            if i < 0 or i >= n:
                continue
            w = int(math.ceil(math.atan2(width_m, max(d, 1e-6)) / inc))
            if i - w < 0 or i + w >= n:
                continue  # at the edge of the view: the beams beside it were not taken
            through = True
            for q in range(i - w, i + w + 1):
                r = ranges[q]
                if not (r >= range_min and r <= range_max and r > d + margin_m):
                    through = False
                    break
            if through:
                pts[j, 0], pts[j, 1], t[j] = np.nan, np.nan, -np.inf
                changed = True
                cleared += 1
        if changed:
            _reboxed(pts, t, boxes, k)
    return cleared


class ScanMemory:
    def __init__(self, horizon_s: float, capacity: int = 8192) -> None:
        self.horizon_s = horizon_s
        cap = max(CHUNK, -(-capacity // CHUNK) * CHUNK)
        self._alloc(cap)
        self.head = 0

    def _alloc(self, cap: int) -> None:
        self.pts = np.full((cap, 2), np.nan)
        self.t = np.full(cap, -np.inf)
        self.boxes = np.full((cap // CHUNK, 5), np.nan)
        self.boxes[:, T_MAX] = -np.inf

    def clear(self) -> None:
        self._alloc(len(self.t))
        self.head = 0

    def add(self, t_s: float, points: np.ndarray) -> None:
        """Remember points (shape (n, 2), odometry frame) seen at `t_s`."""
        n = len(points)
        if n == 0:
            return
        while n > len(self.t) or _any_live(self.t, self.head, n, t_s - self.horizon_s):
            self._grow()
        pts = np.ascontiguousarray(points, dtype=np.float64)
        self.head = int(_write(self.pts, self.t, self.boxes, self.head, pts, float(t_s)))

    def clear_seen_through(
        self, t_s: float, laser: tuple[float, float, float], ranges: np.ndarray,
        beams: tuple[float, float, float, float], margin_m: float, width_m: float,
    ) -> int:  # fmt: skip
        """Forget the remembered points that this scan's beams passed through (see the module
        docstring). `laser`: its x, y, yaw in the memory's frame; `beams`: angle_min,
        angle_increment, range_min, range_max. Returns how many were forgotten."""
        if len(ranges) == 0:
            return 0
        r = readonly_f64(ranges)
        return int(
            _clear_through(
                self.pts, self.t, self.boxes, t_s - self.horizon_s, *laser, *beams[:2], r,
                *beams[2:], margin_m, width_m,
            )
        )  # fmt: skip

    def nearest_m(self, x_m: float, y_m: float, t_s: float) -> float:
        """Distance from a point to the nearest remembered return (inf when none)."""
        return float(_min_dist(self.pts, self.t, t_s - self.horizon_s, x_m, y_m))

    def _grow(self) -> None:
        order = np.roll(np.arange(len(self.t)), -self.head)  # oldest first
        pts, t = self.pts[order], self.t[order]
        self._alloc(2 * len(self.t))
        self.head = 0
        live = np.isfinite(t)
        if live.any():
            self.head = int(_write(self.pts, self.t, self.boxes, 0, pts[live], 0.0))
            self.t[: self.head] = t[live]
            for k in range(-(-self.head // CHUNK)):
                _reboxed(self.pts, self.t, self.boxes, k)
