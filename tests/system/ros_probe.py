"""A probe node for the real-ROS tests, run by Debian's Python (rospy, tf2_ros): it watches the
explorer for a while and prints one JSON line of what it saw.

usage: ros_probe.py SECONDS LASER_FRAME [MAP_TOPIC] [CMD_TOPIC] [NODE]
"""

import json
import sys
import time

import rospy
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Path
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

seconds, laser = float(sys.argv[1]), sys.argv[2]
map_topic = sys.argv[3] if len(sys.argv) > 3 else "/map"
cmd_topic = sys.argv[4] if len(sys.argv) > 4 else "/cmd_vel_mux/input/teleop"
node = sys.argv[5] if len(sys.argv) > 5 else "/mazebot_explorer"
seen = {
    "map_stamps": [],
    "frontiers": 0,
    "map": None,
    "cmd_times": [],
    "map_odom_times": [],
    "clock": [],
    "tf_map_odom_ok": 0,
    "tf_map_laser_ok": 0,
    "tf_errors": [],
    "status": [],
    "paths": 0,
}


def on_map(m):
    seen["map_stamps"].append(m.header.stamp.to_sec())
    seen["map"] = {
        "w": m.info.width,
        "h": m.info.height,
        "frame": m.header.frame_id,
        "free": sum(1 for v in m.data if v == 0),
        "occ": sum(1 for v in m.data if v == 100),
    }


def on_tf(m):
    for t in m.transforms:
        if t.header.frame_id == "map" and t.child_frame_id:
            seen["map_odom_times"].append((rospy.Time.now().to_sec(), t.header.stamp.to_sec()))


rospy.init_node("probe")
buf = tf2_ros.Buffer(cache_time=rospy.Duration(60.0))
tf2_ros.TransformListener(buf)
rospy.Subscriber(map_topic, OccupancyGrid, on_map)
rospy.Subscriber(cmd_topic, Twist, lambda m: seen["cmd_times"].append(rospy.Time.now().to_sec()))
rospy.Subscriber("/tf", TFMessage, on_tf)
rospy.Subscriber(node + "/status", String, lambda m: seen["status"].append(m.data))
rospy.Subscriber(node + "/path", Path, lambda m: seen.__setitem__("paths", seen["paths"] + 1))
rospy.Subscriber(
    node + "/frontiers",
    MarkerArray,
    lambda m: seen.__setitem__("frontiers", seen["frontiers"] + int(len(m.markers) > 1)),
)
t_end = time.time() + seconds
while time.time() < t_end and not rospy.is_shutdown():
    time.sleep(0.5)
    now = rospy.Time.now().to_sec()
    if now > 0:
        seen["clock"].append(now)
    for target, key in (("odom", "tf_map_odom_ok"), (laser, "tf_map_laser_ok")):
        try:
            source = "odom" if target == "odom" else laser
            buf.lookup_transform("map", source, rospy.Time(0))
            seen[key] += 1
        except Exception as err:  # every tf2 error counts as a miss
            seen["tf_errors"].append(f"{target}: {type(err).__name__}")
seen["tf_errors"] = seen["tf_errors"][-5:]
print(json.dumps(seen))
