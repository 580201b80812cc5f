"""Finding ROS 1's Python libraries (Debian's ros-core and python3-rospy live in the system
Python's dist-packages). They are appended to `sys.path` — after our own environment, so our
numpy and friends win — only when `rospy` is not importable already.

`wait_for_master` asks the ROS master (ROS_MASTER_URI) for a few seconds before a node starts,
since rospy's own `init_node` would retry forever; no master is a one-line error.
"""

from __future__ import annotations

import importlib
import os
import socket
import sys
import time
from types import ModuleType

from mazebot.errors import MazebotError

SYSTEM_DIST = "/usr/lib/python3/dist-packages"
MESSAGE_MODULES = ("sensor_msgs.msg", "nav_msgs.msg", "geometry_msgs.msg", "tf2_msgs.msg",
                   "visualization_msgs.msg", "std_srvs.srv", "tf2_ros")  # fmt: skip
DEBIAN_PACKAGES = ("ros-core python3-rospy python3-sensor-msgs python3-nav-msgs "
                   "python3-geometry-msgs python3-tf2-msgs python3-tf2-ros "
                   "python3-visualization-msgs python3-std-srvs")  # fmt: skip


class RosUnavailable(MazebotError):
    """ROS 1's Python libraries are not installed."""


def import_ros() -> ModuleType:
    """Return the `rospy` module, or raise a one-line RosUnavailable."""
    try:
        return importlib.import_module("rospy")
    except ModuleNotFoundError:
        pass
    extra = os.environ.get("MAZEBOT_ROS_PYTHONPATH", SYSTEM_DIST)
    for p in extra.split(os.pathsep):
        if p and p not in sys.path:
            sys.path.append(p)
    try:
        for mod in MESSAGE_MODULES:
            importlib.import_module(mod)
        return importlib.import_module("rospy")
    except ModuleNotFoundError as err:
        raise RosUnavailable(
            f"ROS 1 Python libraries not found ({err.name}); install Debian's "
            f"{DEBIAN_PACKAGES} (or set MAZEBOT_ROS_PYTHONPATH)"
        ) from None


class RosMasterUnreachable(MazebotError):
    """No ROS master answers at ROS_MASTER_URI."""


def wait_for_master(
    argv: list[str] | None = None, timeout_s: float = 5.0, poll_s: float = 0.25
) -> None:
    """Return once the ROS master (ROS_MASTER_URI, or a `__master:=` in `argv`) answers;
    RosMasterUnreachable after `timeout_s`."""
    import_ros()
    import rosgraph

    uri = rosgraph.get_master_uri(argv=argv)
    master = rosgraph.Master("/mazebot", master_uri=uri)
    deadline = time.monotonic() + timeout_s
    old_timeout = socket.getdefaulttimeout()
    socket.setdefaulttimeout(1.0)  # an unroutable host must not hang one attempt
    try:
        while True:
            if master.is_online():
                return
            if time.monotonic() >= deadline:
                break
            time.sleep(poll_s)
    finally:
        socket.setdefaulttimeout(old_timeout)
    raise RosMasterUnreachable(
        f"ROS_MASTER_URI={uri}: no ROS master answered within {timeout_s:g} s; start `roscore` "
        "(or set ROS_MASTER_URI to the robot's master) and try again"
    )
