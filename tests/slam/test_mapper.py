from __future__ import annotations

import numpy as np
import pytest
from slam_synth import make_log

from mazebot.config import MazebotConfig, config_from_dict, with_overrides
from mazebot.msgs import Odometry, Pose2D
from mazebot.plugins import make_mapper, mapper_names


def test_slam_is_a_registered_mapper_that_tracks_the_robot() -> None:
    assert "slam" in mapper_names()
    cfg = MazebotConfig()
    # the synthetic odometry drifts 3.4° per metre, far worse than a Kobuki's gyro (the live
    # heading model's assumption): a looser heading model, as such a robot would need
    loose = {"slam.live.srt": 0.03, "slam.live.stt": 0.03, "slam.live.min_sigma_rad": 0.0015}
    cfg = with_overrides(cfg, {"slam.live.particles": 5, **loose})
    m = make_mapper("slam", cfg, np.random.default_rng(0))
    assert m.name == "slam" and not m.needs_truth and m.slam_config.particles == 5
    assert m.grid().data.shape == (1, 1) and m.map_version == 0
    log, truth = make_log(n=120)
    # the mapper sees odometry every tick and a scan every other tick
    versions = []
    for i, (s, o) in enumerate(zip(log.scans, log.odom_xyyaw, strict=True)):
        pose = m.update(Odometry(s.stamp_s, Pose2D(*o)), s if i % 2 == 0 else None)
        versions.append(m.map_version)
    assert versions[-1] > 10 and versions == sorted(versions)
    assert np.hypot(pose.x_m - truth[-1].x_m, pose.y_m - truth[-1].y_m) < 0.2
    g = m.grid()
    assert (g.data == 100).sum() > 100 and (g.data == 0).sum() > 1000
    near_left_wall = [g.value_at(-1.0 + dx, 2.0) for dx in np.arange(-0.1, 0.11, 0.025)]
    assert 100 in near_left_wall


def test_live_defaults_differ_from_the_offline_ones_and_a_partial_live_section_keeps_them() -> None:
    c = MazebotConfig().slam
    assert (c.offline.particles, c.offline.threads, c.offline.point_to_line) == (60, 0, True)
    assert (c.live.particles, c.live.threads, c.live.point_to_line) == (30, 1, False)
    assert abs(c.live.srt - 0.01) < 1e-12 and abs(c.live.srr - 0.015) < 1e-12
    # a YAML `slam.live` with one key overrides that key of the live defaults, nothing else
    d = config_from_dict({"slam": {"live": {"particles": 12}, "offline": {"particles": 7}}}).slam
    assert (d.live.particles, d.live.threads, d.live.proposal) == (12, 1, "gaussian")
    assert (d.offline.particles, d.offline.proposal) == (7, "mode")
    assert config_from_dict({"slam": {"live": {"str": 0.02}}}).slam.live.str_ == 0.02


def test_the_slam_mapper_uses_the_live_section() -> None:
    cfg = with_overrides(MazebotConfig(), {"slam.live.particles": 3, "slam.offline.particles": 9})
    m = make_mapper("slam", cfg, np.random.default_rng(0))
    assert m.slam_config.particles == 3 and m.slam_config == cfg.slam.live


def test_relocalise_moves_every_particle_to_the_pose_found_and_keeps_the_map() -> None:
    cfg = with_overrides(MazebotConfig(), {"slam.live.particles": 5})
    m = make_mapper("slam", cfg, np.random.default_rng(0))
    log, _ = make_log(n=60)
    for s, o in zip(log.scans, log.odom_xyyaw, strict=True):
        m.update(Odometry(s.stamp_s, Pose2D(*o)), s)
    walls, version = (m.grid().data == 100).sum(), m.map_version
    odom = Odometry(9.0, Pose2D(*log.odom_xyyaw[-1]))
    found = Pose2D(0.4, -0.2, 1.0)
    m.relocalise(found, odom)
    assert m.map_version > version and (m.grid().data == 100).sum() == walls
    assert np.allclose(m.filter.poses, [0.4, -0.2, 1.0])
    ahead = Odometry(9.1, odom.pose.compose(Pose2D(0.1, 0.0, 0.0)))
    now = m.update(ahead, None)  # odometry since then moves the pose found
    want = found.compose(Pose2D(0.1, 0.0, 0.0))
    assert (now.x_m, now.y_m, now.yaw_rad) == pytest.approx((want.x_m, want.y_m, want.yaw_rad))
    assert len(m.filter.trajectory()) == m.filter.steps + 1


def _spin_heading_error_deg(overrides: dict, seed: int) -> float:
    """The worst heading error of the live mapper while the robot spins in place at 1.2 rad/s
    for 6 s with a 60° Kinect-like scan and a perfect gyro."""
    import math

    from slam_synth import scan_at

    cfg = with_overrides(MazebotConfig(), {"slam.live.particles": 10, **overrides})
    m = make_mapper("slam", cfg, np.random.default_rng(seed))
    rng = np.random.default_rng(100 + seed)
    worst = 0.0
    for k in range(60):
        t = 0.1 * k
        yaw = 1.2 * t
        scan = scan_at(Pose2D(1.5, 1.5, yaw), t, 320, math.radians(60), 0.01, rng)
        p = m.update(Odometry(t, Pose2D(0.0, 0.0, math.remainder(yaw, 2 * math.pi))), scan)
        worst = max(worst, abs(math.degrees(math.remainder(p.yaw_rad - yaw, 2 * math.pi))))
    return worst


