from __future__ import annotations

import math

import numpy as np
from slam_synth import WALLS, make_log, scan_at

from mazebot.msgs import Pose2D
from mazebot.slam.config import FilterConfig
from mazebot.slam.filter import ParticleFilter
from mazebot.slam.offline import run_log

CFG = FilterConfig(particles=8, linear_update_m=0.3, angular_update_rad=0.2, map_extent_m=40.0)


def _errors(poses: np.ndarray, truth: list[Pose2D]) -> np.ndarray:
    t = np.array([[p.x_m, p.y_m] for p in truth])
    return np.hypot(*(poses[:, :2] - t).T)


def test_slam_beats_drifting_odometry(synthetic_log) -> None:
    log, truth = synthetic_log
    res = run_log(log, CFG, np.random.default_rng(0), Pose2D())
    odo = _errors(log.odom_xyyaw, truth)
    slam = _errors(res.poses, truth)
    assert odo.max() > 0.5  # the odometry really drifts
    assert slam.mean() < 0.08 and slam.max() < 0.2
    assert res.processed.sum() < len(log.scans)  # motion thresholds skip scans
    assert len(res.poses) == len(log.scans)


def test_map_has_walls_where_the_world_has_them(synthetic_log) -> None:
    log, _ = synthetic_log
    g = run_log(log, CFG, np.random.default_rng(0), Pose2D()).grid
    ys, xs = np.nonzero(g.data == 100)
    px = g.origin_x_m + (xs + 0.5) * g.resolution_m
    py = g.origin_y_m + (ys + 0.5) * g.resolution_m
    ax, ay, bx, by = WALLS.T
    # distance of every occupied cell to the nearest wall segment
    vx, vy = bx - ax, by - ay
    t = ((px[:, None] - ax) * vx + (py[:, None] - ay) * vy) / (vx * vx + vy * vy)
    t = np.clip(t, 0, 1)
    d = np.hypot(px[:, None] - ax - t * vx, py[:, None] - ay - t * vy).min(axis=1)
    assert len(d) > 300
    assert np.mean(d < 0.1) > 0.95
    assert (g.data == 0).sum() > 5000


def test_same_seed_same_result(synthetic_log) -> None:
    log, _ = synthetic_log
    a = run_log(log, CFG, np.random.default_rng(5), Pose2D())
    b = run_log(log, CFG, np.random.default_rng(5), Pose2D())
    assert np.array_equal(a.poses, b.poses) and np.array_equal(a.grid.data, b.grid.data)


def test_narrow_kinect_scans_with_nan_outside_range() -> None:
    log, truth = make_log(n=160, beams=640, fov=1.046, seed=2)
    scans = []
    for s in log.scans:  # Kinect-like: NaN beyond 0.45–10 m
        r = s.ranges.copy()
        r[(r < 0.45) | (r > 10.0) | ~np.isfinite(r)] = np.nan
        scans.append(type(s)(s.stamp_s, s.angle_min, s.angle_max, s.angle_increment, 0.45, 10.0, r))
    from dataclasses import replace

    log = replace(log, scans=tuple(scans), laser_pose=None)
    res = run_log(log, CFG, np.random.default_rng(0), Pose2D(-0.087, 0.0, 0.0))
    # the scans were cast from the base centre, so a -0.087 m mount is a small systematic error;
    # the filter must still stay well below the odometry drift
    assert _errors(res.poses, truth).mean() < 0.5 * _errors(log.odom_xyyaw, truth).mean()


def test_all_nan_and_empty_scans_change_nothing() -> None:
    pf = ParticleFilter(CFG, np.random.default_rng(0), Pose2D())
    s = scan_at(Pose2D(), 0.0)
    nan = type(s)(
        0.0,
        s.angle_min,
        s.angle_max,
        s.angle_increment,
        0.1,
        20.0,
        np.full(181, np.nan, np.float32),
    )
    assert not pf.step(Pose2D(), nan)  # no map can start from a blind scan
    assert pf.step(Pose2D(), s)
    v = pf.map_version
    assert pf.step(Pose2D(1.0, 0, 0), nan)  # processed (odometry only), map unchanged
    assert pf.map_version == v
    assert math.isclose(pf.best_pose().x_m, 1.0, abs_tol=0.3)


def test_trajectory_is_the_best_particles_history(synthetic_log) -> None:
    log, _ = synthetic_log
    pf = ParticleFilter(CFG, np.random.default_rng(1), Pose2D())
    for s, o in zip(log.scans, log.odom_xyyaw, strict=True):
        pf.step(Pose2D(*o), s)
    traj = pf.trajectory()
    assert traj.shape == (pf.steps + 1, 3)
    assert np.allclose(traj[-1], pf.poses[pf.best])
    assert np.allclose(traj[0], 0.0)


def test_heading_scan_finds_a_heading_far_outside_the_climbers_reach() -> None:
    from mazebot.slam.beams import prepare
    from mazebot.slam.matcher import _heading_scan, evaluate, match_scan

    cfg = FilterConfig(particles=1, map_extent_m=40.0)
    pf = ParticleFilter(cfg, np.random.default_rng(0), Pose2D())
    true = Pose2D(1.0, 1.0, 0.0)
    assert pf.step(Pose2D(), scan_at(true, 0.0))
    b = prepare(scan_at(true, 1.0), cfg)
    maps, scan, prm = pf.pool.maps(), match_scan(pf.mount, b), pf.match_params
    prior = np.array([0.0, 0.0, math.radians(-12.0)])  # odometry 12° off
    bound = np.array([0.1, 0.1, math.radians(20.0)])
    a = _heading_scan(maps, 0, prior, scan, prm, 0.01, np.zeros(3), bound)
    assert abs(math.degrees(a)) < 0.6
    # ... where the score at the odometry heading is poor: the case the rescue is for
    poor, _l, _n = evaluate(maps, 0, *prior, scan, prm)
    good, _l, _n = evaluate(maps, 0, 0.0, 0.0, 0.0, scan, prm)
    assert poor < 0.5 * len(b.match_x) < good


