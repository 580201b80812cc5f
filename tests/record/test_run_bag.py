"""`mazebot run --bag`: a run as a ROS 1 bag, read back by rosbags and by `mazebot slam`'s reader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag1 import Reader

from mazebot.errors import RunError
from mazebot.record.bag import read_bag
from mazebot.record.run_bag import BAG_EPOCH_S, TOPICS, BagRecorder
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object, BagRecorder]:
    path = tmp_path_factory.mktemp("bag") / "run.bag"
    spec = RunSpec(random_world(2), strategy="wander", mapper="odom", seed=2, time_s=12.0)
    rec = BagRecorder(path, spec.config.laser.mount_x_m)
    result = run_episode(spec, sinks=[rec])
    rec.close()
    return path, result, rec


def test_the_bag_holds_every_topic_with_its_type(recorded) -> None:
    path, result, rec = recorded
    with Reader(path) as r:
        kinds = {c.topic: c.msgtype for c in r.connections}
        counts = {c.topic: 0 for c in r.connections}
        for c, _t, _raw in r.messages():
            counts[c.topic] += 1
        assert r.start_time == pytest.approx(BAG_EPOCH_S * 1e9, abs=1e6)
    assert kinds == {topic: kind for topic, kind in TOPICS.values()}
    ticks = len(result.trajectory)
    assert counts["/odom"] == counts["/tf"] == counts["/cmd_vel_mux/input/teleop"] == ticks
    assert counts["/tf_static"] == 1 and 8 <= counts["/map"] <= 14
    assert counts["/mobile_base/events/bumper"] % 2 == 0 or result.collisions > 0
    assert counts == {TOPICS[k][0]: n for k, n in rec.counts.items()}
    assert not list(path.parent.glob(".*.tmp"))


def test_mazebot_slam_reads_the_run_back(recorded) -> None:
    path, result, _rec = recorded
    log = read_bag(path)
    assert len(log.scans) == pytest.approx(len(result.trajectory), abs=1)
    assert log.laser_pose is not None and log.laser_pose.x_m == pytest.approx(-0.087)
    assert log.scans[0].frame_id == "camera_depth_frame" and len(log.scans[0].ranges) == 640
    # odometry in the bag is the run's odometry column
    odom_xy = result.trajectory[:, 4:6]
    assert np.allclose(log.odom_xyyaw[:, :2], odom_xy, atol=1e-6)


def test_a_missing_folder_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(RunError, match="--bag: the folder does not exist"):
        BagRecorder(tmp_path / "nope" / "run.bag", -0.087)
