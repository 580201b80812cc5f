"""The Brain without a strategy: an outside command, filtered by the governor as a strategy's."""

from __future__ import annotations

import numpy as np
import pytest

from mazebot.brain import Brain
from mazebot.config import MazebotConfig
from mazebot.msgs import Odometry, Pose2D, Twist
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()


def sensed_brain() -> Brain:
    brain = Brain(CFG, None, "odom", seed=1)
    assert brain.strategy is None
    scan = scan_from_config(CFG.laser, 0.0, np.full(CFG.laser.beams, 3.0))
    brain.sense(Odometry(0.0, Pose2D()), scan)
    return brain


def test_the_command_stands_in_for_the_strategy_and_the_governor_filters_it() -> None:
    brain = sensed_brain()
    d = brain.decide(0.0, Odometry(0.0, Pose2D()), (False, False, False), command=Twist(0.7, 0.3))
    assert d.output.twist == Twist(0.7, 0.3)
    assert d.governor.state == "limited" and 0 < d.twist.linear_x < CFG.contest.max_speed_mps
    assert d.twist.angular_z == pytest.approx(0.3)
    d = brain.decide(0.1, Odometry(0.1, Pose2D()), (False, True, False), command=Twist(0.2, 0.0))
    assert d.governor.state == "bumper" and d.twist.linear_x <= 0.0


def test_without_a_strategy_a_command_is_needed() -> None:
    with pytest.raises(ValueError, match="needs the command"):
        sensed_brain().decide(0.0, Odometry(0.0, Pose2D()), (False, False, False))
