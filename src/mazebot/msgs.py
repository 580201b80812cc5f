"""Messages: small frozen dataclasses that mirror the ROS messages field for field.

`LaserScan` mirrors sensor_msgs/LaserScan, `Odometry` the 2D part of nav_msgs/Odometry,
`BumperEvent` kobuki_msgs/BumperEvent, `Twist` the planar part of geometry_msgs/Twist;
`Observation` bundles one tick's inputs for the strategies and the governor. Every
message carries its stamp in robot time (seconds); the core never reads a clock, time arrives
with the messages. Arrays inside messages are never mutated after construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from mazebot.angles import wrap_angle


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A planar pose: position in metres, heading in radians (counter-clockwise from +x)."""

    x_m: float = 0.0
    y_m: float = 0.0
    yaw_rad: float = 0.0

    def compose(self, other: Pose2D) -> Pose2D:
        """self ⊕ other: `other` expressed in self's frame, returned in the parent frame."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return Pose2D(
            self.x_m + c * other.x_m - s * other.y_m,
            self.y_m + s * other.x_m + c * other.y_m,
            wrap_angle(self.yaw_rad + other.yaw_rad),
        )

    def inverse(self) -> Pose2D:
        """The pose p⁻¹ such that p ⊕ p⁻¹ is the identity."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return Pose2D(-c * self.x_m - s * self.y_m, s * self.x_m - c * self.y_m, -self.yaw_rad)

    def relative_to(self, base: Pose2D) -> Pose2D:
        """base⁻¹ ⊕ self: this pose seen from `base`."""
        return base.inverse().compose(self)

    def ahead(self, dist_m: float) -> Pose2D:
        """The pose `dist_m` along the heading (negative: behind), same heading: where a sensor
        mounted on the robot's axis sits (the laser at `laser.mount_x_m`). The heading is kept
        as it is, not re-wrapped (unlike `compose`)."""
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return Pose2D(self.x_m + c * dist_m, self.y_m + s * dist_m, self.yaw_rad)


@dataclass(frozen=True, slots=True)
class Twist:
    """A planar velocity command: forward speed (m/s) and yaw rate (rad/s)."""

    linear_x: float = 0.0
    angular_z: float = 0.0


STOP = Twist(0.0, 0.0)


def readonly_f64(values: np.ndarray) -> np.ndarray:
    """`values` as a C-contiguous float64 array that is read-only (a view; copied only when
    the dtype or layout differ): the one array type the kernels that take ranges compile for."""
    view = np.ascontiguousarray(values, dtype=np.float64).view()
    view.flags.writeable = False
    return view


@dataclass(frozen=True, slots=True, eq=False)
class LaserScan:
    """sensor_msgs/LaserScan: beam i points at angle_min + i·angle_increment in the laser frame.

    Ranges outside [range_min, range_max] are NaN (as depthimage_to_laserscan publishes them).
    """

    stamp_s: float
    angle_min: float
    angle_max: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: np.ndarray
    frame_id: str = "laser"

    @property
    def angles_rad(self) -> np.ndarray:
        return self.angle_min + self.angle_increment * np.arange(len(self.ranges))

    @property
    def kernel_ranges(self) -> np.ndarray:
        """The ranges as the compiled kernels take them: C-contiguous float64 and read-only,
        whatever array the scan came with. Numba compiles one machine-code version per
        argument type, and a writable and a read-only array are two types: a scan of the other
        kind would compile a second version in the middle of a run (hundreds of ms, on a
        cold cache)."""
        return readonly_f64(self.ranges)


@dataclass(frozen=True, slots=True)
class Odometry:
    """nav_msgs/Odometry in the plane: pose in the odom frame and twist in the base frame."""

    stamp_s: float
    pose: Pose2D
    twist: Twist = field(default_factory=Twist)


@dataclass(frozen=True, slots=True)
class BumperEvent:
    """kobuki_msgs/BumperEvent."""

    LEFT = 0
    CENTER = 1
    RIGHT = 2
    RELEASED = 0
    PRESSED = 1

    stamp_s: float
    bumper: int
    state: int


# kobuki_msgs/BumperEvent's definition and md5, for the ROS adapter and the bag writer
BUMPER_EVENT_MD5 = "ffe360cd50f14f9251d9844083e72ac5"
BUMPER_EVENT_TEXT = """# Provides a bumper event.
# This message is generated whenever a particular bumper is pressed or released.
# Note that, despite bumper field on SensorState messages, state of MIDDLE bumper is notified.

# bumper
uint8 LEFT   = 0
uint8 CENTER = 1
uint8 RIGHT  = 2

# state
uint8 RELEASED = 0
uint8 PRESSED  = 1

uint8 bumper
uint8 state
"""


BUMPER_NAMES = ("left", "center", "right")


@dataclass(frozen=True, slots=True)
class Observation:
    """What a strategy knows at one tick.

    `odom`: latest odometry (odom frame = start pose as the wheels saw it). `scan`: the latest
    scan (None until the first arrives); `scan_is_new` is True on the tick it arrived.
    `bumpers`: (left, center, right) pressed now. `pose`: the mapper's estimate in the map frame.
    `scan_odom`: the odometry pose the scan was taken at, when that is not `odom`'s (on a robot
    the scan is paired with the odometry at its stamp, and the tick decides on a newer one);
    `scan_pose` is the one to place the scan's returns in the odometry frame with.
    """

    t_s: float
    odom: Odometry
    scan: LaserScan | None
    scan_is_new: bool
    bumpers: tuple[bool, bool, bool]
    pose: Pose2D
    scan_odom: Pose2D | None = None

    @property
    def scan_pose(self) -> Pose2D:
        """The odometry pose the scan was taken at (`odom`'s unless `scan_odom` says)."""
        return self.odom.pose if self.scan_odom is None else self.scan_odom
