"""Every strategy, closed loop in the simulator under the safety governor: the contest rules
hold (no speed-rule violation, no penetration) and the robot explores."""

from __future__ import annotations

import pytest

from mazebot.plugins import strategy_names
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world


@pytest.mark.parametrize("strategy", strategy_names())
def test_strategy_keeps_the_rules_and_makes_progress(strategy: str) -> None:
    r = run_episode(RunSpec(random_world(11), strategy=strategy, mapper="odom", seed=11, time_s=90))
    m = r.measures
    assert m["violations"] == 0
    assert m["max_penetration_m"] == 0.0
    assert m["distance_m"] > 1.0
    assert m["coverage"] > 0.2


def test_frontier_maps_most_of_a_contest_maze_well_within_the_limit() -> None:
    r = run_episode(RunSpec(random_world(8), strategy="frontier", mapper="truth", seed=8))
    assert r.measures["coverage"] > 0.9
    assert r.measures["t95_s"] is not None and r.measures["t95_s"] < 400
    assert r.measures["violations"] == 0
