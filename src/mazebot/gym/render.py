"""The dashboard's map view as an RGB array (numpy + Pillow), for ``render_mode="rgb_array"``.

Reproduces `mazebot/monitor/static/draw.js` (`drawMap`) layer by layer, in the map frame:
background #20242a; the map's known cells (unknown 107, occupied 17, free 242 grey; cells in
between shaded as there), nearest-cell scaled; 1 m grid lines rgba(40,199,250,0.10); the
estimated path #28c7fa, 2 px; every ⌊n/64⌋-th beam as a ray rgba(255,77,77,0.35) from the
laser and every valid return as a 2 × 2 px #ff4d4d dot; the true pose as a dashed #ffd21f
circle; the robot at the estimate, filled rgba(40,199,250,0.55) (rgba(255,193,7,0.8) while a
bumper is pressed), white outline and heading line 1.6 radii long. The view is the dashboard's:
it only grows, holding every known map cell and every pose with a 0.4 m margin, square, centred.
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from mazebot.config import MazebotConfig
from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D
from mazebot.record.telemetry import known_bounds

BACKGROUND = (0x20, 0x24, 0x2A)
GRID_LINE = (40, 199, 250, round(0.10 * 255))
PATH = (0x28, 0xC7, 0xFA)
RAY = (255, 77, 77, round(0.35 * 255))
RETURN = (0xFF, 0x4D, 0x4D)
TRUE_POSE = (0xFF, 0xD2, 0x1F)
ROBOT_FILL = (40, 199, 250, round(0.55 * 255))
ROBOT_BUMPED = (255, 193, 7, round(0.8 * 255))
WHITE = (255, 255, 255)
VIEW_MARGIN_M = 0.4


def map_greys(cells: np.ndarray) -> np.ndarray:
    """Grey level per cell as the dashboard's installMap: unknown 107, occupied 17, else
    242 − v/100·225 (free 242)."""
    v = cells.astype(np.float64)
    g = np.round(242 - np.clip(v, 0, 100) / 100 * 225)
    g[v < 0] = 107
    g[v >= 100] = 17
    return g.astype(np.uint8)


class MapView:
    """Draws one episode's frames; keeps the growing view between calls."""

    def __init__(self, config: MazebotConfig, size_px: int) -> None:
        self.size = size_px
        self.radius_m = config.robot.radius_m
        self.mount_x_m = config.laser.mount_x_m
        self.view: list[float] | None = None
        self._bounds_version: int | None = None
        self._bounds = (0, 0, 0, 0)

    def _grow(self, x0: float, y0: float, x1: float, y1: float) -> None:
        m = VIEW_MARGIN_M
        if self.view is None:
            self.view = [x0 - m, y0 - m, x1 + m, y1 + m]
            return
        v = self.view
        v[0], v[1] = min(v[0], x0 - m), min(v[1], y0 - m)
        v[2], v[3] = max(v[2], x1 + m), max(v[3], y1 + m)

    def draw(
        self,
        grid: OccupancyGrid,
        map_version: int,
        pose: Pose2D,
        true_pose: Pose2D | None,
        path: list[tuple[float, float]],
        scan: LaserScan | None,
        bumpers: tuple[bool, bool, bool],
    ) -> np.ndarray:
        if map_version != self._bounds_version:
            self._bounds_version = map_version
            self._bounds = known_bounds(np.asarray(grid.data))
            r0, c0, h, w = self._bounds
            if h > 0:
                res = grid.resolution_m
                ox, oy = grid.origin_x_m + c0 * res, grid.origin_y_m + r0 * res
                self._grow(ox, oy, ox + w * res, oy + h * res)
        self._grow(pose.x_m, pose.y_m, pose.x_m, pose.y_m)
        n = self.size
        v = self.view or [-2.5, -2.5, 2.5, 2.5]
        span = max(v[2] - v[0], v[3] - v[1], 1.0)
        scale = n / span
        cx, cy = (v[0] + v[2]) / 2, (v[1] + v[3]) / 2

        def px(x: float) -> float:
            return n / 2 + (x - cx) * scale

        def py(y: float) -> float:
            return n / 2 - (y - cy) * scale

        img = Image.fromarray(self._map_layer(grid, cx, cy, scale), "RGB")
        d = ImageDraw.Draw(img, "RGBA")
        for gx in range(math.ceil(v[0]), math.floor(v[2]) + 1):
            d.line([(px(gx), 0), (px(gx), n)], fill=GRID_LINE, width=1)
        for gy in range(math.ceil(v[1]), math.floor(v[3]) + 1):
            d.line([(0, py(gy)), (n, py(gy))], fill=GRID_LINE, width=1)
        if len(path) > 1:
            d.line([(px(x), py(y)) for x, y in path], fill=PATH, width=2, joint="curve")
        if scan is not None:
            self._scan(d, scan, pose, px, py)
        r = max(self.radius_m * scale, 4.0)
        if true_pose is not None:
            self._robot(d, px(true_pose.x_m), py(true_pose.y_m), true_pose.yaw_rad, r, None,
                        TRUE_POSE, dashed=True)  # fmt: skip
        fill = ROBOT_BUMPED if any(bumpers) else ROBOT_FILL
        self._robot(d, px(pose.x_m), py(pose.y_m), pose.yaw_rad, r, fill, WHITE, dashed=False)
        return np.asarray(img, dtype=np.uint8).copy()

    def _map_layer(self, grid: OccupancyGrid, cx: float, cy: float, scale: float) -> np.ndarray:
        """The background with the map's known rectangle drawn nearest-cell, pixel by pixel."""
        n = self.size
        out = np.empty((n, n, 3), dtype=np.uint8)
        out[:] = BACKGROUND
        r0, c0, h, w = self._bounds
        if h == 0:
            return out
        res = grid.resolution_m
        centres = np.arange(n) + 0.5
        xs = cx + (centres - n / 2) / scale  # world x of each pixel column
        ys = cy - (centres - n / 2) / scale  # world y of each pixel row (rows go down)
        cols = np.floor((xs - grid.origin_x_m) / res).astype(np.int64) - c0
        rows = np.floor((ys - grid.origin_y_m) / res).astype(np.int64) - r0
        ci, ri = np.flatnonzero((cols >= 0) & (cols < w)), np.flatnonzero((rows >= 0) & (rows < h))
        if ci.size == 0 or ri.size == 0:
            return out
        greys = map_greys(np.asarray(grid.data)[r0 + rows[ri][:, None], c0 + cols[ci][None, :]])
        out[ri[0] : ri[-1] + 1, ci[0] : ci[-1] + 1] = greys[:, :, None]
        return out

    def _scan(self, d: ImageDraw.ImageDraw, scan: LaserScan, pose: Pose2D, px, py) -> None:
        laser = pose.ahead(self.mount_x_m)
        lx, ly = laser.x_m, laser.y_m
        r = np.asarray(scan.ranges, dtype=np.float64)
        a = pose.yaw_rad + scan.angles_rad
        ok = np.isfinite(r) & (r > 0)
        ex, ey = lx + r * np.cos(a), ly + r * np.sin(a)
        step = max(1, len(r) // 64)
        x0, y0 = px(lx), py(ly)
        for i in range(0, len(r), step):
            if ok[i]:
                d.line([(x0, y0), (px(ex[i]), py(ey[i]))], fill=RAY, width=1)
        for i in np.flatnonzero(ok):
            qx, qy = px(ex[i]), py(ey[i])
            d.rectangle([qx - 1, qy - 1, qx, qy], fill=RETURN)

    @staticmethod
    def _robot(d, x, y, yaw, r, fill, stroke, dashed: bool) -> None:
        box = [x - r, y - r, x + r, y + r]
        hx, hy = x + math.cos(yaw) * r * 1.6, y - math.sin(yaw) * r * 1.6
        if fill is not None:
            d.ellipse(box, fill=fill)
        if not dashed:
            d.ellipse(box, outline=stroke, width=2)
            d.line([(x, y), (hx, hy)], fill=stroke, width=2)
            return
        # the dashboard's setLineDash([4, 3]): 4 px on, 3 px off along the circle and the line
        per = 7.0 / r  # radians of one dash period along the circle
        t = 0.0
        while t < 2 * math.pi:
            a0, a1 = math.degrees(t), math.degrees(min(t + 4.0 / r, 2 * math.pi))
            d.arc(box, -a1, -a0, fill=stroke, width=2)
            t += per
        length = math.hypot(hx - x, hy - y)
        ux, uy = (hx - x) / length, (hy - y) / length
        s = 0.0
        while s < length:
            e = min(s + 4.0, length)
            d.line([(x + ux * s, y + uy * s), (x + ux * e, y + uy * e)], fill=stroke, width=2)
            s += 7.0
