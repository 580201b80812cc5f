"""Real ROS 1: a roscore, `mazebot ros sim` as the robot and `mazebot ros explore` driving it.

A probe node (a third process) listens on the TurtleBot 2 topics and reports what it saw.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from mazebot.ros.env import SYSTEM_DIST

PROBE = textwrap.dedent(
    f"""
    import json, math, os, signal, sys, time
    sys.path.append({SYSTEM_DIST!r})
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import MapMetaData, Odometry, OccupancyGrid
    from nav_msgs.srv import GetMap
    from std_msgs.msg import Bool, String
    from std_srvs.srv import SetBool
    seen = {{"cmd": 0, "moving_cmd": 0, "odom": [], "map": None, "paused_moving": 0,
             "paused_cmd": 0, "resumed_moving": 0, "status": [], "meta": None,
             "silent_cmd": 0, "silent_moving": 0}}
    phase = ["run"]
    def on_cmd(m):
        moving = int(abs(m.linear.x) > 0.01 or abs(m.angular.z) > 0.01)
        seen["cmd"] += 1
        seen["moving_cmd"] += moving
        if phase[0] == "paused":
            seen["paused_cmd"] += 1
            seen["paused_moving"] += moving
        if phase[0] == "resumed":
            seen["resumed_moving"] += moving
        if phase[0] == "silent":
            seen["silent_cmd"] += 1
            seen["silent_moving"] += moving
    def on_odom(m):
        seen["odom"].append((m.pose.pose.position.x, m.pose.pose.position.y))
    def on_map(m):
        seen["map"] = {{"w": m.info.width, "h": m.info.height, "free": sum(1 for v in m.data if v == 0),
                       "occ": sum(1 for v in m.data if v == 100), "frame": m.header.frame_id}}
    rospy.init_node("probe")
    rospy.Subscriber("cmd_vel_mux/input/teleop", Twist, on_cmd)
    rospy.Subscriber("odom", Odometry, on_odom)
    rospy.Subscriber("map", OccupancyGrid, on_map)
    rospy.Subscriber("map_metadata", MapMetaData, lambda m: seen.__setitem__("meta", m.width))
    rospy.Subscriber("mazebot_explorer/status", String, lambda m: seen["status"].append(m.data))
    resume = rospy.Publisher("mazebot_explorer/resume", Bool, queue_size=1, latch=True)
    # phases start once the robot has driven 0.3 m, not at fixed times: on a loaded machine
    # start-up and the first look-around take longer (argv[1] caps the wait for that)
    t_end = time.time() + float(sys.argv[1])
    t0 = None
    def travel():
        o = seen["odom"]
        return max((math.hypot(x - o[0][0], y - o[0][1]) for x, y in o[-50:]), default=0.0)
    while not rospy.is_shutdown():
        time.sleep(0.1)
        if t0 is None:
            if travel() > 0.3 or time.time() > t_end:
                t0 = time.time() - 18
            continue
        if phase[0] == "run" and time.time() > t0 + 18:
            rospy.ServiceProxy("mazebot_explorer/pause", SetBool)(True)
            time.sleep(0.5)  # the tick in flight
            phase[0] = "paused"
        elif phase[0] == "paused" and time.time() > t0 + 21:
            resume.publish(Bool(data=True))
            phase[0] = "resumed"
        elif phase[0] == "resumed" and time.time() > t0 + 26:
            os.kill(int(sys.argv[2]), signal.SIGINT)  # the robot falls silent
            time.sleep(1.5)
            phase[0] = "silent"
        elif phase[0] == "silent" and time.time() > t0 + 30:
            break
    got = rospy.ServiceProxy("dynamic_map", GetMap)().map
    seen["dynamic_map"] = {{"w": got.info.width, "frame": got.header.frame_id}}
    o = seen.pop("odom")
    seen["n_odom"] = len(o)
    seen["travel_m"] = max((math.hypot(x - o[0][0], y - o[0][1]) for x, y in o), default=0.0)
    print(json.dumps(seen))
    """
)


@pytest.mark.timeout(240)
def test_explorer_drives_the_simulated_turtlebot_over_ros(roscore: dict, tmp_path: Path) -> None:
    mazebot = [sys.executable, "-m", "mazebot", "ros"]
    procs = [
        subprocess.Popen([*mazebot, "sim", "--seed", "4"], env=roscore, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True),
        subprocess.Popen([*mazebot, "explore", "--strategy", "frontier", "--mapper", "odom",
                          "--map-dir", str(tmp_path / "map")],
                         env=roscore, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True),
    ]  # fmt: skip
    try:
        probe = subprocess.run([sys.executable, "-c", PROBE, "90", str(procs[0].pid)], env=roscore,
                               capture_output=True, text=True, timeout=150)  # fmt: skip
    finally:
        for p in procs:
            p.terminate()
        logs = [p.communicate(timeout=30)[0] for p in procs]
    assert probe.returncode == 0, probe.stderr
    seen = json.loads(probe.stdout.strip().splitlines()[-1])
    assert "Traceback" not in "".join(logs), logs
    assert seen["n_odom"] > 100  # the robot publishes at 10 Hz
    assert seen["cmd"] > 100 and seen["moving_cmd"] > 50  # the explorer commands it
    assert seen["travel_m"] > 0.3  # and it moves
    assert seen["map"] is not None and seen["map"]["frame"] == "map"
    assert seen["map"]["free"] > 200 and seen["map"]["occ"] > 10
    assert seen["meta"] == seen["map"]["w"] == seen["dynamic_map"]["w"]  # latched + GetMap
    assert seen["dynamic_map"]["frame"] == "map"
    # paused: it says so and sends only stops; resumed: it moves again
    assert seen["paused_cmd"] > 20 and seen["paused_moving"] == 0
    assert "paused" in seen["status"] and seen["status"][-1] != "paused"
    assert seen["resumed_moving"] > 10
    # the robot falls silent: the explorer stops it and says why
    assert seen["silent_cmd"] > 10 and seen["silent_moving"] == 0
    assert seen["status"][-1] == "stale_odom"
    assert (tmp_path / "map" / "map.yaml").is_file()  # saved on shutdown
    report = json.loads((tmp_path / "map" / "explore.json").read_text())
    # scans paired with the odometry at their stamps: no false kidnap with the scan check on
    assert report["maps_lost"] == [] and report["relocalisations"] == [], report
    assert report["scan_pairing"]["interpolated"] > 100, report


def test_bad_parameters_and_an_unwritable_map_dir_are_one_line(
    roscore: dict, tmp_path: Path
) -> None:
    (tmp_path / "a_file").write_text("")
    cases = [
        (["--map-dir", str(tmp_path / "a_file" / "maps")], "~map_dir / --map-dir: cannot write"),
        (["_time_limit:=soon", "__name:=bad1"], "parameter ~time_limit: expected a number"),
        (["_strategy:=frontierr", "__name:=bad2"], "(did you mean 'frontier'?)"),
    ]
    for args, words in cases:
        p = subprocess.run([sys.executable, "-m", "mazebot", "ros", "explore", *args],
                           env=roscore, capture_output=True, text=True, timeout=120)  # fmt: skip
        assert p.returncode == 2 and words in p.stderr, (args, p.stderr)
        assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
