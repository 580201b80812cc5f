"""`mazebot ros explore`: the explorer as a ROS 1 node on the TurtleBot 2 topics.

Subscribes `odom` (nav_msgs/Odometry), `scan` (sensor_msgs/LaserScan) and
`mobile_base/events/bumper` (kobuki_msgs/BumperEvent); every `sim.dt_s` (0.1 s) it runs the same `Brain` as
the simulator (mapper → strategy → governor) and publishes geometry_msgs/Twist on
`cmd_vel_mux/input/teleop`, and the map (nav_msgs/OccupancyGrid, frame `map` = the start
pose) on `map` once a second when it changed. Robot time is the odometry stamp since the first
message. Stale input is the governor's business: with no scan the robot stops and says why.
Thin: conversions and a timer; no decisions here.
"""

from __future__ import annotations

import threading
from typing import Any

from mazebot.brain import Brain
from mazebot.config import MazebotConfig
from mazebot.msgs import BumperEvent, LaserScan, Odometry
from mazebot.ros import convert
from mazebot.ros.env import import_ros
from mazebot.ros.kobuki import bumper_event_class

TOPICS = {
    "odom": "odom",
    "scan": "scan",
    "bumper": "mobile_base/events/bumper",
    "cmd": "cmd_vel_mux/input/teleop",
    "map": "map",
}


class ExplorerNode:
    def __init__(self, config: MazebotConfig, strategy: str, mapper: str, seed: int):
        self.rospy = rospy = import_ros()
        from geometry_msgs.msg import Twist as RosTwist
        from nav_msgs.msg import OccupancyGrid as RosGrid
        from nav_msgs.msg import Odometry as RosOdometry
        from sensor_msgs.msg import LaserScan as RosScan

        self._twist_cls, self._grid_cls = RosTwist, RosGrid
        self.brain = Brain(config, strategy, mapper, seed)
        self.lock = threading.Lock()
        self.t0_s: float | None = None
        self.odom: Odometry | None = None
        self.scan: LaserScan | None = None
        self.bumpers = [False, False, False]
        self.last_map_s = -1e9
        self.last_map_version = -1
        self.status = "starting"
        self.cmd_pub = rospy.Publisher(TOPICS["cmd"], RosTwist, queue_size=1)
        self.map_pub = rospy.Publisher(TOPICS["map"], RosGrid, queue_size=1, latch=True)
        rospy.Subscriber(TOPICS["odom"], RosOdometry, self._on_odom, queue_size=5)
        rospy.Subscriber(TOPICS["scan"], RosScan, self._on_scan, queue_size=2)
        rospy.Subscriber(TOPICS["bumper"], bumper_event_class(), self._on_bumper, queue_size=10)
        self.timer = rospy.Timer(rospy.Duration(config.sim.dt_s), self._tick)

    # -- callbacks: convert and store, nothing else ----------------------------------------
    def _t0(self, stamp_s: float) -> float:
        if self.t0_s is None:
            self.t0_s = stamp_s
        return self.t0_s

    def _on_odom(self, msg: Any) -> None:
        with self.lock:
            self.odom = convert.odometry_from_ros(msg, self._t0(convert.stamp_s(msg.header)))

    def _on_scan(self, msg: Any) -> None:
        with self.lock:
            self.scan = convert.laserscan_from_ros(msg, self._t0(convert.stamp_s(msg.header)))

    def _on_bumper(self, msg: Any) -> None:
        ev = convert.bumper_from_ros(msg, 0.0)
        if 0 <= ev.bumper < 3:
            with self.lock:
                self.bumpers[ev.bumper] = ev.state == BumperEvent.PRESSED

    # -- the tick (sim.dt_s) ----------------------------------------------------------------------
    def _tick(self, _event: Any) -> None:
        with self.lock:
            odom, scan, bumpers = self.odom, self.scan, tuple(self.bumpers)
            self.scan = None
        if odom is None:
            return
        self.brain.sense(odom, scan)
        d = self.brain.decide(odom.stamp_s, odom, bumpers)  # type: ignore[arg-type]
        self.status = d.output.status
        self.cmd_pub.publish(convert.twist_to_ros(d.twist, self._twist_cls))
        version = self.brain.mapper.map_version
        if odom.stamp_s - self.last_map_s >= 1.0 and version != self.last_map_version:
            self.last_map_s, self.last_map_version = odom.stamp_s, version
            self.map_pub.publish(convert.grid_to_ros(d.grid, self._grid_cls, self.rospy.Time.now()))
        if d.output.status == "done":
            self.rospy.loginfo("mazebot: the strategy reports the maze explored; stopping")
            self.cmd_pub.publish(self._twist_cls())
            self.timer.shutdown()


def run_explorer(config: MazebotConfig, strategy: str, mapper: str, seed: int) -> None:
    rospy = import_ros()
    rospy.init_node("mazebot_explorer", disable_signals=False)
    node = ExplorerNode(config, strategy, mapper, seed)
    rospy.loginfo(f"mazebot explorer: strategy {strategy}, mapper {mapper}")
    rospy.spin()
    node.cmd_pub.publish(node._twist_cls())
