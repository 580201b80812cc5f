"""Trajectory measures: ATE, t95, time stuck.

- ATE: RMSE of estimated positions against the true ones, both in the map frame (the true
  path is aligned by the known start pose; no further fitting).
- t95: the first time in a coverage series at which coverage ≥ 0.95 (None if never).
- stuck: the robot is stuck while it stays within `radius_m` of where the current span began;
  a span counts once it lasts `min_span_s`. Reports the longest span and the total.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def ate_rmse(est_xy: np.ndarray, true_xy: np.ndarray) -> float:
    if len(est_xy) == 0:
        return 0.0
    d = np.asarray(est_xy, float) - np.asarray(true_xy, float)
    return float(math.sqrt(np.mean(np.sum(d * d, axis=1))))


def t_reach(times_s: Sequence[float], values: Sequence[float], level: float = 0.95) -> float | None:
    for t, v in zip(times_s, values, strict=True):
        if v >= level:
            return float(t)
    return None


def stuck_spans(
    times_s: np.ndarray, xy: np.ndarray, radius_m: float = 0.25, min_span_s: float = 10.0
) -> tuple[float, float]:
    """(longest span, total of spans ≥ min_span_s), seconds."""
    if len(times_s) == 0:
        return 0.0, 0.0
    longest = total = 0.0
    a_t, a_xy = times_s[0], xy[0]
    for t, p in zip(times_s, xy, strict=True):
        if math.hypot(p[0] - a_xy[0], p[1] - a_xy[1]) > radius_m:
            span = t - a_t
            longest = max(longest, span)
            total += span if span >= min_span_s else 0.0
            a_t, a_xy = t, p
    span = times_s[-1] - a_t
    longest = max(longest, span)
    total += span if span >= min_span_s else 0.0
    return float(longest), float(total)
