from __future__ import annotations

import numpy as np
from slam_synth import make_log

from mazebot.config import MazebotConfig
from mazebot.mapping.base import make_mapper, mapper_names
from mazebot.msgs import Odometry, Pose2D


def test_slam_is_a_registered_mapper_that_tracks_the_robot() -> None:
    assert "slam" in mapper_names()
    cfg = MazebotConfig()
    cfg = cfg.model_copy(update={"slam": cfg.slam.model_copy(update={"live_particles": 5})})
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


def test_live_rotation_noise_is_scaled_separately_from_the_offline_defaults() -> None:
    from mazebot.slam.config import SlamConfig
    from mazebot.slam.mapper import live_config

    c = SlamConfig(
        srt=0.05, stt=0.05, srr=0.05, live_noise_scale=0.3, live_rotation_noise_scale=0.6
    )
    live = live_config(c)
    assert abs(live.srt - 0.03) < 1e-12 and abs(live.stt - 0.03) < 1e-12
    assert abs(live.srr - 0.015) < 1e-12 and abs(live.str_ - 0.015) < 1e-12
    # the offline defaults changed (srt, stt 0.1 → 0.05) but the live mapper's did not
    d = live_config(SlamConfig())
    assert abs(d.srt - 0.3 * 0.1) < 1e-12 and abs(d.stt - 0.3 * 0.1) < 1e-12


def test_live_mapper_takes_its_own_particles_threads_and_miss_measure() -> None:
    from mazebot.slam.config import SlamConfig
    from mazebot.slam.mapper import live_config

    c = SlamConfig(
        particles=60, threads=0, point_to_line=True, live_particles=30, live_threads=1,
        live_point_to_line=False,
    )  # fmt: skip
    live = live_config(c)
    assert (live.particles, live.threads, live.point_to_line) == (30, 1, False)
    assert (c.particles, c.threads, c.point_to_line) == (60, 0, True)
