from __future__ import annotations

from dataclasses import replace

import numpy as np

from mazebot.msgs import Pose2D
from mazebot.slam.config import FilterConfig
from mazebot.slam.log import odometry_at
from mazebot.slam.offline import run_log

CFG = FilterConfig(particles=4, linear_update_m=0.3, angular_update_rad=0.2, map_extent_m=40.0)


def test_odometry_interpolation_and_gaps(synthetic_log) -> None:
    log, _ = synthetic_log
    t = log.odom_stamps_s
    look = odometry_at(log, np.array([t[3], 0.5 * (t[3] + t[4]), t[0] - 2.0, t[-1] + 1.0]))
    assert np.allclose(look.xyyaw[0], log.odom_xyyaw[3])
    assert np.allclose(look.xyyaw[1, :2], 0.5 * (log.odom_xyyaw[3, :2] + log.odom_xyyaw[4, :2]))
    assert np.allclose(look.gap_s, [0.0, 0.2, 2.0, 1.0])


def test_a_stretch_without_odometry_is_warned_about_and_bridged(synthetic_log) -> None:
    log, truth = synthetic_log
    keep = np.ones(len(log.odom_stamps_s), bool)
    keep[40:55] = False  # 3 s without odometry
    holed = replace(log, odom_stamps_s=log.odom_stamps_s[keep], odom_xyyaw=log.odom_xyyaw[keep])
    res = run_log(holed, CFG, np.random.default_rng(0), Pose2D())
    assert any("odometry gaps" in w for w in res.warnings)
    assert not res.processed[42:53].any()
    t = np.array([[p.x_m, p.y_m] for p in truth])
    err = np.hypot(*(res.poses[:, :2] - t).T)
    assert err[-40:].mean() < 0.1  # the filter recovers after the gap
    assert np.isfinite(res.poses).all() and len(res.poses) == len(log.scans)


def test_every_scan_gets_a_pose_even_when_the_first_ones_are_blind(synthetic_log) -> None:
    log, _ = synthetic_log
    s0 = log.scans[0]
    blind = replace(s0, ranges=np.full(len(s0.ranges), np.nan, np.float32))
    res = run_log(
        replace(log, scans=(blind, *log.scans[1:])), CFG, np.random.default_rng(0), Pose2D()
    )
    assert not res.processed[0] and res.processed[1]
    assert any("before the first scan with hits" in w for w in res.warnings)
    assert np.isfinite(res.poses).all()


def test_refinement_does_not_hurt(synthetic_log) -> None:
    log, truth = synthetic_log
    t = np.array([[p.x_m, p.y_m] for p in truth])
    errs = {}
    for mode in ("none", "skipped"):
        res = run_log(
            log, CFG.model_copy(update={"refine": mode}), np.random.default_rng(0), Pose2D()
        )
        errs[mode] = np.hypot(*(res.poses[:, :2] - t).T).mean()
    assert errs["skipped"] <= errs["none"] * 1.1


def test_a_scan_with_another_beam_count_is_used(synthetic_log) -> None:
    log, _ = synthetic_log
    scans = list(log.scans)
    s = scans[30]
    scans[30] = replace(s, ranges=s.ranges[::2].copy(), angle_increment=2 * s.angle_increment)
    res = run_log(replace(log, scans=tuple(scans)), CFG, np.random.default_rng(0), Pose2D())
    assert np.isfinite(res.poses).all() and len(res.poses) == len(scans)
