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
    import json, math, sys, time
    sys.path.append({SYSTEM_DIST!r})
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry, OccupancyGrid
    seen = {{"cmd": 0, "moving_cmd": 0, "odom": [], "map": None}}
    def on_cmd(m):
        seen["cmd"] += 1
        seen["moving_cmd"] += int(abs(m.linear.x) > 0.01 or abs(m.angular.z) > 0.01)
    def on_odom(m):
        seen["odom"].append((m.pose.pose.position.x, m.pose.pose.position.y))
    def on_map(m):
        seen["map"] = {{"w": m.info.width, "h": m.info.height, "free": sum(1 for v in m.data if v == 0),
                       "occ": sum(1 for v in m.data if v == 100), "frame": m.header.frame_id}}
    rospy.init_node("probe")
    rospy.Subscriber("cmd_vel_mux/input/teleop", Twist, on_cmd)
    rospy.Subscriber("odom", Odometry, on_odom)
    rospy.Subscriber("map", OccupancyGrid, on_map)
    t_end = time.time() + float(sys.argv[1])
    while time.time() < t_end and not rospy.is_shutdown():
        time.sleep(0.1)
    o = seen.pop("odom")
    seen["n_odom"] = len(o)
    seen["travel_m"] = max((math.hypot(x - o[0][0], y - o[0][1]) for x, y in o), default=0.0)
    print(json.dumps(seen))
    """
)


@pytest.mark.timeout(180)
def test_explorer_drives_the_simulated_turtlebot_over_ros(roscore: dict, tmp_path: Path) -> None:
    mazebot = [sys.executable, "-m", "mazebot", "ros"]
    procs = [
        subprocess.Popen([*mazebot, "sim", "--seed", "4"], env=roscore, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True),
        subprocess.Popen([*mazebot, "explore", "--strategy", "frontier", "--mapper", "odom"],
                         env=roscore, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True),
    ]  # fmt: skip
    try:
        probe = subprocess.run([sys.executable, "-c", PROBE, "25"], env=roscore, capture_output=True,
                               text=True, timeout=120)  # fmt: skip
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
