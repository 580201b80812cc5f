"""The gyro's heading bias, learnt from the live filter, taken out of the odometry it is given.

A Kobuki's heading comes from a gyro: accurate over a few seconds, but its slow bias (a constant
rate error, rad/s) turns the whole odometry frame. The particle filter corrects the heading scan
by scan; averaged over a minute or two its corrections are that bias. `HeadingBias` fits the
rate of the gap between the odometry's heading and the filter's (a linear fit of the gap against
time, old samples forgotten with time constant `window_s`) and `correct` composes every
odometry increment with its heading change less bias × elapsed time, so the filter's motion
prior no longer drifts (`restart_fit` forgets the samples, not the rate, after a
relocalisation). Until `min_span_s` of samples are in, or with `window_s` 0, the
odometry passes unchanged; the estimate never exceeds `max_radps`.

If the scans cannot correct the heading, the filter follows the corrected odometry, the gap
grows at the applied rate and the estimate holds: the loop has no gain without scan evidence.
Pure: time arrives with every call; no I/O.
"""

from __future__ import annotations

import math

from mazebot.angles import wrap_angle
from mazebot.msgs import Pose2D


class HeadingBias:
    """Bias estimate and the corrected odometry stream; one per run."""

    def __init__(self, window_s: float, min_span_s: float, max_radps: float) -> None:
        self.window_s = window_s
        self.min_span_s = min_span_s
        self.max_radps = max_radps
        self.rate_radps = 0.0
        self._raw: Pose2D | None = None  # last raw odometry pose seen
        self._out: Pose2D | None = None  # its corrected counterpart
        self._t_s: float | None = None
        self._t0_s: float | None = None
        self._gap: float | None = None  # unwrapped raw-odometry minus filter heading, rad
        self._last_t = 0.0  # time of the last sample, s
        self._sums = [0.0] * 5  # decayed Σw, Σw·t, Σw·g, Σw·t², Σw·t·g

    def correct(self, raw: Pose2D, t_s: float) -> Pose2D:
        """The odometry pose with the bias learnt so far taken out of every increment since the
        first call (exactly `raw` when off)."""
        if self.window_s <= 0.0:
            return raw
        if self._raw is None or self._out is None or self._t_s is None:
            self._raw, self._out, self._t_s = raw, raw, t_s
            return raw
        d = raw.relative_to(self._raw)
        dt = t_s - self._t_s  # < 0 for odometry older than the last (the ROS node's scans)
        d = Pose2D(d.x_m, d.y_m, d.yaw_rad - self.rate_radps * dt)
        self._raw, self._t_s = raw, t_s
        self._out = self._out.compose(d)
        self._out = Pose2D(self._out.x_m, self._out.y_m, wrap_angle(self._out.yaw_rad))
        return self._out

    def restart_fit(self) -> None:
        """Forget the fit's samples, keep the rate: after a relocalisation the filter's heading
        jumps, and the step must not read as a bias."""
        self._gap = None
        self._t0_s = None
        self._sums = [0.0] * 5

    def observe(self, raw_yaw_rad: float, filter_yaw_rad: float, t_s: float) -> None:
        """One sample: the raw odometry's heading and the filter's, at time `t_s`."""
        if self.window_s <= 0.0:
            return
        g = wrap_angle(raw_yaw_rad - filter_yaw_rad)
        if self._gap is not None:
            g = self._gap + wrap_angle(g - self._gap)  # unwrap against the last sample
        if self._t0_s is None:
            self._t0_s = t_s
        prev_t = self._last_t if self._gap is not None else t_s
        self._gap, self._last_t = g, t_s
        decay = math.exp(-max(t_s - prev_t, 0.0) / self.window_s)
        t = t_s - self._t0_s
        s = self._sums
        s[0] = s[0] * decay + 1.0
        s[1] = s[1] * decay + t
        s[2] = s[2] * decay + g
        s[3] = s[3] * decay + t * t
        s[4] = s[4] * decay + t * g
        if t < self.min_span_s:
            return
        den = s[0] * s[3] - s[1] * s[1]
        if den <= 1e-12:
            return
        slope = (s[0] * s[4] - s[1] * s[2]) / den
        self.rate_radps = max(-self.max_radps, min(self.max_radps, slope))
