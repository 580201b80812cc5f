"""The planners' Dijkstra kernel (`mazebot.explore.dijkstra`)."""

from __future__ import annotations

import numpy as np

from mazebot.explore.dijkstra import dijkstra, dijkstra_within


def test_dijkstra_within_a_limit_is_exact_inside_it_and_above_it_outside() -> None:
    rng = np.random.default_rng(3)
    cost = rng.uniform(0.5, 2.0, (40, 50))
    cost[rng.uniform(size=cost.shape) < 0.15] = np.inf
    cost[20, 25] = 1.0
    full, _ = dijkstra(cost, 20, 25)
    part, _ = dijkstra_within(cost, 20, 25, 12.0)
    inside = full <= 12.0
    assert inside.sum() > 50 and (~inside & np.isfinite(full)).sum() > 50
    assert np.array_equal(part[inside], full[inside])
    assert np.all(part[~inside] > 12.0)