def test_point_to_line_scores_beams_between_mapped_points_as_on_the_wall() -> None:
    from mazebot.slam.beams import prepare
    from mazebot.slam.matcher import evaluate, match_scan

    cfg = FilterConfig(particles=1, map_extent_m=40.0)
    pf = ParticleFilter(cfg, np.random.default_rng(0), Pose2D())
    assert pf.step(Pose2D(), scan_at(Pose2D(1.0, 1.0, 0.0), 0.0))
    # a scan from 2 cm further on: its endpoints fall between the mapped mean hit points
    b = prepare(scan_at(Pose2D(1.02, 1.0, 0.0), 1.0), cfg)
    scores = []
    for line in (False, True):
        prm = pf.match_params._replace(point_to_line=line)
        s, _l, n = evaluate(pf.pool.maps(), 0, 0.02, 0.0, 0.0, match_scan(pf.mount, b), prm)
        scores.append(s / n)
    point, line = scores
    assert line > point and line > 0.9


def test_box_steps_let_the_climber_correct_inside_a_tight_correction_box() -> None:
    """With a motion model as tight as a good gyro's, the fixed first steps (0.05 m, 0.05 rad)
    all lie outside the box and the climb never moves; `box_steps` starts inside it."""
    from mazebot.slam.beams import prepare
    from mazebot.slam.matcher import _climb, climb_steps, match_scan

    true = Pose2D(1.0, 1.0, 0.0)
    base = FilterConfig(particles=1, map_extent_m=40.0, odometry_weight=0.0)
    pf = ParticleFilter(base, np.random.default_rng(0), Pose2D())
    assert pf.step(Pose2D(), scan_at(true, 0.0))
    b = prepare(scan_at(true, 1.0), base)
    maps, scan, prm = pf.pool.maps(), match_scan(pf.mount, b), pf.match_params
    prior = np.array([0.008, -0.006, 0.006])  # odometry 8 mm, 6 mm and 0.34° off
    bound = np.array([0.012, 0.012, 0.01])  # 4 σ of a tight model
    out = {}
    for box in (False, True):
        steps = climb_steps(base.model_copy(update={"box_steps": box}), len(b.match_x), False)
        x, y, a, sc = _climb(maps, 0, prior, scan, prm, steps, prior, np.zeros(3), bound)
        out[box] = (math.hypot(x, y) + abs(a), sc)
    # the fixed steps reach only their 6 and 3 mm levels; the box steps refine to 0.2 mm
    assert out[True][0] < 0.6 * out[False][0] and out[True][1] > out[False][1]


def test_the_heading_sigma_grows_with_the_time_an_update_took() -> None:
    """A gyro's heading walks with time, not distance: 0.1 m at the contest's 0.1 m/s takes
    1 s, and a robot that stood still for a minute has a minute of walk in its next update."""
    from mazebot.slam.filter import motion_sigma

    cfg = FilterConfig(srt=0.01, stt=0.01, min_sigma_rad=0.0008, heading_walk_rad_per_sqrt_s=0.002)
    delta = np.array([0.1, 0.0, 0.0])
    assert math.isclose(motion_sigma(cfg, delta, 0.4)[2], 0.002 * math.sqrt(0.4))
    assert math.isclose(motion_sigma(cfg, delta, 60.0)[2], 0.002 * math.sqrt(60.0))
    # a fast turn (0.1 rad in 0.08 s) keeps its rotation term; no walk term: the old model
    assert math.isclose(motion_sigma(cfg, np.array([0.0, 0.0, 0.1]), 0.08)[2], 0.001)
    off = cfg.model_copy(update={"heading_walk_rad_per_sqrt_s": 0.0})
    assert math.isclose(motion_sigma(off, delta, 60.0)[2], 0.001)
    assert np.allclose(motion_sigma(cfg, delta, 60.0)[:2], motion_sigma(off, delta, 60.0)[:2])


def test_a_heading_reading_is_fused_into_every_particles_heading_prior() -> None:
    """Product of two Gaussians on the heading: equal weights meet halfway (across the ±π
    seam too); x and y are untouched; the climb's weight and the proposal's σ both tighten."""
    from mazebot.slam.filter import fuse_heading

    prior = np.array([[1.0, 2.0, 0.10], [0.0, 0.0, math.pi - 0.01]])
    sigma = np.array([[0.01, 0.01, 0.004], [0.01, 0.01, 0.004]])
    isig = np.array([[100.0, 100.0, 250.0], [100.0, 100.0, 250.0]])  # 1 / 0.004
    fused, s2, i2 = fuse_heading(prior, sigma, isig, 0.12, 0.004)
    assert np.allclose(fused[0], [1.0, 2.0, 0.11]) and np.allclose(prior[0, 2], 0.10)
    fused, s2, i2 = fuse_heading(prior, sigma, isig, -math.pi + 0.01, 0.004)
    assert abs(fused[1, 2] - math.pi) < 1e-9  # halfway across the seam, not through 0
    assert np.allclose(i2[:, 2], 250.0 * math.sqrt(2)) and np.allclose(
        s2[:, 2], 0.004 / math.sqrt(2)
    )
    assert np.array_equal(s2[:, :2], sigma[:, :2]) and np.array_equal(i2[:, :2], isig[:, :2])
