"""`mazebot ros sim`: mazebot's simulator as a stand-in TurtleBot 2 on ROS 1.

Publishes `odom`, `scan` and `mobile_base/events/bumper` as the Kobuki driver and
depthimage_to_laserscan do, and drives the simulated base from `cmd_vel_mux/input/teleop`
(the base stops `robot.cmd_timeout_s` after the last command, as kobuki_node does). Steps once
per `sim.dt_s` of wall time; the ROS stamps are the node's clock. Its noise comes from the
simulator's stream of `seed_streams(seed)`, as in `mazebot run`. For trying the explorer node without Gazebo.
"""

from __future__ import annotations

import threading
from typing import Any

from mazebot.brain import seed_streams
from mazebot.config import MazebotConfig
from mazebot.msgs import Twist
from mazebot.plugins import simulator_sections
from mazebot.ros import convert
from mazebot.ros.env import import_ros
from mazebot.ros.explorer_node import TOPICS
from mazebot.ros.kobuki import bumper_event_class
from mazebot.sim.simulator import Simulator
from mazebot.world.model import World


class SimNode:
    def __init__(self, world: World, config: MazebotConfig, seed: int) -> None:
        self.rospy = rospy = import_ros()
        from geometry_msgs.msg import Twist as RosTwist
        from nav_msgs.msg import Odometry as RosOdometry
        from sensor_msgs.msg import LaserScan as RosScan

        self._classes = (RosOdometry, RosScan, bumper_event_class())
        self.sim = Simulator(world, simulator_sections(config), seed_streams(seed).sim)
        self.step = self.sim.reset()
        self.lock = threading.Lock()
        self.cmd: Twist | None = None
        self.odom_pub = rospy.Publisher(TOPICS["odom"], RosOdometry, queue_size=5)
        self.scan_pub = rospy.Publisher(TOPICS["scan"], RosScan, queue_size=2)
        self.bump_pub = rospy.Publisher(TOPICS["bumper"], self._classes[2], queue_size=10)
        rospy.Subscriber(TOPICS["cmd"], RosTwist, self._on_cmd, queue_size=1)
        self.timer = rospy.Timer(rospy.Duration(config.sim.dt_s), self._tick)

    def _on_cmd(self, msg: Any) -> None:
        with self.lock:
            self.cmd = convert.twist_from_ros(msg)

    def _tick(self, _event: Any) -> None:
        with self.lock:
            cmd, self.cmd = self.cmd, None
        st = self.step = self.sim.step(cmd)
        now = self.rospy.Time.now()
        odom_cls, scan_cls, bump_cls = self._classes
        self.odom_pub.publish(convert.odometry_to_ros(st.odom, odom_cls, now))
        if st.scan is not None:
            self.scan_pub.publish(convert.laserscan_to_ros(st.scan, scan_cls, now))
        for ev in st.bumper_events:
            self.bump_pub.publish(convert.bumper_to_ros(ev, bump_cls))


def run_sim(world: World, config: MazebotConfig, seed: int) -> None:
    rospy = import_ros()
    rospy.init_node("mazebot_sim")
    SimNode(world, config, seed)
    rospy.loginfo(f"mazebot sim: world {world.name}")
    rospy.spin()
