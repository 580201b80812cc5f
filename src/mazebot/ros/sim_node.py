"""`mazebot ros sim`: mazebot's simulator as a stand-in TurtleBot 2 on ROS 1, one RViz can show.

Publishes `odom`, `scan` (frame `camera_depth_frame`) and `mobile_base/events/bumper` as the
Kobuki driver and depthimage_to_laserscan do, `odom → base_footprint` on `/tf` and the laser's
mount `base_footprint → camera_depth_frame` on `/tf_static`, and drives the simulated base from
`cmd_vel_mux/input/teleop` (the base stops `robot.cmd_timeout_s` after the last command, as kobuki_node does; its noise
comes from the simulator's stream of `seed_streams(seed)`, as in `mazebot run`).

Time: with `/use_sim_time` true (the shipped launch file sets it) the node *is* the clock — it
publishes `/clock` (simulated time from `BAG_EPOCH_S`, advancing `speed` robot seconds per wall
second, `CLOCK_STEPS` times per step) and stamps everything with it, so the explorer's timers and RViz follow the simulation.
Without it, stamps are the wall clock and one tick is paced per `sim.dt_s / speed` wall seconds.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from mazebot.brain import seed_streams
from mazebot.config import MazebotConfig
from mazebot.msgs import Pose2D, Twist
from mazebot.plugins import simulator_sections
from mazebot.record.run_bag import BAG_EPOCH_S, BASE_FRAME, LASER_FRAME, ODOM_FRAME
from mazebot.ros import convert
from mazebot.ros.env import import_ros, wait_for_master
from mazebot.ros.explorer_node import TOPICS
from mazebot.ros.kobuki import bumper_event_class
from mazebot.sim.simulator import Simulator
from mazebot.world.model import World

CLOCK_STEPS = 4  # /clock messages per simulator step
LASER_HEIGHT_M = 0.287  # camera_rgb_frame above base_footprint (turtlebot kinect urdf)


class SimNode:
    def __init__(self, world: World, config: MazebotConfig, seed: int, speed: float = 1.0) -> None:
        self.rospy = rospy = import_ros()
        from geometry_msgs.msg import TransformStamped
        from geometry_msgs.msg import Twist as RosTwist
        from nav_msgs.msg import Odometry as RosOdometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import LaserScan as RosScan
        from tf2_msgs.msg import TFMessage

        self.cls = {"odom": RosOdometry, "scan": RosScan, "bump": bumper_event_class(),
                    "tf": TFMessage, "transform": TransformStamped, "clock": Clock}  # fmt: skip
        self.config, self.speed = config, speed
        self.sim = Simulator(world, simulator_sections(config), seed_streams(seed).sim)
        self.step = self.sim.reset()
        self.lock = threading.Lock()
        self.cmd: Twist | None = None
        self.sim_time = bool(rospy.get_param("/use_sim_time", False))
        pub = rospy.Publisher
        self.clock_pub = pub("/clock", Clock, queue_size=10) if self.sim_time else None
        self.odom_pub = pub(TOPICS["odom"], RosOdometry, queue_size=5)
        self.scan_pub = pub(TOPICS["scan"], RosScan, queue_size=2)
        self.bump_pub = pub(TOPICS["bumper"], self.cls["bump"], queue_size=10)
        self.tf_pub = pub("/tf", TFMessage, queue_size=10)
        self.static_pub = pub("/tf_static", TFMessage, queue_size=1, latch=True)
        rospy.Subscriber(TOPICS["cmd"], RosTwist, self._on_cmd, queue_size=1)

    def _on_cmd(self, msg: Any) -> None:
        with self.lock:
            self.cmd = convert.twist_from_ros(msg)

    def _stamp(self, t_s: float) -> Any:
        return (
            self.rospy.Time.from_sec(BAG_EPOCH_S + t_s) if self.sim_time else self.rospy.Time.now()
        )

    def publish_static(self) -> None:
        mount = Pose2D(self.config.laser.mount_x_m, 0.0, 0.0)
        t = convert.transform_to_ros(self.cls["transform"], self._stamp(self.step.t_s), BASE_FRAME,
                                     LASER_FRAME, mount, LASER_HEIGHT_M)  # fmt: skip
        self.static_pub.publish(self.cls["tf"](transforms=[t]))

    def tick(self) -> None:
        with self.lock:
            cmd, self.cmd = self.cmd, None
        st = self.step = self.sim.step(cmd)
        now = self._stamp(st.t_s)
        if self.clock_pub is not None:
            self.clock_pub.publish(self.cls["clock"](clock=now))
        self.odom_pub.publish(convert.odometry_to_ros(st.odom, self.cls["odom"], now))
        t = convert.transform_to_ros(
            self.cls["transform"], now, ODOM_FRAME, BASE_FRAME, st.odom.pose
        )
        self.tf_pub.publish(self.cls["tf"](transforms=[t]))
        if st.scan is not None:
            self.scan_pub.publish(
                convert.laserscan_to_ros(st.scan, self.cls["scan"], now, LASER_FRAME)
            )
        for ev in st.bumper_events:
            self.bump_pub.publish(convert.bumper_to_ros(ev, self.cls["bump"]))

    def _sleep_until(self, t_wall: float) -> float:
        lag = t_wall - time.monotonic()
        if lag > 0:
            time.sleep(lag)
            return t_wall
        return time.monotonic()  # fell behind: don't race to catch up

    def spin(self) -> None:
        """Step at `speed` × real time until ROS shuts down (wall-clock pacing: this is the clock).

        `/clock` ticks `CLOCK_STEPS` times per step, so a listener's 20 Hz timer — the
        explorer's `map → odom` — finds a new time at each of its periods.
        """
        dt_s = self.config.sim.dt_s
        n = CLOCK_STEPS if self.clock_pub is not None else 1
        period_s = dt_s / self.speed / n
        if self.clock_pub is not None:  # time starts before the first tick
            self.clock_pub.publish(self.cls["clock"](clock=self._stamp(0.0)))
        self.publish_static()
        t_next = time.monotonic()
        while not self.rospy.is_shutdown():
            self.tick()
            for k in range(1, n + 1):
                t_next = self._sleep_until(t_next + period_s)
                if k < n and self.clock_pub is not None:
                    t = self._stamp(self.step.t_s + k * dt_s / n)
                    self.clock_pub.publish(self.cls["clock"](clock=t))


def run_sim(world: World, config: MazebotConfig, seed: int, speed: float, argv: list[str]) -> None:
    rospy = import_ros()
    wait_for_master(argv)
    rospy.init_node("mazebot_sim", argv=argv)
    node = SimNode(world, config, seed, speed)
    clock = "publishing /clock" if node.sim_time else "wall clock (set /use_sim_time for /clock)"
    rospy.loginfo(f"mazebot sim: world {world.name}, {speed:g}x, {clock}")
    node.spin()
