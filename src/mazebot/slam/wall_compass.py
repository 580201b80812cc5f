"""A heading measurement from straight walls, for the live filter.

Scan matching corrects the heading against the map, but the map is drawn with the same heading:
where the walls in view are new or seen end-on (the next turn of a spiral, a long corridor seen
along its length), the filter's heading follows the gyro's walk and the error is drawn into the
map and kept. Mazes and buildings are made of straight walls at a few directions, most of them
at right angles to each other. `WallCompass` learns that direction (modulo 90°) from the first
scans, when the map frame's heading is still exact (the map frame is the start pose), and then
reads, from each processed scan, the heading at which the straight walls in view lie on it: an
absolute heading measurement (`heading`), which the filter folds into each particle's heading
prior with its own σ (`ParticleFilter.step(..., heading=...)`). The scan matcher still decides.

Guarantees:
* only straight pieces count: runs of consecutive returns `PIECE_M` long (end to end) whose
  perpendicular RMS is under `MAX_RMS_M` and whose middle third bows less than `MAX_BOW_M` from
  the line (corners, cylinders and clutter are skipped);
* the reference is judged once, on the pieces of the first `REFERENCE_S` of scans (the first
  look around; later, up to `GIVE_UP_S`, once `REFERENCE_SUPPORT_M` of pieces are in): it is set
  only if at least `min_agree` of their length lies within two `kernel_rad` of one direction
  modulo 90°, and it is their mode (`_centre`); otherwise the compass stays off for the run (a
  world of walls at all angles gives no reference, and nothing changes);
* a scan reads a heading only when at least `min_support_m` of pieces lie within `window_rad`
  of the reference at the predicted heading and as much within two `kernel_rad` of their mode
  (walls at other angles, such as a box at 30°, are outside and ignored; one a few kernels off,
  such as a box at 2.6°, barely moves the mode); the reading is never further than
  `window_rad` from the predicted heading;
* `sigma_rad` 0 switches it off. Pure: time arrives with every scan; no I/O.
"""

from __future__ import annotations

import math

import numpy as np

from mazebot.angles import wrap_angle
from mazebot.msgs import LaserScan

PIECE_M = 0.25  # length of a straight piece, m
MAX_GAP_M = 0.05  # consecutive returns further apart than this split a run, m
MAX_RMS_M = 0.015  # a piece's perpendicular RMS above this is not a straight wall, m
MAX_BOW_M = 0.008  # nor one whose middle third lies this far off its outer thirds (arc, corner), m
REFERENCE_S = 5.0  # the reference is learnt from the scans of this long after the first, s
REFERENCE_SUPPORT_M = 5.0  # ... once they hold this much straight wall, m
GIVE_UP_S = 15.0  # no such support by then: off, s
MEAN_SHIFT_STEPS = 8


def fold(a_rad: np.ndarray | float) -> np.ndarray | float:
    """An angle modulo 90°, in [-45°, 45°)."""
    return wrap_angle(4.0 * np.asarray(a_rad)) / 4.0


def straight_pieces(scan: LaserScan) -> tuple[np.ndarray, np.ndarray]:
    """Directions (rad, laser frame, modulo 180°) and lengths (m) of the scan's straight pieces."""
    r = np.asarray(scan.ranges, dtype=float)
    a = scan.angles_rad
    ok = np.isfinite(r) & (r >= scan.range_min) & (r <= scan.range_max)
    if ok.sum() < 3:
        return np.empty(0), np.empty(0)
    x, y = (r * np.cos(a))[ok], (r * np.sin(a))[ok]
    step = np.hypot(np.diff(x), np.diff(y))
    breaks = np.flatnonzero(step > MAX_GAP_M) + 1
    dirs, lens = [], []
    for lo, hi in zip(np.r_[0, breaks], np.r_[breaks, x.size], strict=True):
        start = lo
        while hi - start >= 3:  # pieces PIECE_M long, end to end (chords: noise adds no length)
            far = np.hypot(x[start:hi] - x[start], y[start:hi] - y[start]) >= PIECE_M
            if not far.any():
                break
            end = start + int(np.argmax(far))
            if end - start >= 3:
                d = _fit(x[start : end + 1], y[start : end + 1])
                if d is not None:
                    dirs.append(d)
                    lens.append(math.hypot(x[end] - x[start], y[end] - y[start]))
            start = end
    return np.asarray(dirs), np.asarray(lens)


