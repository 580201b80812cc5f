"""Row-wise SE(2) algebra on arrays of (x_m, y_m, yaw_rad) rows, yaw wrapped to [−π, π).

The one home of pose composition for the SLAM kernels' Python side (the filter, the offline
runs, the graph back end, the submaps): `compose_rows(p, d)` = p ⊕ d and `relative_rows(a, b)`
= a⁻¹ ⊕ b, row by row, shapes (n, 3) → (n, 3).
"""

from __future__ import annotations

import numpy as np

from mazebot.angles import wrap_angle


def compose_rows(p: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Row-wise p ⊕ d."""
    c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
    out = np.empty_like(p)
    out[:, 0] = p[:, 0] + c * d[:, 0] - s * d[:, 1]
    out[:, 1] = p[:, 1] + s * d[:, 0] + c * d[:, 1]
    out[:, 2] = wrap_angle(p[:, 2] + d[:, 2])
    return out


def relative_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a⁻¹ ⊕ b."""
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    out = np.empty_like(a)
    out[:, 0] = c * dx + s * dy
    out[:, 1] = -s * dx + c * dy
    out[:, 2] = wrap_angle(b[:, 2] - a[:, 2])
    return out


def compose_one(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a ⊕ b for single (3,) poses."""
    return compose_rows(a[None], b[None])[0]


def relative_one(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a⁻¹ ⊕ b for single (3,) poses."""
    return relative_rows(a[None], b[None])[0]
