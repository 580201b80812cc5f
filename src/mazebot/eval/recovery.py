"""How a run came back from its faults: robot time from each fault's end until the base moves.

Pure functions of the fault schedule (`FaultSchedule.as_list()` rows) and the trajectory's
true velocities. A fault is judged only when it is *isolated*: no other fault (the run-long
veer aside) is active at its end or starts within `window_s` after it, and the run goes on for
at least `window_s` more — otherwise the delay belongs to the next fault or to the run's end.
The base "moves" at a true speed ≥ `MOVE_V_MPS` or a yaw rate ≥ `MOVE_W_RADPS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

MOVE_V_MPS = 0.02
MOVE_W_RADPS = 0.1


def recovery_delays(
    schedule: Sequence[dict[str, Any]],
    t_s: np.ndarray,
    v_mps: np.ndarray,
    w_radps: np.ndarray,
    end_s: float,
    window_s: float = 5.0,
) -> list[float]:
    """Seconds from each isolated fault's end to the first tick the base moves (or to the end
    of the run, if it never does)."""
    spans = [
        (float(e["start_s"]), float(e["start_s"]) + float(e["duration_s"]))
        for e in schedule
        if e["kind"] != "veer"
    ]
    moving = (np.abs(v_mps) >= MOVE_V_MPS) | (np.abs(w_radps) >= MOVE_W_RADPS)
    out: list[float] = []
    for i, (_, end) in enumerate(spans):
        if end + window_s > end_s:
            continue
        if any(j != i and a <= end + window_s and b >= end for j, (a, b) in enumerate(spans)):
            continue
        after = np.nonzero((t_s >= end - 1e-9) & moving)[0]
        out.append(float(t_s[after[0]] - end) if len(after) else end_s - end)
    return out
