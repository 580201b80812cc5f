"""The explorer node's timers at shutdown, with a stand-in for rospy (no master)."""

from __future__ import annotations

import types

import pytest

from mazebot.msgs import Pose2D
from mazebot.ros.explorer_node import ExplorerNode


class ROSException(Exception):
    pass


class _Out:
    def __init__(self, rospy: types.SimpleNamespace) -> None:
        self.rospy, self.sent = rospy, 0

    def map_odom(self, pose: Pose2D, odom_frame: str, stamp: float) -> None:
        if self.rospy.closed:
            raise ROSException("publish() to a closed topic")
        self.sent += 1


def _node(shut_down: bool, closed: bool) -> ExplorerNode:
    """`shut_down`: rospy was asked to shut down. It closes the topics in its client hooks,
    before `is_shutdown()` turns true, so the stand-in's `is_shutdown()` stays false."""
    import threading

    rospy = types.SimpleNamespace(
        is_shutdown=lambda: False,
        core=types.SimpleNamespace(is_shutdown_requested=lambda: shut_down),
        exceptions=types.SimpleNamespace(ROSException=ROSException),
        Time=types.SimpleNamespace(now=lambda: 10.0),
        Duration=lambda s: s,
        closed=closed,
    )
    node = object.__new__(ExplorerNode)  # the timer callback alone, no master
    node.rospy, node.brain, node.lock = rospy, object(), threading.Lock()
    node.map_odom, node.frames, node.last_tf_stamp = Pose2D(), ("odom",), None
    node.s = types.SimpleNamespace(transform_tolerance=0.1)
    node.out = _Out(rospy)  # type: ignore[assignment]
    return node


def test_the_transform_timer_is_quiet_once_rospy_shuts_down() -> None:
    """rospy closes the topics while a timer may still fire: that is no traceback in the log
    (the live-simulator ROS test caught one), but a closed topic while running still is."""
    running = _node(shut_down=False, closed=False)
    running._publish_tf(None)
    assert running.out.sent == 1  # type: ignore[attr-defined]
    _node(shut_down=True, closed=True)._publish_tf(None)  # no raise
    raced = _node(shut_down=False, closed=True)
    with pytest.raises(ROSException):
        raced._publish_tf(None)


def test_the_control_tick_is_quiet_once_rospy_shuts_down() -> None:
    """The tick publishes the twist: the same race, the same answer."""

    def closed_topic(_event: object) -> None:
        raise ROSException("publish() to a closed topic")

    stopping = _node(shut_down=True, closed=True)
    stopping._tick_once = closed_topic  # type: ignore[method-assign]
    stopping._tick(None)  # no raise
    running = _node(shut_down=False, closed=True)
    running._tick_once = closed_topic  # type: ignore[method-assign]
    with pytest.raises(ROSException):
        running._tick(None)
