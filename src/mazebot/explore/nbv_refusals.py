"""Places that refused the robot twice: planned round until the map there changes.

A bump (or the governor's stand-in press, `blocked`) leaves contact points that `nbv` plans
round for `contact_memory_s`; when they expire, a route through the same bottleneck comes back
and meets the same refusal (random maze 32, third session: the same two presses every ≈ 57 s
for 400 s). `RefusalLedger` remembers where presses happened (map frame); a press within
`same_m` of an earlier one that is not part of the same attempt (more than `apart_s` later)
makes its contact points held — planned round like contacts — until the map around them
changes (`changed_cells` cells of a `window_m` square turn known or change their class: a
wall that drifted, a gap that opened in the map) or `hold_s` passes. Forgotten, with the
contacts, before "done" is considered: a repeated press in a narrow gap must not end the run.
Pure: the grid and the time arrive with each call.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazebot.mapping.grid import OccupancyGrid
from mazebot.msgs import Pose2D
from mazebot.obstacle_memory import contact_points


@dataclass(frozen=True, slots=True)
class _Held:
    points: tuple[tuple[float, float], ...]
    x_m: float
    y_m: float
    signature: np.ndarray  # the map's window round the place when it was held
    until_s: float


def _window(grid: OccupancyGrid, x_m: float, y_m: float, half_m: float) -> np.ndarray:
    """The grid's cells in a square of half side `half_m` round the point, padded with -2 off
    the grid (a fixed shape for one grid resolution)."""
    res = grid.resolution_m
    n = int(round(half_m / res))
    r = int((y_m - grid.origin_y_m) // res)
    c = int((x_m - grid.origin_x_m) // res)
    out = np.full((2 * n + 1, 2 * n + 1), -2, dtype=np.int16)
    r0, c0 = max(r - n, 0), max(c - n, 0)
    r1, c1 = min(r + n + 1, grid.height), min(c + n + 1, grid.width)
    if r0 < r1 and c0 < c1:
        out[r0 - (r - n) : r1 - (r - n), c0 - (c - n) : c1 - (c - n)] = grid.data[r0:r1, c0:c1]
    return out


def _classes(a: np.ndarray) -> np.ndarray:
    """-1 unknown, 0 free, 1 occupied (-2 off the grid)."""
    return np.where(a >= 50, 1, np.where(a >= 0, 0, a))


class RefusalLedger:
    def __init__(
        self,
        radius_m: float,
        same_m: float,
        apart_s: float,
        hold_s: float,
        window_m: float,
        changed_cells: int,
    ) -> None:
        """The thresholds are `NbvConfig`'s `refusal_*` fields (their one home)."""
        self.radius_m, self.same_m, self.apart_s = radius_m, same_m, apart_s
        self.hold_s, self.half_m, self.changed_cells = hold_s, window_m / 2, changed_cells
        self.reset()

    def reset(self) -> None:
        self.presses: list[tuple[float, float, float]] = []  # t, x, y
        self.held: list[_Held] = []

    def press(
        self, pose: Pose2D, bumpers: tuple[bool, bool, bool], grid: OccupancyGrid, t_s: float
    ) -> bool:
        """Note a press (map frame); True when it repeats an earlier attempt's, so that its
        contact points are now held."""
        again = any(
            t_s - t > self.apart_s and np.hypot(pose.x_m - x, pose.y_m - y) < self.same_m
            for t, x, y in self.presses
        )
        self.presses = [q for q in self.presses if t_s - q[0] < self.hold_s]
        self.presses.append((t_s, pose.x_m, pose.y_m))
        if again:
            pts = tuple(contact_points(pose, bumpers, self.radius_m))
            sig = _classes(_window(grid, pose.x_m, pose.y_m, self.half_m))
            self.held.append(_Held(pts, pose.x_m, pose.y_m, sig, t_s + self.hold_s))
        return again

    def points(self, grid: OccupancyGrid, t_s: float) -> tuple[tuple[float, float], ...]:
        """The held contact points, after letting go of those whose time is up or round which
        the map changed."""
        keep = []
        for h in self.held:
            now = _classes(_window(grid, h.x_m, h.y_m, self.half_m))
            if t_s < h.until_s and int(np.count_nonzero(now != h.signature)) < self.changed_cells:
                keep.append(h)
        self.held = keep
        return tuple(p for h in keep for p in h.points)

    def __len__(self) -> int:
        return len(self.held)
