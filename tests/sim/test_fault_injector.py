"""The fault injector: what the brain senses changes as scheduled; the truth never does."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazebot.config import MazebotConfig
from mazebot.msgs import BumperEvent, Pose2D, Twist
from mazebot.plugins import simulator_sections
from mazebot.sim import Simulator
from mazebot.sim.fault_injector import KIDNAP_CLEARANCE_M, FaultInjector
from mazebot.sim.faults import FaultEvent, FaultSchedule
from mazebot.world.model import Box, World

CFG = MazebotConfig.model_validate(
    {"laser": {"noise_sigma_m": 0.0}, "odometry": {"encoder_noise_frac": 0.0}}
)
# an open arena, a wall 2 m ahead of the start (the laser sees 1.91 m)
WORLD = World(5.0, 5.0, (Box(3.05, 2.5, 0.1, 4.0),), Pose2D(1.0, 2.5, 0.0), "test")


def inject(*events: FaultEvent, seed: int = 0) -> tuple[Simulator, FaultInjector]:
    sim = Simulator(WORLD, simulator_sections(CFG), np.random.default_rng(seed))
    sim.reset()
    return sim, FaultInjector(FaultSchedule("test", events), sim, np.random.default_rng(seed))


def run(sim: Simulator, inj: FaultInjector, ticks: int, cmd: Twist | None = Twist()) -> list:
    out = []
    for _ in range(ticks):
        raw = sim.step(cmd)
        out.append((raw, inj.sense(raw)))
    return out


def test_no_faults_passes_every_step_through_unchanged() -> None:
    sim, inj = inject()
    for raw, seen in run(sim, inj, 20, Twist(0.2, 0.0)):
        assert seen == [raw]


def test_dropout_withholds_scans_only_while_it_lasts() -> None:
    sim, inj = inject(FaultEvent("dropout", 0.5, 1.0))
    steps = run(sim, inj, 25)
    scans = [(raw.t_s, raw.scan is not None, seen[0].scan is not None) for raw, seen in steps]
    assert all(not got for t, had, got in scans if 0.5 <= t < 1.5 - 1e-9 and had)
    assert all(got == had for t, had, got in scans if t < 0.5 - 1e-9 or t >= 1.5)
    kinds = [(n["phase"], n["t_s"]) for n in inj.log]
    assert kinds == [("start", 0.5), ("end", 1.5)]


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_a_burst_covers_its_block_of_beams(value: float) -> None:
    sim, inj = inject(FaultEvent("nan_burst", 0.0, 1.0, from_frac=0.25, to_frac=0.5, value=value))
    raw, seen = run(sim, inj, 1)[0]
    r, true = seen[0].scan.ranges, raw.scan.ranges
    n = len(r)
    block = r[n // 4 : n // 2]
    assert (np.isnan(block) if math.isnan(value) else np.isinf(block)).all()
    np.testing.assert_array_equal(r[: n // 4], true[: n // 4])
    np.testing.assert_array_equal(r[n // 2 :], true[n // 2 :])


def test_a_ghost_is_a_small_disc_in_front_and_only_while_it_lasts() -> None:
    sim, inj = inject(FaultEvent("ghost", 0.1, 0.5, range_m=1.0, bearing_rad=0.0, radius_m=0.05))
    steps = run(sim, inj, 10)
    raw, seen = steps[0]
    r = seen[0].scan.ranges
    hit = np.nonzero(r < 1.5)[0]
    assert 10 < len(hit) < 120  # a 0.1 m disc at 1 m spans ≈ 0.1 rad of the 1.05 rad scan
    assert np.nanmin(r) == pytest.approx(0.95, abs=0.01)
    assert abs(hit.mean() - len(r) / 2) < 10  # dead ahead
    assert np.all(np.isfinite(raw.scan.ranges) & (raw.scan.ranges > 1.8))  # the truth: the wall
    after = [s for raw, seen in steps if raw.t_s >= 0.6 for s in seen if s.scan is not None]
    assert after and all(np.nanmin(s.scan.ranges) > 1.8 for s in after)


def test_odometry_jumps_and_resets_while_the_truth_does_not() -> None:
    jump = FaultEvent("odom_jump", 0.5, dx_m=0.6, dy_m=-0.2, dyaw_rad=0.3)
    sim, inj = inject(jump, FaultEvent("odom_reset", 1.5))
    steps = run(sim, inj, 20, Twist(0.1, 0.0))
    by_t = {round(raw.t_s, 1): (raw, seen[0]) for raw, seen in steps}
    raw, seen = by_t[0.5]
    expect = Pose2D(0.6, -0.2, 0.3).compose(raw.odom.pose)
    assert seen.odom.pose.x_m == pytest.approx(expect.x_m)
    assert seen.odom.pose.yaw_rad == pytest.approx(expect.yaw_rad)
    assert raw.true_pose.x_m == pytest.approx(1.0 + raw.odom.pose.x_m, abs=0.01)
    raw, seen = by_t[1.5]
    assert (seen.odom.pose.x_m, seen.odom.pose.y_m) == pytest.approx((0.0, 0.0), abs=1e-9)
    raw2, seen2 = by_t[2.0]
    assert seen2.odom.pose.x_m == pytest.approx(raw2.odom.pose.x_m - raw.odom.pose.x_m, abs=1e-6)


def test_a_stuck_bumper_is_pressed_for_its_duration_with_nothing_there() -> None:
    sim, inj = inject(FaultEvent("stuck_bumper", 0.3, 1.0, bumper=BumperEvent.LEFT))
    steps = run(sim, inj, 20)
    pressed = [raw.t_s for raw, seen in steps if seen[0].bumpers[0]]
    assert pressed[0] == pytest.approx(0.3) and pressed[-1] == pytest.approx(1.2)
    events = [(e.bumper, e.state) for _, seen in steps for e in seen[0].bumper_events]
    assert events == [(0, BumperEvent.PRESSED), (0, BumperEvent.RELEASED)]
    assert not any(any(raw.bumpers) or raw.bumper_events for raw, _ in steps)


def test_a_kidnap_moves_the_robot_to_a_free_place_unseen_by_odometry() -> None:
    sim, inj = inject(FaultEvent("kidnap", 0.2, distance_m=0.8, direction_rad=math.pi / 2,
                                 turn_rad=0.4))  # fmt: skip
    steps = run(sim, inj, 5)
    raw_after = steps[-1][0]
    assert raw_after.true_pose.y_m == pytest.approx(2.5 + 0.8, abs=1e-6)
    assert raw_after.true_pose.yaw_rad == pytest.approx(0.4, abs=1e-6)
    assert math.hypot(raw_after.odom.pose.x_m, raw_after.odom.pose.y_m) < 1e-6
    assert "put down 0.80 m away" in inj.log[0]["what"]


def test_a_kidnap_toward_a_wall_lands_elsewhere_clear_of_it() -> None:
    sim, inj = inject(FaultEvent("kidnap", 0.1, distance_m=1.0, direction_rad=math.pi))
    run(sim, inj, 3)  # 1 m behind the start is the arena wall (x = 0)
    assert (
        sim.geometry.distance(sim.pose.x_m, sim.pose.y_m) >= CFG.robot.radius_m + KIDNAP_CLEARANCE_M
    )


def test_lag_delivers_in_bunches_every_k_ticks_and_nothing_is_lost() -> None:
    sim, inj = inject(FaultEvent("lag", 0.45, 1.0, bunch_ticks=3))
    steps = run(sim, inj, 20)
    sizes = [len(seen) for _, seen in steps]
    # the spell starts at 0.5 s (tick 5): then every third tick brings three steps at once
    assert sizes[:5] == [1] * 5
    assert sizes[5:14] == [0, 0, 3] * 3
    assert sizes[14:] == [1] * 6
    delivered = [s.t_s for _, seen in steps for s in seen]
    assert delivered == [raw.t_s for raw, _ in steps]


def test_veer_slows_the_right_wheel_and_the_robot_curves_right() -> None:
    veer = FaultEvent("veer", 0.0, 60.0, right_wheel_scale=0.9, slip_yaw_rad=0.0)
    sim, _ = inject(veer)
    assert sim.right_wheel_scale == 0.9
    for _ in range(30):
        sim.step(Twist(0.2, 0.0))
    assert sim.pose.yaw_rad < -0.1 and sim.pose.y_m < 2.5
