from __future__ import annotations

import math
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from bag_writer import odom_msg, scan_msg, simple_bag, typestore, write_bag

from mazebot.errors import BagError
from mazebot.record.bag import read_bag


def test_reads_scans_odometry_and_the_laser_mount(tmp_path: Path) -> None:
    log = read_bag(simple_bag(tmp_path / "a.bag"))
    assert len(log.scans) == 10 and len(log.odom_stamps_s) == 22
    s = log.scans[3]
    assert s.stamp_s == pytest.approx(0.325) and len(s.ranges) == 181
    assert s.angle_min == pytest.approx(-math.pi / 2) and s.ranges[0] == pytest.approx(2.03)
    assert log.odom_xyyaw[10] == pytest.approx([0.05, 0.0, 0.005])
    assert log.laser_pose is not None and log.laser_pose.x_m == pytest.approx(0.1)
    assert log.warnings == ()


def test_without_tf_static_the_mount_is_unknown(tmp_path: Path) -> None:
    assert read_bag(simple_bag(tmp_path / "a.bag", mount=None)).laser_pose is None


def test_missing_scan_topic_names_the_topics(tmp_path: Path) -> None:
    bag = simple_bag(tmp_path / "a.bag", scan_topic="/base_scan")
    with pytest.raises(
        BagError, match=r"no topic '/scan' \(did you mean '/base_scan'\?\).*--scan-topic"
    ):
        read_bag(bag)
    assert len(read_bag(bag, scan_topic="/base_scan").scans) == 10


def test_topic_of_the_wrong_type(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="holds nav_msgs/msg/Odometry"):
        read_bag(simple_bag(tmp_path / "a.bag"), scan_topic="/odom")


def test_truncated_and_corrupt_bags_give_one_line_errors(tmp_path: Path) -> None:
    good = simple_bag(tmp_path / "a.bag").read_bytes()
    for name, data in [
        ("cut.bag", good[: len(good) // 2]),
        ("junk.bag", b"#ROSBAG V2.0\n" + b"\x07" * 500),
        ("empty.bag", b""),
    ]:
        p = tmp_path / name
        p.write_bytes(data)
        with pytest.raises(BagError) as err:
            read_bag(p)
        assert "\n" not in str(err.value) and name in str(err.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="no such bag"):
        read_bag(tmp_path / "nope.bag")


def test_scans_with_another_beam_count_are_kept_with_a_warning(tmp_path: Path) -> None:
    ts = typestore()
    msgs = [
        ("/odom", "nav_msgs/msg/Odometry", 0.05 * i, odom_msg(ts, 0.05 * i, 0, 0, 0))
        for i in range(20)
    ]
    msgs += [
        (
            "/scan",
            "sensor_msgs/msg/LaserScan",
            0.1 * i,
            scan_msg(ts, 0.1 * i, np.ones(90 if i == 4 else 180)),
        )
        for i in range(8)
    ]
    msgs.sort(key=lambda m: m[2])
    log = read_bag(write_bag(tmp_path / "b.bag", msgs))
    assert len(log.scans) == 8 and any("beam count" in w for w in log.warnings)
    assert len(log.scans[4].ranges) == 90


def test_a_bag_without_odometry_messages(tmp_path: Path) -> None:
    ts = typestore()
    msgs = [
        ("/scan", "sensor_msgs/msg/LaserScan", 0.1 * i, scan_msg(ts, 0.1 * i, np.ones(10)))
        for i in range(3)
    ]
    with pytest.raises(BagError, match="topic '/odom'"):
        read_bag(write_bag(tmp_path / "c.bag", msgs))


def test_slice_of_the_real_intel_bag(shared_file: Callable[[str], Path], tmp_path: Path) -> None:
    src = shared_file("data/slam/intel.bag")
    from rosbags.rosbag1 import Reader

    ts = typestore()
    msgs = []
    with Reader(src) as r:
        conns = [c for c in r.connections if c.topic in ("/scan", "/odom")]
        for conn, t, raw in r.messages(connections=conns):
            msgs.append(
                (conn.topic, conn.msgtype, t * 1e-9, ts.deserialize_ros1(raw, conn.msgtype))
            )
            if len(msgs) >= 300:
                break
    log = read_bag(write_bag(tmp_path / "slice.bag", msgs))
    assert len(log.scans) > 50 and len(log.scans[0].ranges) == 180
    assert np.isfinite(log.odom_xyyaw).all()
    shutil.rmtree(tmp_path)
