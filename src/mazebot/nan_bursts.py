"""Which NaN beams may mean "too close"? The ones nothing before says otherwise of.

The Kinect publishes NaN outside [range_min, range_max], so the governor counts a NaN beam as
an obstacle at range_min (`safety.nan_beam_is_near`) and remembers it for `safety.memory_s`.
A burst of NaN over part of the scan (near glass or black surfaces; the `dropout` preset's
bursts) then paints a phantom arc 0.45 m ahead into that memory on every scan of the burst:
the governor blocks motion toward it, shows the strategy a bump, and the strategy backs off
and plans round phantom contacts (random maze 3, seed 1 under `dropout`: 135 s of bump
handling with no bump, coverage 0.96; with the rule off, 1.00).

A static world cannot bring a wall from beyond `range_min + margin` to under `range_min` in
one scan unless it enters from the edge of the view. So a NaN beam is believed near when its
direction (moved by the odometry's turn since the last scan) lies outside the last scan's view,
or within `window_rad` of a last-scan beam that was near (a return under `range_min +
margin_m`, or a NaN believed near); otherwise it is a sensor fault and reads +inf (no return:
it adds no obstacle and marks nothing seen) for the governor and the strategy. The first scan
is believed whole. While a burst lasts its beams stay disbelieved (the last scan's were); the
map and the returns remembered from before the burst still hold the walls there.

Pure: no clock, no I/O.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from mazebot.msgs import LaserScan, Pose2D

MARGIN_M = 0.15  # a last-scan return this near range_min may be under it now
WINDOW_RAD = math.radians(3.0)  # how far round a NaN beam the last scan is looked at


class NanBursts:
    def __init__(self, margin_m: float = MARGIN_M, window_rad: float = WINDOW_RAD) -> None:
        self.margin_m, self.window_rad = margin_m, window_rad
        self._prev: tuple[np.ndarray, np.ndarray, float] | None = None  # bearings, near, yaw

    def reset(self) -> None:
        self._prev = None

    def filter(self, scan: LaserScan, odom_pose: Pose2D) -> LaserScan:
        """`scan` with its disbelieved NaN beams as +inf (the same scan when none is)."""
        r = np.asarray(scan.ranges, dtype=np.float64)
        bearing = scan.angle_min + scan.angle_increment * np.arange(len(r))
        nan = np.isnan(r)
        believed = nan.copy()
        if self._prev is not None and nan.any():
            pb, pnear, pyaw = self._prev
            turned = math.remainder(odom_pose.yaw_rad - pyaw, math.tau)
            was = bearing[nan] + turned  # each NaN beam's direction in the last scan's frame
            outside = (was < pb[0]) | (was > pb[-1])
            near_b = pb[pnear]
            if len(near_b):
                j = np.searchsorted(near_b, was)
                gap = np.full(len(was), np.inf)
                ok = j < len(near_b)
                gap[ok] = np.abs(near_b[j[ok]] - was[ok])
                ok = j > 0
                gap[ok] = np.minimum(gap[ok], np.abs(was[ok] - near_b[j[ok] - 1]))
                close = gap <= self.window_rad
            else:
                close = np.zeros(len(was), dtype=bool)
            believed[nan] = outside | close
        with np.errstate(invalid="ignore"):
            near = believed | (np.isfinite(r) & (r < scan.range_min + self.margin_m))
        self._prev = (bearing, near, odom_pose.yaw_rad)
        if np.array_equal(believed, nan):
            return scan
        out = np.where(nan & ~believed, np.inf, r).astype(np.asarray(scan.ranges).dtype)
        return dataclasses.replace(scan, ranges=out)
