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


def test_a_blocked_motion_reaches_the_strategy_as_the_bumper_that_would_close() -> None:
    """The governor stops the robot short of a remembered contact; on the next tick the strategy
    sees that bumper pressed, so its own bump handling backs it away (no deadlock)."""
    from mazebot.explore.base import StrategyOutput

    class Pushy:  # always wants to drive straight on, and notes what its bumpers say
        name = "pushy"

        def __init__(self) -> None:
            self.seen: list[tuple[bool, bool, bool]] = []

        def reset(self, rng: object) -> None: ...

        def step(self, obs, grid, t_s):  # type: ignore[no-untyped-def]
            self.seen.append(obs.bumpers)
            return StrategyOutput(Twist(0.05, 0.0), "exploring")

    brain = Brain(CFG, "wander", "odom", seed=1)
    pushy = Pushy()
    brain.strategy = pushy  # type: ignore[assignment]
    r = np.full(CFG.laser.beams, 3.0)
    r[200:440] = np.nan  # something too close to see, straight ahead
    states = []
    for k, pressed in enumerate([True, False, False, False]):
        t = 0.1 * k
        brain.sense(Odometry(t, Pose2D()), scan_from_config(CFG.laser, t, r))
        d = brain.decide(t, Odometry(t, Pose2D()), (False, pressed, False))
        states.append((d.governor.state, d.twist.linear_x))
    assert states[0][0] == "bumper"
    assert all(s == ("blocked", 0.0) for s in states[1:])  # released: still not into it
    # the press; released; then, from the tick after the first block, the governor's word
    press, free = (False, True, False), (False, False, False)
    assert pushy.seen == [press, free, press, press]


@pytest.mark.parametrize(("strategy", "blocking"), [("grid", False), ("nbv", True), ("wall", True)])
def test_only_a_strategy_that_navigates_by_its_bumpers_runs_without_the_blocked_rule(
    strategy: str, blocking: bool
) -> None:
    assert Brain(CFG, strategy, "odom", seed=1).governor.blocking is blocking


def _wall_scan(t_s: float, range_m: float = 1.0):  # type: ignore[no-untyped-def]
    return scan_from_config(CFG.laser, t_s, np.full(CFG.laser.beams, range_m))


@pytest.mark.parametrize("strategy", ["nbv", "wander"])
def test_a_strategy_that_asks_queries_the_brains_one_obstacle_memory(strategy: str) -> None:
    """The Brain hands its governor's memory over (`UsesMemory`); what the governor observed
    is what the strategy's query finds, and a map lost (the strategy reset) keeps it."""
    from mazebot.explore.base import UsesMemory
    from mazebot.obstacle_memory import Motion

    brain = Brain(CFG, strategy, "odom", seed=1)
    assert isinstance(brain.strategy, UsesMemory)
    held = brain.strategy.guard.memory if strategy == "nbv" else brain.strategy.memory
    assert held is brain.governor.memory
    for k in range(3):
        t = 0.1 * k
        brain.sense(Odometry(t, Pose2D()), _wall_scan(t))
        brain.decide(t, Odometry(t, Pose2D()), (False, False, False))
    ahead = Motion(0.0, 0.0, 0.0, 0.5, 0.0, 4)
    assert held.returns_nearest_along(ahead, 0.3, 20.0, 1.0) < 0.6  # the wall 1 m ahead
    brain._lose_map(0.3, "test")  # the strategy restarts; the memory is the run's
    assert held is brain.governor.memory and held.returns_nearest_along(ahead, 0.3, 20.0, 1.0) < 0.6
    brain.governor.reset()  # cleared in place, never replaced
    assert held is brain.governor.memory
    assert held.returns_nearest_along(ahead, 0.3, 20.0, 1.0) == float("inf")


@pytest.mark.parametrize("strategy", ["nbv", "explore_lite", "wall"])
def test_the_planning_strategies_plan_round_the_one_memorys_bump_layer(strategy: str) -> None:
    """No bump list of their own: a press folded into the governor's memory is in the
    strategy's view (map frame) on the same tick; a new map forgets the strategy's copies and
    keeps the governor's (odometry frame)."""
    from mazebot.contacts import PRESSED

    brain = Brain(CFG, strategy, "odom", seed=1)
    view = brain.strategy.contacts  # type: ignore[union-attr]
    assert view.layer is brain.governor.memory.contacts and not view.owns_layer
    for k, pressed in enumerate([False, True]):
        t = 0.1 * k
        brain.sense(Odometry(t, Pose2D()), _wall_scan(t))
        d = brain.decide(t, Odometry(t, Pose2D()), (False, pressed, False))
    assert d.output.status == "bumper" and len(view) == 3
    assert view.array()[1] == pytest.approx([CFG.robot.radius_m + 0.02, 0.0])
    brain._lose_map(0.1, "test")
    brain.decide(0.2, Odometry(0.2, Pose2D()), (False, False, False))
    assert len(view) == 0 and len(brain.governor.memory.contacts.array(PRESSED)) == 3


