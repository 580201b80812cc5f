"""What the contest's speed rule itself allows: the rule-aware lower bound and route speed.

The rule (our reading, as the simulator checks it): |v| ≤ `near_speed_mps` (0.1) while the
robot's edge is within `near_distance_m` (0.25 m) of the true geometry, `max_speed_mps` (0.25)
elsewhere. Two figures put a run's numbers beside what the rule leaves possible:

- `rule_lower_bound`: the lower bound of `mazebot.eval.explorable` with travel *time* instead
  of distance — every step of the path costs its length over the speed the rule allows at its
  cells (0.25 m/s only where the centre clears every surface by radius + 0.25 m), still with a
  360° sensor, free rotation and no acceleration. No strategy that obeys the rule can have seen
  95 % sooner (up to the raster's 0.05 m).
- `rule_route_speed_mps`: the mean speed a robot would have had driving the route actually
  driven at the rule's cap everywhere (distance over the sum of distance / cap), so that a run's
  measured mean speed can be split into what the rule costs and what the strategy does.

Pure numpy, no I/O.
"""

from __future__ import annotations

import numpy as np

from mazebot.eval.explorable import Explorable, LowerBound, bound_of, first_view_s, travel_time_s


def allowed_speed_mps(
    edge_m: np.ndarray, near_distance_m: float, near_speed_mps: float, max_speed_mps: float
) -> np.ndarray:
    """The rule's cap where the robot's edge clears the nearest surface by `edge_m`."""
    return np.where(np.asarray(edge_m) < near_distance_m, near_speed_mps, max_speed_mps)


def rule_lower_bound(
    ex: Explorable,
    sd_m: np.ndarray,
    res_m: float,
    radius_m: float,
    near_distance_m: float,
    near_speed_mps: float,
    max_speed_mps: float,
) -> LowerBound:
    """t95 / t99 / t100 of the explorable cells' first views in seconds at the rule's speed
    (`speed_mps` of the result: the top speed, the rule's near speed applying near walls)."""
    cap = allowed_speed_mps(sd_m - radius_m, near_distance_m, near_speed_mps, max_speed_mps)
    first = first_view_s(ex, travel_time_s(ex, 1.0 / cap, res_m), res_m)
    return bound_of(first[ex.counted], max_speed_mps)


def rule_route_speed_mps(step_m: np.ndarray, edge_m: np.ndarray, cap_args: tuple) -> float:
    """Distance over the time the same steps take at the rule's cap at each (`edge_m`: the
    edge's clearance where the step was taken; `cap_args`: near distance, near and top speed).
    0 when nothing was driven."""
    step = np.abs(np.asarray(step_m, dtype=float))
    total = float(step.sum())
    if total <= 0.0:
        return 0.0
    return total / float(np.sum(step / allowed_speed_mps(edge_m, *cap_args)))
