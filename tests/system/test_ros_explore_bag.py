"""Real ROS 1 against real bags: `rosbag play --clock` into `mazebot ros explore`, checked with
ROS's own tools (tf2_ros, rostopic hz, rosbag info) and the saved map files.

The main bag is made by the test (`mazebot run --bag`), so this runs on a bare clone; the Intel
Research Lab bag (a real robot's laser and odometry) is used when the shared data is there.
"""

from __future__ import annotations

import json
import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros_helpers import MAZEBOT, SYSTEM_PYTHON, Procs, wait_for

from mazebot.record.mapfile import read_map
from mazebot.record.run_bag import BAG_EPOCH_S

PROBE = str(Path(__file__).with_name("ros_probe.py"))
RUN_S = 25.0
ROBOT_TOPICS = ["/scan", "/odom", "/tf", "/tf_static", "/mobile_base/events/bumper"]


@pytest.fixture(scope="module")
def run_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 25 s simulated run (odom mapper: the map a fresh node must reproduce) as a bag."""
    d = tmp_path_factory.mktemp("runbag")
    p = subprocess.run([*MAZEBOT, "run", "--seed", "4", "--time", str(RUN_S), "--mapper", "odom",
                        "--out", str(d / "run"), "--bag", str(d / "run.bag"), "--quiet"],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 0, p.stderr
    return d / "run.bag"


def bag_info(bag: Path, env: dict[str, str] | None = None) -> dict:
    p = subprocess.run(["rosbag", "info", "--yaml", str(bag)], capture_output=True, text=True,
                       timeout=60, env=env)  # fmt: skip
    assert p.returncode == 0, p.stderr
    return yaml.safe_load(p.stdout)


def test_rosbag_info_reads_the_run_bag(run_bag: Path) -> None:
    info = bag_info(run_bag)
    topics = {t["topic"]: (t["type"], t["messages"]) for t in info["topics"]}
    ticks = int(RUN_S / 0.1)
    assert topics["/odom"] == ("nav_msgs/Odometry", ticks)
    assert topics["/tf"] == ("tf2_msgs/TFMessage", ticks)
    assert topics["/cmd_vel_mux/input/teleop"] == ("geometry_msgs/Twist", ticks)
    assert topics["/tf_static"] == ("tf2_msgs/TFMessage", 1)
    kind, n_scans = topics["/scan"]
    assert kind == "sensor_msgs/LaserScan" and abs(n_scans - ticks) <= 1  # 10 Hz Kinect
    kind, n_maps = topics["/map"]
    assert kind == "nav_msgs/OccupancyGrid" and 5 <= n_maps <= RUN_S + 2  # ≤ 1 Hz
    assert info["start"] == pytest.approx(BAG_EPOCH_S, abs=0.01)
    assert info["end"] == pytest.approx(BAG_EPOCH_S + RUN_S - 0.1, abs=0.15)
    types = {t["type"]: t["md5"] for t in info["types"]}
    assert types["kobuki_msgs/BumperEvent"] == "ffe360cd50f14f9251d9844083e72ac5"


def test_mazebot_slam_maps_the_run_bag(run_bag: Path) -> None:
    out = run_bag.parent / "slam"
    p = subprocess.run([*MAZEBOT, "slam", str(run_bag), "--out", str(out), "--particles", "5",
                        "--quiet"], capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 0, p.stderr
    report = json.loads((out / "slam.json").read_text())
    assert report["scans"] == pytest.approx(RUN_S / 0.1, abs=1)
    assert report["laser_mount"] == pytest.approx([-0.087, 0.0, 0.0])  # from the bag's tf_static
    assert (read_map(out / "map.yaml").data == 0).sum() > 500


def explore(procs: Procs, name: str, map_dir: Path, *ros_args: str, mapper: str = "slam") -> None:
    subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=procs.env, check=True,
                   timeout=30)  # fmt: skip
    procs.start(name, [*MAZEBOT, "ros", "explore", "--mapper", mapper, "--strategy", "frontier",
                       "--map-dir", str(map_dir), *ros_args])  # fmt: skip
    wait_for(lambda: "mazebot explorer:" in procs.log(name), 60, f"{name} to start")


def rostopic_hz(procs: Procs, topic: str) -> float:
    out = procs.log(f"hz{topic.replace('/', '_')}")
    rates = [float(r) for r in re.findall(r"average rate: ([0-9.]+)", out)]
    assert rates, out
    return float(np.median(rates[-5:]))


def play_and_probe(procs: Procs, bag: Path, seconds: float, laser: str, *play_args: str) -> dict:
    probe = procs.start("probe", [SYSTEM_PYTHON, PROBE, str(seconds + 4), laser])
    procs.start("hz_cmd_vel_mux_input_teleop",
                ["rostopic", "hz", "-w", "50", "/cmd_vel_mux/input/teleop"])  # fmt: skip
    time.sleep(2.0)
    procs.start("play", ["rosbag", "play", "--clock", "-q", str(bag), *play_args])
    assert probe.wait(timeout=seconds + 90) == 0, procs.log("probe")
    return json.loads(procs.log("probe").strip().splitlines()[-1])


def check_saved_map(map_dir: Path, reason: str) -> tuple[np.ndarray, dict]:
    grid = read_map(map_dir / "map.yaml")  # a valid map_server pair
    meta = yaml.safe_load((map_dir / "map.yaml").read_text())
    assert meta["image"] == "map.pgm" and meta["resolution"] == pytest.approx(0.05)
    report = json.loads((map_dir / "explore.json").read_text())
    assert report["end_reason"] == reason
    assert isinstance(report["maps_lost"], list) and isinstance(report["relocalisations"], list)
    assert not list(map_dir.glob(".*.tmp"))  # written atomically: no leftovers
    return grid.data, report


@pytest.mark.timeout(240)
def test_bag_play_into_the_explorer_slam_and_a_fresh_odom_node(
    run_bag: Path, procs: Procs, tmp_path: Path
) -> None:
    # two explorers on one bag: SLAM, and an odom mapper that must reproduce the run's own map
    # (its outputs remapped away, which also checks standard remapping; its /tf_static too, so
    # it falls back to the TurtleBot 2's laser mount)
    explore(procs, "slam", tmp_path / "slam_map")
    explore(procs, "odom", tmp_path / "odom_map", "__name:=odom_explorer", "map:=/odom_map",
            "map_metadata:=/odom_map_metadata", "dynamic_map:=/odom_dynamic_map",
            "cmd_vel_mux/input/teleop:=/odom_cmd", "/tf:=/odom_tf", "/tf_static:=/none",
            "_laser_wait:=1.0", mapper="odom")  # fmt: skip
    seen = play_and_probe(procs, run_bag, RUN_S, "camera_depth_frame", "--topics", *ROBOT_TOPICS)
    # tf: map → odom and map → laser resolve, map → odom published ≥ 20 Hz of bag time
    assert seen["tf_map_odom_ok"] >= 10 and seen["tf_map_laser_ok"] >= 10, seen["tf_errors"]
    t = np.array(seen["map_odom_times"])
    assert len(t) > 0
    span = t[-1, 0] - t[0, 0]
    assert len(t) / span >= 18.0, (len(t), span)
    ahead_s = t[:, 1] - t[:, 0]  # stamp − the probe's clock on arrival (delivery takes some)
    assert np.median(ahead_s) > 0.05 and ahead_s.max() > 0.09  # future-dated by the 0.1 s
    # the map and its stamps follow the bag's clock
    stamps = np.array(seen["map_stamps"])
    assert len(stamps) >= 5 and seen["map"]["frame"] == "map"
    assert np.all((stamps >= BAG_EPOCH_S) & (stamps <= BAG_EPOCH_S + RUN_S + 1))
    assert seen["map"]["free"] > 500 and seen["map"]["occ"] > 50
    assert (
        seen["paths"] > 0
        and seen["frontiers"] > 0
        and {"exploring", "scanning"} & set(seen["status"])
    ), seen["status"]
    # commands at 10 Hz, by the probe's bag clock and by rostopic hz
    cmd = np.array(seen["cmd_times"])
    assert len(cmd) / (cmd[-1] - cmd[0]) == pytest.approx(10.0, rel=0.15)
    assert rostopic_hz(procs, "/cmd_vel_mux/input/teleop") == pytest.approx(10.0, rel=0.15)
    # Ctrl-C: both save a valid map_server pair
    assert procs.interrupt("slam") == 0 and procs.interrupt("odom") == 0
    slam, report = check_saved_map(tmp_path / "slam_map", "shutdown")
    assert report["laser_mount"] == pytest.approx([-0.087, 0.0, 0.0], abs=1e-3)  # from tf_static
    # rosbag play paces on the wall clock: on a loaded machine (load 4 on 2 cores) the node
    # ticked on 193 of the 250 scans (77 %), missing some at the start and before SIGINT; a
    # node that stalls or drops a scan in three still fails
    assert report["tick_work"]["n"] >= 0.7 * RUN_S / 0.1
    assert (slam == 0).sum() > 500
    odom, report = check_saved_map(tmp_path / "odom_map", "shutdown")
    # no mount on its tf: the TurtleBot 2's, said once
    assert procs.log("odom").count("no tf from 'base_footprint' to the laser frame") == 1
    assert report["laser_mount"] == pytest.approx([-0.087, 0.0, 0.0])
    run_map = read_map(run_bag.parent / "run" / "map.yaml").data
    assert odom.shape == run_map.shape
    both = (odom != -1) & (run_map != -1)
    # the bag reproduces the run's map where both saw (1 cell of 3,690 differed, load 7); a
    # wrong mount or frame gives far less. rosbag play paces on the wall clock, so on a loaded
    # machine the node misses scans at the start and before SIGINT: it knows less (94 % of the
    # run's known cells at load 7; "agreement over either's known cells 0.939")
    assert (odom[both] == run_map[both]).mean() > 0.99
    assert both.sum() > 0.85 * (run_map != -1).sum()
    # each scan paired with the odometry at its stamp: with the scan-to-scan check on, turns
    # played on a busy machine are no kidnaps (newest odometry: a new map, agreement 0.57)
    for r in (report, json.loads((tmp_path / "slam_map" / "explore.json").read_text())):
        assert r["maps_lost"] == [] and r["relocalisations"] == [], r
        paired = r["scan_pairing"]
        assert paired["interpolated"] + paired["nearest"] >= 0.7 * RUN_S / 0.1, r
        assert sum(r["scans_dropped"].values()) <= 0.05 * RUN_S / 0.1, r
    assert "Traceback" not in procs.log("slam") + procs.log("odom")


@pytest.mark.timeout(240)
def test_intel_lab_bag_into_the_explorer(intel_bag: Path, procs: Procs, tmp_path: Path) -> None:
    bag = intel_bag
    explore(procs, "slam", tmp_path / "map", "_time_limit:=0")
    seen = play_and_probe(procs, bag, 30.0, "laser", "-u", "30")
    assert seen["tf_map_odom_ok"] >= 10 and seen["tf_map_laser_ok"] >= 10, seen["tf_errors"]
    stamps = np.array(seen["map_stamps"])
    start = 976052857.3
    assert len(stamps) >= 2 and np.all((stamps >= start) & (stamps <= start + 35))  # on change
    assert seen["map"]["free"] > 2000 and seen["map"]["occ"] > 100  # 180-beam laser over 180°
    subprocess.run(["rosnode", "kill", "/mazebot_explorer"], env=procs.env, timeout=60, check=True)
    assert procs.procs["slam"][0].wait(timeout=60) == 0  # saved, then exited
    _, report = check_saved_map(tmp_path / "map", "shutdown")
    assert report["laser_mount"] == pytest.approx([0.0, 0.0, 0.0], abs=1e-6)
    assert "no tf from" not in procs.log("slam")