def test_a_fast_spin_with_a_narrow_scan_keeps_the_gyros_heading() -> None:
    """The drift of the second session's sweep began so: during the first look-around the
    particles' headings walked off with their own young maps, 2–5° in one turn."""
    old = {
        "slam.live.srt": 0.03, "slam.live.stt": 0.03, "slam.live.min_sigma_rad": 0.0015,
        "slam.live.box_steps": False, "slam.live.heading_bias_window_s": 0.0,
    }  # fmt: skip
    for seed in (0, 1):
        assert _spin_heading_error_deg({}, seed) < 1.5
        assert _spin_heading_error_deg(old, seed) > 2.5  # the previous live heading model


def _small_live_mapper(overrides: dict, seed: int):  # type: ignore[no-untyped-def]
    """The live mapper with 10 particles and the learnt heading bias off, and the scans' noise
    stream of the same seed."""
    cfg = with_overrides(
        MazebotConfig(),
        {"slam.live.particles": 10, "slam.live.heading_bias_window_s": 0.0, **overrides},
    )
    return make_mapper("slam", cfg, np.random.default_rng(seed)), np.random.default_rng(100 + seed)


def _drive_heading_error_deg(overrides: dict, seed: int) -> float:
    """The live mapper's heading error after a look around in place (a perfect gyro) and a 3 m
    drive at 0.1 m/s along a room whose walls are in view, the gyro drifting 0.03 rad per
    metre (1.7°/m); the learnt bias is off (it needs 30 s of samples)."""
    import math

    from slam_synth import scan_at

    m, rng = _small_live_mapper(overrides, seed)
    fov = math.radians(60)
    t, yaw = 0.0, 0.0
    for _ in range(53):
        yaw = 1.2 * t
        scan = scan_at(Pose2D(0.0, 1.0, yaw), t, 320, fov, 0.01, rng)
        m.update(Odometry(t, Pose2D(0.0, 0.0, math.remainder(yaw, 2 * math.pi))), scan)
        t += 0.1
    odom = Pose2D(0.0, 0.0, math.remainder(yaw, 2 * math.pi))
    for k in range(300):
        d = 0.01 * (k + 1)
        true = Pose2D(d * math.cos(yaw), 1.0 + d * math.sin(yaw), yaw)
        odom = odom.compose(Pose2D(0.01, 0.0, 0.03 * 0.01))
        p = m.update(Odometry(t, odom), scan_at(true, t, 320, fov, 0.01, rng))
        t += 0.1
    return abs(math.degrees(math.remainder(p.yaw_rad - yaw, 2 * math.pi)))


def test_walls_in_view_correct_a_drifting_gyro_while_driving() -> None:
    """Spiral 1 and corridors 7 drifted so: the whole heading prior on a drive kept the filter
    on the gyro's heading (5.2° off after 3 m here), the walls in view could not pull it back.
    The heading's walk with time (fifth session) loosens the prior of a slow drive further.
    (The wall compass, on by default, is off for the two comparisons, which isolate the prior.)"""
    off = {"slam.live.heading_walk_rad_per_sqrt_s": 0.0, "slam.live.compass_sigma_rad": 0.0}
    for seed in (0, 1):
        assert _drive_heading_error_deg({}, seed) < 3.0  # measured 2.79 / 2.30°
        assert _drive_heading_error_deg(off, seed) < 4.2  # 3.14 / 3.58°
        assert _drive_heading_error_deg({**off, "slam.live.heading_weight_travel": 1.0}, seed) > 5.0


def _stand_then_drive_heading_error_deg(overrides: dict, seed: int) -> float:
    """The live mapper's heading error 1 m after the robot stood still for 30 s while the gyro
    drifted 0.002 rad/s (3.4° in all; the learnt bias is off), walls in view throughout."""
    import math

    from slam_synth import scan_at

    m, rng = _small_live_mapper(overrides, seed)
    fov = math.radians(60)
    t, gyro = 0.0, 0.0
    true = Pose2D(0.0, 1.0, 0.0)
    for _ in range(300):  # standing: only the gyro's heading moves
        m.update(Odometry(t, Pose2D(0.0, 0.0, gyro)), scan_at(true, t, 320, fov, 0.01, rng))
        t += 0.1
        gyro += 0.002 * 0.1
    odom = Pose2D(0.0, 0.0, gyro)
    for k in range(100):  # 1 m at 0.1 m/s, the gyro right again
        true = Pose2D(0.01 * (k + 1), 1.0, 0.0)
        odom = odom.compose(Pose2D(0.01, 0.0, 0.0))
        p = m.update(Odometry(t, odom), scan_at(true, t, 320, fov, 0.01, rng))
        t += 0.1
    return abs(math.degrees(math.remainder(p.yaw_rad, 2 * math.pi)))


def test_the_walls_correct_a_heading_that_walked_while_the_robot_stood() -> None:
    """Stood still, the filter takes no update; the first one after carries the whole walk.
    With a σ from the distance terms alone (0.06 rad of drift against a box of 4 mrad) the
    climber could take back only a sliver of it per update."""
    for seed in (0, 1):
        now = _stand_then_drive_heading_error_deg({}, seed)
        old = _stand_then_drive_heading_error_deg(
            {"slam.live.heading_walk_rad_per_sqrt_s": 0.0, "slam.live.compass_sigma_rad": 0.0}, seed
        )
        assert now < 1.0 and old > 2.5  # measured: 0.48 / 0.83° against 3.70 / 3.34°
