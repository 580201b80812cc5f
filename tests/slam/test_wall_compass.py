"""The wall compass: straight pieces, the reference from the first scans, the heading reading."""

from __future__ import annotations

import math

import numpy as np
from slam_synth import make_log, scan_at

from mazebot.config import MazebotConfig, with_overrides
from mazebot.msgs import Odometry, Pose2D
from mazebot.plugins import make_mapper
from mazebot.slam.wall_compass import WallCompass, fold, straight_pieces

KINECT = {"beams": 640, "fov": math.radians(60), "noise": 0.01}
DEG = math.radians(1.0)


def _scan(pose: Pose2D, stamp: float = 0.0, walls: np.ndarray | None = None, seed: int = 0):
    extra = {} if walls is None else {"walls": walls}
    return scan_at(pose, stamp, rng=np.random.default_rng(seed), **KINECT, **extra)


def _compass() -> WallCompass:
    return WallCompass(
        sigma_rad=0.006, window_rad=0.07, kernel_rad=0.012, min_support_m=0.5, min_agree=0.5
    )


def _rotated_square(yaw_rad: float, half_m: float = 3.0) -> np.ndarray:
    """A square room turned by `yaw_rad` about the origin (rows x0 y0 x1 y1)."""
    c = [(half_m, half_m), (-half_m, half_m), (-half_m, -half_m), (half_m, -half_m)]
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    r = [(x * cy - y * sy, x * sy + y * cy) for x, y in c]
    return np.array([[*r[i], *r[(i + 1) % 4]] for i in range(4)])


def test_straight_pieces_read_the_direction_of_a_wall_and_skip_a_round_pillar() -> None:
    room = _rotated_square(math.radians(12.0))
    dirs, lens = straight_pieces(_scan(Pose2D(0.5, 0.2, 0.3), walls=room))
    assert dirs.size >= 5 and np.all(lens >= 0.24)
    assert np.all(np.abs(fold(dirs + 0.3) - math.radians(12.0)) < 2.5 * DEG)
    assert abs(np.average(fold(dirs + 0.3), weights=lens) - math.radians(12.0)) < 0.5 * DEG
    # a round pillar of 0.2 m radius 1 m ahead: no 0.25 m piece is straight
    a = np.linspace(-0.5, 0.5, 640)
    b = 1.0 * np.sin(a)
    r = 1.0 * np.cos(a) - np.sqrt(np.maximum(0.2**2 - b**2, 0.0))
    r[np.abs(b) > 0.2] = np.nan
    pillar = _scan(Pose2D())
    pillar = type(pillar)(0.0, -0.5, 0.5, 1.0 / 639, 0.1, 10.0, r.astype(np.float32))
    assert straight_pieces(pillar)[0].size == 0


def test_the_reference_comes_from_the_first_scans_and_later_scans_read_the_heading() -> None:
    room = _rotated_square(math.radians(-20.0), 2.0)  # walls at -20° (mod 90°) in the map frame
    c = _compass()
    for i in range(16):  # a look on the spot from the start (6 s), heading known
        yaw = i * 0.4
        c.learn(_scan(Pose2D(0.0, 0.0, yaw), 0.4 * i, room, seed=i), yaw)
        assert (c.reference_rad is None) == (0.4 * i < 5.0)  # judged after the first 5 s
    assert c.reference_rad is not None and not c.off
    assert abs(c.reference_rad - math.radians(-20.0)) < 0.3 * DEG
    true = Pose2D(0.5, -0.5, 2.0)  # walls 1.3-2.6 m off
    # predicted 1.5° off: each reading within 0.8° of the truth (one scan's noise is ≈ 0.3°),
    # their mean within 0.2°
    off = true.yaw_rad + 1.5 * DEG
    readings = [c.heading(_scan(true, 30.0, room, seed=k), off) for k in range(10)]
    assert all(r is not None and abs(r - true.yaw_rad) < 0.8 * DEG for r in readings)
    assert abs(np.mean(readings) - true.yaw_rad) < 0.2 * DEG  # type: ignore[arg-type]
    assert c.readings == 10 and abs(c.error_rad - 1.5 * DEG) < 0.8 * DEG  # type: ignore[operator]
    # off by more than the window (4°): the walls are no longer read as the reference's; off by
    # 3.5°, near its edge, the pieces beyond it are cut off and the mode would be biased: none
    assert c.heading(_scan(true, 31.0, room, seed=98), true.yaw_rad + 6.0 * DEG) is None
    assert c.heading(_scan(true, 32.0, room, seed=97), true.yaw_rad + 3.5 * DEG) is None


def test_walls_at_other_angles_give_no_reading_and_no_agreement_leaves_it_off() -> None:
    c = _compass()
    for i in range(16):
        c.learn(_scan(Pose2D(0.0, 0.0, i * 0.4), 0.4 * i, _rotated_square(0.0), seed=i), i * 0.4)
    assert abs(c.reference_rad) < 0.3 * DEG  # type: ignore[arg-type]
    turned = _rotated_square(math.radians(30.0))  # a room at 30°: outside the window
    assert c.heading(_scan(Pose2D(0.0, 0.0, 0.2), 20.0, turned), 0.2) is None
    # first scans that never agree on one direction (a nine-sided room: walls every 40°, at
    # nine directions 10° apart modulo 90°): no reference
    step = 2 * math.pi / 9
    corner = [(3.0 * math.cos(k * step), 3.0 * math.sin(k * step)) for k in range(10)]
    fan = np.array([[*corner[k], *corner[k + 1]] for k in range(9)])
    scattered = _compass()
    for i in range(16):
        yaw = i * 0.4
        scattered.learn(_scan(Pose2D(0.0, 0.0, yaw), 0.4 * i, fan, seed=i), yaw)
    assert scattered.off and scattered.reference_rad is None
    assert scattered.heading(_scan(Pose2D(), 20.0, fan), 0.0) is None


def test_the_live_mapper_with_the_compass_holds_the_heading_a_drifting_gyro_loses() -> None:
    """60° scans, a gyro that drifts 1.1° per metre, the bias learner off: the heading error
    stays under 1.5° with the compass and exceeds 5° without it."""
    worst = {}
    for sigma in (0.0, 0.006):
        overrides = {"slam.live.particles": 5, "slam.live.compass_sigma_rad": sigma,
                     "slam.live.heading_bias_window_s": 0.0}  # fmt: skip
        m = make_mapper(
            "slam", with_overrides(MazebotConfig(), overrides), np.random.default_rng(0)
        )
        log, truth = make_log(n=160, yaw_bias=0.02, scale=1.0, beams=640, fov=math.radians(60))
        errs = []
        for s, o, t in zip(log.scans, log.odom_xyyaw, truth, strict=True):
            pose = m.update(Odometry(s.stamp_s, Pose2D(*o)), s)
            errs.append(abs(math.remainder(pose.yaw_rad - t.yaw_rad, 2 * math.pi)))
        worst[sigma] = max(errs)
        assert (m.compass.readings > 100) == (sigma > 0)
    assert worst[0.006] < 1.5 * DEG and worst[0.0] > 5.0 * DEG