def _centre(
    err: np.ndarray, w: np.ndarray, window_rad: float, kernel_rad: float, min_support_m: float,
    edge: bool = True,
) -> float | None:  # fmt: skip
    """The mode of the errors within `window_rad` of 0: mean shift with a Gaussian kernel of
    σ `kernel_rad` from their weighted median (a second direction a few kernels away, such as
    a box turned 2.6°, barely moves it); None with less than `min_support_m` of length in the
    window or within two kernels of the mode, or (`edge`) with the mode within two kernels of
    the window's edge."""
    near = np.abs(err) <= window_rad
    if not near.any() or w[near].sum() < min_support_m:
        return None
    e, v = err[near], w[near]
    m = _weighted_median(e, v)
    for _ in range(MEAN_SHIFT_STEPS):
        k = v * np.exp(-0.5 * ((e - m) / kernel_rad) ** 2)
        m = float(k @ e / k.sum())
    if v[np.abs(e - m) <= 2.0 * kernel_rad].sum() < max(min_support_m, 1e-9):
        return None
    if edge and abs(m) > window_rad - 2.0 * kernel_rad:
        return None  # a mode at the window's edge: the pieces beyond it were cut off
    return m


def _weighted_median(x: np.ndarray, w: np.ndarray) -> float:
    order = np.argsort(x)
    c = np.cumsum(w[order])
    return float(x[order][np.searchsorted(c, 0.5 * c[-1])])


def _fit(px: np.ndarray, py: np.ndarray) -> float | None:
    """The direction of the points' principal axis, or None when they are not on a line."""
    dx, dy = px - px.mean(), py - py.mean()
    sxx, syy, sxy = float(dx @ dx), float(dy @ dy), float(dx @ dy)
    theta = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    perp = -dx * math.sin(theta) + dy * math.cos(theta)
    if math.sqrt(float(perp @ perp) / px.size) > MAX_RMS_M:
        return None
    third = px.size // 3
    middle = perp[third : px.size - third].mean()
    ends = np.r_[perp[:third], perp[px.size - third :]].mean()
    if abs(middle - ends) > MAX_BOW_M:
        return None
    return theta


class WallCompass:
    """The wall direction learnt from the first scans, and each later scan's heading reading."""

    def __init__(
        self, sigma_rad: float, window_rad: float, kernel_rad: float, min_support_m: float,
        min_agree: float,
    ) -> None:  # fmt: skip
        self.sigma_rad, self.window_rad, self.kernel_rad = sigma_rad, window_rad, kernel_rad
        self.min_support_m, self.min_agree = min_support_m, min_agree
        self.reference_rad: float | None = None  # wall direction in the map frame, mod 90°
        self.off = sigma_rad <= 0.0  # switched off, or no reference could be set
        self.error_rad: float | None = None  # the last reading less the predicted heading
        self.readings = 0
        self._t0_s: float | None = None
        self._learn: list[tuple[np.ndarray, np.ndarray]] = []

    def heading(self, scan: LaserScan, predicted_yaw_rad: float) -> float | None:
        """The heading at which this scan's straight walls lie on the reference, near the
        predicted one; None before the reference, or with too little wall in view."""
        self.error_rad = None
        if self.off or self.reference_rad is None:
            return None
        dirs, lens = straight_pieces(scan)
        if not dirs.size:
            return None
        err = fold(dirs + predicted_yaw_rad - self.reference_rad)
        error = _centre(err, lens, self.window_rad, self.kernel_rad, self.min_support_m)
        if error is None:
            return None
        self.error_rad = error
        self.readings += 1
        return float(wrap_angle(predicted_yaw_rad - self.error_rad))

    def learn(self, scan: LaserScan, yaw_rad: float) -> None:
        """Until the reference is set: one processed scan and the filter's heading after it."""
        if self.off or self.reference_rad is not None:
            return
        t_s = scan.stamp_s
        if self._t0_s is None:
            self._t0_s = t_s
        dirs, lens = straight_pieces(scan)
        self._learn.append((fold(dirs + yaw_rad) if dirs.size else dirs, lens))
        elapsed = t_s - self._t0_s
        if elapsed < REFERENCE_S:
            return  # the first look: every direction in view before deciding
        a = np.concatenate([f for f, _ in self._learn])
        w = np.concatenate([x for _, x in self._learn])
        if w.sum() < REFERENCE_SUPPORT_M:
            if elapsed > GIVE_UP_S:
                self.off, self._learn = True, []
            return
        # the direction (mod 90°) with the most wall length within two kernels of it
        agree = np.abs(fold(a[None, :] - a[:, None])) <= 2.0 * self.kernel_rad
        best = int(np.argmax(agree @ w))
        if w[agree[best]].sum() / w.sum() < self.min_agree:
            self.off, self._learn = True, []
            return
        offset = _centre(fold(a - a[best]), w, 2.0 * self.kernel_rad, self.kernel_rad, 0.0, False)
        self.reference_rad = float(fold(a[best] + (offset or 0.0)))
        self._learn = []
