"""The governor's fault rules: a stop with a reason while the brain cannot trust what it
knows, the near speed while ticks come late, and never a looser command than the governor's."""

from __future__ import annotations

import numpy as np

from mazebot.config import MazebotConfig
from mazebot.mapping.trust import TrustReport
from mazebot.msgs import Observation, Odometry, Pose2D, Twist
from mazebot.safety import GovernorOutput
from mazebot.safety_faults import FaultGuard
from mazebot.sim.laser import scan_from_config

CFG = MazebotConfig()
OK = TrustReport("ok", 0.0)


def obs(t_s: float, bumpers=(False, False, False)) -> Observation:
    scan = scan_from_config(CFG.laser, t_s, np.full(CFG.laser.beams, 3.0))
    return Observation(t_s, Odometry(t_s, Pose2D()), scan, True, bumpers, Pose2D())


def guard() -> FaultGuard:
    return FaultGuard(CFG.recovery, CFG.safety, CFG.contest, CFG.sim)


def gov(v: float = 0.2, state: str = "ok", clearance: float | None = 2.0) -> GovernorOutput:
    return GovernorOutput(Twist(v, 0.3), state, "", {"clearance_scan_m": clearance})


def walk(g: FaultGuard, t0: float, t1: float, **kw) -> GovernorOutput:
    """Tick every 0.1 s from t0 to t1 (inclusive); the last output."""
    out = None
    for t in np.arange(t0, t1 + 1e-9, 0.1):
        out = g.step(gov(), obs(float(t)), float(t), **kw)
    assert out is not None
    return out


def test_an_odometry_fault_stops_for_the_hold_then_releases() -> None:
    g = guard()
    out = g.step(gov(), obs(0.0), 0.0, odom_fault="odometry jumped (0.80 m)")
    assert (out.state, out.twist) == ("odom_jump", Twist())
    assert out.reason == "odometry jumped (0.80 m)"
    assert g.step(gov(), obs(0.1), 0.1).state == "odom_jump"
    assert walk(g, 0.2, CFG.safety.odom_jump_hold_s - 0.1).state == "odom_jump"
    assert walk(g, CFG.safety.odom_jump_hold_s, CFG.safety.odom_jump_hold_s).twist == Twist(
        0.2, 0.3
    )


def test_a_suspect_map_stops_until_it_clears_and_a_lost_map_says_so() -> None:
    g = guard()
    sus = TrustReport("suspect", 0.6, "60 % of the returns ...")
    out = g.step(gov(), obs(0.0), 0.0, trust=sus)
    assert out.state == "map_suspect" and out.twist == Twist()
    assert out.telemetry["map_contradiction"] == 0.6
    lost = g.step(gov(), obs(0.1), 0.1, trust=OK, map_lost="60 % ...: the map is lost")
    assert lost.state == "map_lost" and "started a new map" in lost.reason
    hold = CFG.recovery.map_lost_hold_s
    assert walk(g, 0.2, hold, trust=OK).state == "map_lost"  # held
    assert walk(g, hold + 0.1, hold + 0.2, trust=OK).twist == Twist(0.2, 0.3)


def test_late_ticks_hold_the_near_speed_for_lag_hold_s() -> None:
    g = guard()
    g.step(gov(), obs(0.0), 0.0)
    out = g.step(gov(), obs(0.4), 0.4)  # 0.4 s after the last tick
    cap = CFG.contest.near_speed_mps * (1 - CFG.safety.speed_margin_frac)
    assert out.state == "late_ticks" and out.twist.linear_x == cap
    assert "0.40 s apart" in out.reason
    hold = CFG.recovery.lag_hold_s
    assert walk(g, 0.5, 0.4 + hold - 0.1).state == "late_ticks"
    assert walk(g, 0.4 + hold, 0.4 + hold + 0.1).state == "ok"


