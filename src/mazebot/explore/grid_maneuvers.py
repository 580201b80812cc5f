"""Pieces of the report's `grid` explorer that need no perception grid: the laser windows of
`laserCallback` and the timed bumper maneuvers of `handleBumper`.

Laser windows (§3.1.2.1): the minimum range in the front window (±12.5°), in the right
[−30°, −17.5°] and left [17.5°, 30°] windows, and over all beams. NaN beams are skipped (as
C++'s std::min skips them); a window without a finite beam reads 0 ("too close to measure"),
as the report's `if(!isfinite(d) || d < 0) d = 0`.

Bumper maneuvers (§3.2.2.2, figure 10): centre → back for `center_back_s`; left/right → back
for `side_back_s`, then back while turning away from the hit side for `side_turn_s`, then
forward for `side_forward_s`. A maneuver runs to its end once started; its twist is a pure
function of the time since it started.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mazebot.explore.config import GridConfig
from mazebot.msgs import LaserScan

NONE, CENTER, LEFT, RIGHT = 0, 1, 2, 3  # the report's bumper_maneuver identifiers


@dataclass(frozen=True, slots=True)
class LaserWindows:
    front_m: float
    left_m: float
    right_m: float
    all_m: float


def _window_min(r: np.ndarray, sel: np.ndarray) -> float:
    vals = r[sel]
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        return 0.0
    m = float(vals.min())
    return m if m >= 0 else 0.0


def laser_windows(scan: LaserScan, cfg: GridConfig) -> LaserWindows:
    r = np.asarray(scan.ranges, dtype=np.float64)
    a = np.degrees(scan.angles_rad)
    front = np.abs(a) <= cfg.front_half_angle_deg
    left = (a >= cfg.side_inner_deg) & (a <= cfg.side_outer_deg)
    right = (a <= -cfg.side_inner_deg) & (a >= -cfg.side_outer_deg)
    return LaserWindows(
        _window_min(r, front),
        _window_min(r, left),
        _window_min(r, right),
        _window_min(r, np.ones_like(front)),
    )


def speed_step(all_min_m: float, cfg: GridConfig) -> float:
    """The global linear-speed adjustment (§3.2.2.3): 0.2 / 0.15 / 0.1 m/s."""
    if all_min_m < cfg.slow_below_m:
        return cfg.lin_slow_mps
    if all_min_m < cfg.mid_below_m:
        return cfg.lin_mid_mps
    return cfg.lin_fast_mps


def pick_maneuver(bumpers: tuple[bool, bool, bool]) -> int:
    """Which maneuver a press starts: a side press wins over the centre (the report sets 1 and
    then overrides it with 2 for LEFT, 3 for RIGHT)."""
    left, center, right = bumpers
    if left:
        return LEFT
    if right:
        return RIGHT
    return CENTER if center else NONE


def maneuver_length_s(kind: int, cfg: GridConfig) -> float:
    if kind == CENTER:
        return cfg.center_back_s
    if kind in (LEFT, RIGHT):
        return cfg.side_back_s + cfg.side_turn_s + cfg.side_forward_s
    return 0.0


def maneuver_twist(kind: int, elapsed_s: float, cfg: GridConfig) -> tuple[float, float] | None:
    """(linear, angular) of a maneuver `elapsed_s` after it began; None once it is over."""
    v = cfg.bumper_lin_mps
    if kind == CENTER:
        return (-v, 0.0) if elapsed_s < cfg.center_back_s else None
    if kind in (LEFT, RIGHT):
        away = -cfg.turn_radps if kind == LEFT else cfg.turn_radps  # heading turns away
        if elapsed_s < cfg.side_back_s:
            return (-v, 0.0)
        if elapsed_s < cfg.side_back_s + cfg.side_turn_s:
            return (-v, away)
        if elapsed_s < cfg.side_back_s + cfg.side_turn_s + cfg.side_forward_s:
            return (v, 0.0)
        return None
    return None


def finite_or(x: float, default: float | None = None) -> float | None:
    return float(x) if math.isfinite(x) else default
