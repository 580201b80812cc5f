"""One obstacle memory: where the walls are, as the safety governor and every strategy know it.

A small layered costmap (as Nav2's layers), queried through one small interface:

- **map**: the mapper's occupancy grid (occupied cells; unknown cells where the caller says
  they may hide an obstacle), in the map frame;
- **scans**: the scan returns of the last `scan_horizon_s` seconds, kept in the odometry frame
  (walls beside the robot that it saw coming, with only seconds of odometry drift: the map may
  hold them far off after a long drift) — `mazebot.scan_memory`;
- **contacts**: where a bumper closed (what the robot hit may be in neither map nor scan), with
  the bumper geometry in one place (`BUMPER_SPANS_RAD`, `contact_points`).

`ContactLayer` is the contact memory alone (the strategies' "bump list": their planners mark
its points as obstacles); `ObstacleMemory` holds all three layers for the governor and answers
`clearance_m(x, y)` (the centre's distance to the nearest remembered obstacle) and
`nearest_obstacle_along(...)` (the least such distance over a stretch of motion, per layer).
Pure: no I/O, no clock (time arrives with each call).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.msgs import LaserScan, Pose2D

# contact angle from the heading covered by each bumper (gazebo_ros_kobuki):
# LEFT (30°, 90°], CENTER [−30°, 30°], RIGHT [−90°, −30°); nothing behind
BUMPER_SPANS_RAD = (
    (math.radians(30.0), math.radians(90.0)),
    (math.radians(-30.0), math.radians(30.0)),
    (math.radians(-90.0), math.radians(-30.0)),
)
CONTACT_SAMPLES = 3  # contact points per pressed bumper, spread over its span
CONTACT_OUT_M = 0.02  # contact points this far outside the robot's edge
SEEN_THROUGH_M = 0.3  # a return this far beyond a contact point: nothing is there


def contact_points(
    pose: Pose2D, bumpers: tuple[bool, bool, bool], radius_m: float
) -> list[tuple[float, float]]:
    """Where a pressed bumper may have touched something, in the pose's frame: for each pressed
    bumper, `CONTACT_SAMPLES` points over the middle of its span (the contact is somewhere on
    it), `CONTACT_OUT_M` outside the edge."""
    r = radius_m + CONTACT_OUT_M
    out: list[tuple[float, float]] = []
    for pressed, (lo, hi) in zip(bumpers, BUMPER_SPANS_RAD, strict=True):
        if not pressed:
            continue
        step = (hi - lo) / CONTACT_SAMPLES
        for k in range(CONTACT_SAMPLES):
            a = pose.yaw_rad + lo + (k + 0.5) * step
            out.append((pose.x_m + r * math.cos(a), pose.y_m + r * math.sin(a)))
    return out


class ContactLayer:
    """Contact points remembered as obstacles: the newest `max_points`, each for `horizon_s`."""

    def __init__(self, radius_m: float, horizon_s: float = math.inf, max_points: int = 200):
        self.radius_m = radius_m
        self.horizon_s = horizon_s
        self.max_points = max_points
        self.reset()

    def reset(self) -> None:
        self._xy: list[tuple[float, float]] = []
        self._t: list[float] = []

    def __len__(self) -> int:
        return len(self._xy)

    def add(self, pose: Pose2D, bumpers: tuple[bool, bool, bool], t_s: float) -> None:
        """Remember where the pressed bumpers touched (`contact_points`), and forget points
        older than the horizon."""
        pts = contact_points(pose, bumpers, self.radius_m)
        self._xy += pts
        self._t += [t_s] * len(pts)
        keep = [i for i, t in enumerate(self._t) if t_s - t < self.horizon_s][-self.max_points :]
        self._xy = [self._xy[i] for i in keep]
        self._t = [self._t[i] for i in keep]

    def points(self) -> tuple[tuple[float, float], ...]:
        """The remembered contact points (x, y), oldest first."""
        return tuple(self._xy)

    def array(self) -> np.ndarray:
        """The remembered contact points, shape (n, 2)."""
        return np.asarray(self._xy, dtype=np.float64).reshape(-1, 2)

    def forget_seen_through(self, scan: LaserScan, pose: Pose2D) -> None:
        """Drop contact points the scan sees past by more than `SEEN_THROUGH_M` (a stuck
        bumper's phantom contacts: nothing is there)."""
        if not self._xy:
            return
        b = self.array()
        dx, dy = b[:, 0] - pose.x_m, b[:, 1] - pose.y_m
        d = np.hypot(dx, dy)
        rel = (np.arctan2(dy, dx) - pose.yaw_rad + np.pi) % (2 * np.pi) - np.pi
        i = np.round((rel - scan.angle_min) / scan.angle_increment)
        inside = (i >= 0) & (i < len(scan.ranges))
        r = np.full(len(b), np.nan)
        r[inside] = np.asarray(scan.ranges)[i[inside].astype(np.int64)]
        keep = ~(np.isfinite(r) & (r > d + SEEN_THROUGH_M))
        if not keep.all():
            self._xy = [xy for xy, k in zip(self._xy, keep, strict=True) if k]
            self._t = [t for t, k in zip(self._t, keep, strict=True) if k]


@dataclass(frozen=True, slots=True)
class LayerDistances:
    """Least centre-to-obstacle distance per layer over a stretch of motion (inf: none)."""

    map_occupied_m: float
    map_unknown_m: float
    scans_m: float
    contacts_m: float

    @property
    def nearest_m(self) -> float:
        return min(self.map_occupied_m, self.map_unknown_m, self.scans_m, self.contacts_m)