def test_a_long_press_with_nothing_ahead_is_named_a_stuck_bumper() -> None:
    g = guard()
    left = (True, False, False)
    first = gov(0.0, "bumper")
    assert g.step(first, obs(0.0, left), 0.0).state == "bumper"
    t = CFG.recovery.bumper_stuck_s
    out = g.step(first, obs(t, left), t)
    assert out.state == "bumper_stuck" and "stuck bumper" in out.reason
    near = gov(0.0, "bumper", clearance=0.1)
    assert g.step(near, obs(t + 0.1, left), t + 0.1).state == "bumper"  # something is there


def test_a_press_still_held_after_moving_away_is_a_stuck_bumper_whatever_is_ahead() -> None:
    g = guard()
    left = (True, False, False)
    near = gov(0.0, "bumper", clearance=0.1)  # a wall ahead: the 2 s rule cannot judge
    at = lambda t, x: Observation(t, Odometry(t, Pose2D(x, 0.0)), None, False, left, Pose2D())  # noqa: E731
    assert g.step(near, at(0.0, 0.0), 0.0).state == "bumper"
    assert g.step(near, at(0.3, -0.03), 0.3).state == "bumper"  # not far yet
    out = g.step(near, at(0.6, -0.06), 0.6)
    assert out.state == "bumper_stuck" and "after moving 0.06 m" in out.reason
    assert g.stuck == left and g.strategy_bumpers(left) == (False, False, False)


def test_never_looser_than_the_governor() -> None:
    g = guard()
    rng = np.random.default_rng(0)
    t = 0.0
    for _ in range(300):
        t += float(rng.choice([0.1, 0.1, 0.1, 0.4]))
        v = float(rng.uniform(-0.25, 0.25))
        trust = TrustReport(str(rng.choice(["ok", "ok", "suspect"])), 0.5, "r")
        fault = "jump" if rng.random() < 0.05 else None
        out = g.step(gov(v), obs(t), t, odom_fault=fault, trust=trust)
        assert abs(out.twist.linear_x) <= abs(v) + 1e-12
    assert g.step(GovernorOutput(Twist(), "time_limit", "x"), obs(t + 0.1), t + 0.1,
                  odom_fault="jump").state == "time_limit"  # fmt: skip


def test_a_bumper_judged_stuck_is_hidden_from_the_strategy_until_it_releases() -> None:
    g = guard()
    left = (True, False, False)
    assert g.strategy_bumpers(left) == left  # not judged yet: the strategy sees the press
    g.step(gov(0.0, "bumper"), obs(0.0, left), 0.0)
    t = CFG.recovery.bumper_stuck_s
    assert g.step(gov(0.0, "bumper"), obs(t, left), t).state == "bumper_stuck"
    assert g.strategy_bumpers(left) == (False, False, False)
    assert g.strategy_bumpers((True, True, False)) == (False, True, False)  # a new press shows
    assert g.strategy_bumpers((False, False, False)) == (False, False, False)  # released
    assert g.strategy_bumpers(left) == left  # a later press is seen again


def test_pose_doubt_holds_the_near_speed_and_says_why() -> None:
    g = guard()
    doubt = TrustReport("doubt", 0.05, "6 returns on mapped free space, 0 through ...", 0.2)
    out = g.step(gov(0.2), obs(0.0), 0.0, trust=doubt)
    cap = CFG.contest.near_speed_mps * (1 - CFG.safety.speed_margin_frac)
    assert out.state == "pose_doubt" and out.twist == Twist(cap, 0.3)
    assert out.reason.startswith("pose trust low: 6 returns") and out.telemetry["map_doubt"] == 0.2
    assert g.step(gov(-0.2), obs(0.1), 0.1, trust=doubt).twist == Twist(-cap, 0.3)
    slow = g.step(gov(0.05), obs(0.2), 0.2, trust=doubt)  # already under: untouched
    assert slow.twist == Twist(0.05, 0.3) and slow.state == "ok"
    assert g.step(gov(0.2), obs(0.3), 0.3, trust=OK).twist == Twist(0.2, 0.3)
