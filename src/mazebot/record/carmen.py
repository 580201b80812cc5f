"""Read a CARMEN log (ODOM, FLASER, ROBOTLASER1 lines) into a `RecordedLog`.

Formats (CARMEN 0.7):
* ``ODOM x y theta tv rv accel timestamp host logger_timestamp``
* ``FLASER n r1 … rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp``
  (n beams evenly over 180° from −90°; x y theta is the laser's pose, odom_* the robot's)
* ``ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r1 … rn
  m e1 … em laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fsd ssd ta
  timestamp host logger_timestamp``
Comments (#), PARAM/SYNC/TRUEPOS and other known message types are skipped silently; lines of
an unknown type or malformed lines are skipped and counted in one warning each. Odometry comes
from ODOM lines, or, when there are none, from the robot poses of the laser lines. The laser's
pose on the base is taken from the first laser line (laser pose relative to the robot pose).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mazebot.errors import BagError
from mazebot.msgs import LaserScan, Pose2D
from mazebot.record.bag import make_log
from mazebot.slam.log import RecordedLog

KNOWN_SKIPPED = {
    "PARAM", "SYNC", "TRUEPOS", "RAWLASER1", "RAWLASER2", "RAWLASER3", "RAWLASER4", "RLASER",
    "ROBOTLASER2", "NMEAGGA", "NMEARMC", "SONAR", "BUMPER", "SCANMARK", "POSITIONLASER",
    "IMU", "VECTORMOVE", "ROBOTVELOCITY", "FOLLOWTRAJECTORY", "BASEVELOCITY",
}  # fmt: skip
FLASER_RANGE_MAX_M = 80.0


def _scan(stamp: float, a0: float, inc: float, rmax: float, ranges: list[float]) -> LaserScan:
    r = np.asarray(ranges, dtype=np.float32)
    return LaserScan(stamp, a0, a0 + inc * (len(r) - 1), inc, 0.0, rmax, r, "laser")


def _flaser(f: list[str]) -> tuple[LaserScan, Pose2D, Pose2D]:
    n = int(f[1])
    if n < 1 or len(f) < 2 + n + 9:
        raise ValueError("too few fields")
    r = [float(v) for v in f[2 : 2 + n]]
    x, y, th, ox, oy, oth, stamp = (float(v) for v in f[2 + n : 9 + n])
    inc = math.pi / (n - 1) if n > 1 else 0.0
    return (
        _scan(stamp, -math.pi / 2, inc, FLASER_RANGE_MAX_M, r),
        Pose2D(x, y, th),
        Pose2D(ox, oy, oth),
    )


def _robotlaser(f: list[str]) -> tuple[LaserScan, Pose2D, Pose2D]:
    a0, fov, res, rmax = (float(v) for v in f[2:6])
    n = int(f[8])
    r = [float(v) for v in f[9 : 9 + n]]
    k = 9 + n
    m = int(f[k])
    k += 1 + m
    if len(f) < k + 12:
        raise ValueError("too few fields")
    lx, ly, lth, rx, ry, rth = (float(v) for v in f[k : k + 6])
    stamp = float(f[k + 11])
    inc = res if res > 0 else (fov / (n - 1) if n > 1 else 0.0)
    return _scan(stamp, a0, inc, rmax, r), Pose2D(lx, ly, lth), Pose2D(rx, ry, rth)


def read_carmen(path: str | Path) -> RecordedLog:
    """Read a CARMEN log; see the module docstring for the guarantees."""
    p = Path(path)
    try:
        text = p.read_text(errors="replace")
    except OSError as err:
        raise BagError(
            f"{p}: cannot read CARMEN log ({err.strerror}); pass a .log/.clf file"
        ) from None
    scans: list[LaserScan] = []
    odom: list[tuple[float, float, float, float]] = []
    laser_odom: list[tuple[float, float, float, float]] = []
    unknown: dict[str, int] = {}
    bad: dict[str, int] = {}
    mount: Pose2D | None = None
    for line in text.splitlines():
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        kind = f[0]
        try:
            if kind == "ODOM":
                x, y, th = (float(v) for v in f[1:4])
                odom.append((float(f[7]), x, y, th))
            elif kind in ("FLASER", "ROBOTLASER1"):
                scan, laser, robot = _flaser(f) if kind == "FLASER" else _robotlaser(f)
                scans.append(scan)
                laser_odom.append((scan.stamp_s, robot.x_m, robot.y_m, robot.yaw_rad))
                if mount is None:
                    mount = laser.relative_to(robot)
            elif kind in KNOWN_SKIPPED:
                continue
            else:
                unknown[kind] = unknown.get(kind, 0) + 1
        except (ValueError, IndexError):
            bad[kind] = bad.get(kind, 0) + 1
    warnings = []
    if unknown:
        kinds = ", ".join(f"{k} ×{v}" for k, v in sorted(unknown.items())[:5])
        warnings.append(f"{p}: skipped lines of unknown type: {kinds}")
    if bad:
        kinds = ", ".join(f"{k} ×{v}" for k, v in sorted(bad.items()))
        warnings.append(f"{p}: skipped malformed lines: {kinds}")
    if not scans:
        raise BagError(f"{p}: no FLASER or ROBOTLASER1 lines; pass a CARMEN log with laser data")
    if not odom:
        odom = laser_odom
        warnings.append(f"{p}: no ODOM lines; using the robot poses of the laser lines as odometry")
    if mount is not None and math.hypot(mount.x_m, mount.y_m) > 2.0:
        warnings.append(f"{p}: implausible laser offset {mount}; using the configured mount")
        mount = None
    return make_log(str(p), scans, odom, mount, warnings, "laser")