def test_a_blocked_press_is_the_strategys_contact_not_the_governors() -> None:
    """The press the Brain shows for the governor's `blocked` is remembered for the strategy
    (it plans round it), not for the governor (which blocks on real presses only)."""
    from mazebot.contacts import PRESSED, SHOWN

    brain = Brain(CFG, "nbv", "odom", seed=1)
    brain._blocked = 1  # the governor stopped it short on the last tick
    brain.sense(Odometry(0.0, Pose2D()), _wall_scan(0.0))
    brain.decide(0.0, Odometry(0.0, Pose2D()), (False, False, False))
    layer = brain.governor.memory.contacts
    assert len(layer.array(SHOWN)) == 3 and len(layer.array(PRESSED)) == 0


def test_a_strategy_without_the_hook_is_handed_nothing() -> None:
    from mazebot.explore.base import UsesMemory

    brain = Brain(CFG, "grid", "odom", seed=1)  # the report's algorithm: its own bump handling
    assert not isinstance(brain.strategy, UsesMemory)


def test_the_ros_node_and_the_gym_build_the_brain_that_hands_the_memory_over() -> None:
    """The ROS node's brain hands its memory to the strategy; the gym's Brain has no strategy
    (the action is the command), and its governor fills the one memory all the same."""
    from types import SimpleNamespace

    import gymnasium as gym

    import mazebot.gym  # noqa: F401 (registers the environments)
    from mazebot.ros.explorer_node import ExplorerNode

    fake = SimpleNamespace(config=CFG, s=SimpleNamespace(strategy="nbv", mapper="odom", seed=1))
    brain = ExplorerNode._make_brain(fake, Pose2D(CFG.laser.mount_x_m, 0.0, 0.0))  # type: ignore[arg-type]
    assert brain.strategy.guard.memory is brain.governor.memory  # type: ignore[union-attr]
    assert not brain.strategy.guard.owns_memory  # type: ignore[union-attr]
    env = gym.make("mazebot/Explore-v0")
    env.reset(seed=1)
    env.step(np.zeros(2, dtype=np.float32))
    mem = env.unwrapped.brain.governor.memory
    assert len(mem.scans.t[np.isfinite(mem.scans.t)]) > 0
    env.close()


def test_one_split_of_the_seed_for_simulator_brain_and_faults() -> None:
    """`seed_streams` is the one split (the run loop takes the faults' streams from it too):
    the first three are the children `SeedSequence(seed).spawn(3)` gave before the faults'."""
    from mazebot.brain import seed_streams

    s = seed_streams(7)
    old = [np.random.default_rng(c).random() for c in np.random.SeedSequence(7).spawn(5)]
    got = [g.random() for g in (s.sim, s.mapper, s.strategy, s.fault_schedule, s.fault_injector)]
    assert got == old
    assert len(set(got)) == 5


def test_the_governor_places_a_scan_at_the_odometry_it_was_taken_at() -> None:
    """On a robot the scan is sensed with the odometry at its stamp, then the tick decides on a
    newer odometry (`mazebot.ros.odom_at_stamp`): the remembered returns stay where the scan saw
    them, not shifted along with the robot's last 2 cm."""
    from mazebot.obstacle_memory import Motion

    ahead = Motion(0.0, 0.0, 0.0, 0.3, 0.0, 6)  # short of the wall

    def wall_from_origin(later: Pose2D) -> float:
        brain = Brain(CFG, "nbv", "odom", seed=1)
        brain.sense(Odometry(0.0, Pose2D()), _wall_scan(0.0))
        brain.sense(Odometry(0.1, later), None)
        d = brain.decide(0.1, Odometry(0.1, later), (False, False, False))
        assert d.obs.scan_pose == Pose2D()
        assert d.obs.odom.pose == later
        return brain.governor.memory.returns_nearest_along(ahead, 0.1, 20.0, 3.0)

    same = wall_from_origin(Pose2D())
    assert 0.5 < same < 0.8
    assert wall_from_origin(Pose2D(0.02, 0.0, 0.0)) == pytest.approx(same, abs=1e-9)
