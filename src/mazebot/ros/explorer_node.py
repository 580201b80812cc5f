"""`mazebot ros explore`: the explorer as a ROS 1 node — a drop-in for gmapping + explore_lite.

In: `odom` (nav_msgs/Odometry), `scan` (any sensor_msgs/LaserScan: NaN and inf ranges are "no
return"), `mobile_base/events/bumper` (kobuki_msgs/BumperEvent), tf (the laser's mount), and
`~resume` (std_msgs/Bool, as explore_lite) / `~pause` (std_srvs/SetBool) to pause and resume.
Out: see `mazebot.ros.outputs` — commands on `cmd_vel_mux/input/teleop`, `map → odom` on tf,
`map`, `map_metadata`, `dynamic_map`, `~status`, `~path`, `~frontiers`.

Every `sim.dt_s` of ROS time (which follows `/use_sim_time`, e.g. `rosbag play --clock`) one tick
runs the same `Brain` as the simulator (mapper → strategy → governor). The newest scan is sensed
with the odometry at its stamp (`mazebot.ros.odom_at_stamp`: interpolated in the last second of
odometry; a scan whose odometry has not arrived waits a tick, one older than the history is
dropped, both counted in `explore.json`), then the newest odometry, so the scan-to-scan check
(`mapping.scan_jump`) runs here as in simulation. Robot time is the ROS
clock since the first message's stamp, so a silent sensor shows as a stale one: the governor
stops on stale scans, the node on odometry older than `safety.scan_timeout_s`. The laser's mount (`base → scan frame`) is read from tf
once, at the first scan; without it after `~laser_wait` s the TurtleBot 2's mount is used, and
the node says so once. The map is saved (map_server pair, atomically) to `~map_dir` when the
strategy is done, when `~time_limit` is reached and on shutdown (Ctrl-C, rosnode kill), with
`explore.json` beside it (why it ended, the tick-time distribution, maps lost and
re-localisations with their reasons). Thin: conversions,
timers and bookkeeping; every decision is the brain's.
"""

from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from mazebot import heap
from mazebot.brain import Brain
from mazebot.config import MazebotConfig, with_overrides
from mazebot.explore.homing import ReturnHome
from mazebot.msgs import BumperEvent, LaserScan, Odometry, Pose2D
from mazebot.ros import convert
from mazebot.ros.env import import_ros, wait_for_master
from mazebot.ros.kobuki import bumper_event_class
from mazebot.ros.odom_at_stamp import WAIT, OdomHistory
from mazebot.ros.outputs import Outputs
from mazebot.ros.params import ExploreSettings

TOPICS = {
    "odom": "odom",
    "scan": "scan",
    "bumper": "mobile_base/events/bumper",
    "cmd": "cmd_vel_mux/input/teleop",
    "map": "map",
}
PLAN_PERIOD_S = 0.5  # s between ~path / ~frontiers messages


def tick_stats(ticks_ms: list[float]) -> dict[str, float]:
    """The distribution of per-tick work times (ms)."""
    if not ticks_ms:
        return {"n": 0}
    a = np.asarray(ticks_ms)
    q = np.percentile(a, [50, 90, 99])
    return {"n": int(a.size), "mean_ms": round(float(a.mean()), 2), "p50_ms": round(float(q[0]), 2),
            "p90_ms": round(float(q[1]), 2), "p99_ms": round(float(q[2]), 2),
            "max_ms": round(float(a.max()), 2)}  # fmt: skip


class ExplorerNode:
    def __init__(self, config: MazebotConfig, settings: ExploreSettings) -> None:
        self.rospy = rospy = import_ros()
        import tf2_ros
        from nav_msgs.msg import Odometry as RosOdometry
        from sensor_msgs.msg import LaserScan as RosScan
        from std_msgs.msg import Bool
        from std_srvs.srv import SetBool, SetBoolResponse

        self.config, self.s = config, settings
        self._set_bool_response = SetBoolResponse
        self.out = Outputs(rospy, settings.map_frame)
        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.lock = threading.Lock()  # the latest messages
        self.brain_lock = threading.Lock()  # the brain and the end of the run
        self.brain: Brain | None = None
        self.mount: Pose2D | None = None
        self.t0_s: float | None = None
        self.odom: Odometry | None = None
        self.odom_stamp: Any = None
        self.history = OdomHistory()  # each scan is paired with the odometry at its stamp
        self.pairing = {"interpolated": 0, "nearest": 0, "waited": 0}  # scans, how paired
        self.scans_dropped: dict[str, int] = {}  # scans never sensed, by reason
        self.frames = (settings.odom_frame or "odom", settings.base_frame or "base_footprint")
        self.scan: LaserScan | None = None
        self.scan_waits = False  # the scan held waits for the odometry at its stamp
        self.first_scan_s: float | None = None
        self.bumpers = [False, False, False]
        self.map_odom = Pose2D()
        self.last_tf_stamp: Any = None
        self.last_map_s, self.last_map_version = -1e9, -1
        self.last_plan_s = -1e9
        self.paused = False
        self.homing = False  # driving back to the start (~return_home)
        self.stale_odom = False
        self.ended: str | None = None
        self.ticks_ms: list[float] = []  # the whole tick's work: sense + decide
        self.sense_ms: list[float] = []  # the mapper's share (SLAM update)
        self.late_ticks = 0
        rospy.Subscriber(TOPICS["odom"], RosOdometry, self._on_odom, queue_size=5)
        rospy.Subscriber(TOPICS["scan"], RosScan, self._on_scan, queue_size=2)
        rospy.Subscriber(TOPICS["bumper"], bumper_event_class(), self._on_bumper, queue_size=10)
        rospy.Subscriber("~resume", Bool, lambda m: self._pause(not m.data), queue_size=2)
        rospy.Service("~pause", SetBool, self._on_pause)
        self.out.set_status("starting")
        rospy.on_shutdown(lambda: self.end("shutdown"))
        self.tf_timer = rospy.Timer(
            rospy.Duration(settings.transform_publish_period), self._publish_tf
        )
        self.timer = rospy.Timer(rospy.Duration(config.sim.dt_s), self._tick)

    # -- callbacks: convert and store, nothing else ----------------------------------------
    def _t0(self, stamp_s: float) -> float:
        if self.t0_s is None:
            self.t0_s = stamp_s
        return self.t0_s

    def _on_odom(self, msg: Any) -> None:
        with self.lock:
            self.odom = convert.odometry_from_ros(msg, self._t0(convert.stamp_s(msg.header)))
            self.history.add(self.odom)
            self.odom_stamp = msg.header.stamp
            if not self.s.odom_frame and msg.header.frame_id:
                self.frames = (msg.header.frame_id.lstrip("/"), self.frames[1])
            if not self.s.base_frame and msg.child_frame_id:
                self.frames = (self.frames[0], msg.child_frame_id.lstrip("/"))

    def _on_scan(self, msg: Any) -> None:
        with self.lock:
            if self.scan is not None and self.scan_waits:
                self._drop("no odometry at its stamp before the next scan")
            self.scan = convert.laserscan_from_ros(msg, self._t0(convert.stamp_s(msg.header)))
            self.scan_waits = False

    def _drop(self, reason: str) -> None:
        self.scans_dropped[reason] = self.scans_dropped.get(reason, 0) + 1

    def _pair(self, scan: LaserScan) -> Odometry | None:
        """The odometry at the scan's stamp; None: it waits for that odometry (kept for the
        next tick unless a newer scan comes first) or it is dropped (counted)."""
        with self.lock:
            p = self.history.at(scan.stamp_s)
            if p.how == WAIT:
                if self.scan is None:  # no newer scan since: it waits for the next tick
                    self.scan, self.scan_waits = scan, True
                    self.pairing["waited"] += 1
                else:
                    self._drop("no odometry at its stamp before the next scan")
                return None
            if p.odom is None:  # older than the odometry kept
                self._drop(p.how)
                return None
            self.pairing[p.how] += 1
            return p.odom

    def _on_bumper(self, msg: Any) -> None:
        ev = convert.bumper_from_ros(msg, 0.0)
        if 0 <= ev.bumper < 3:
            with self.lock:
                self.bumpers[ev.bumper] = ev.state == BumperEvent.PRESSED

    def _pause(self, paused: bool) -> None:
        if paused != self.paused:
            self.paused = paused
            self.rospy.loginfo("mazebot: exploration " + ("paused" if paused else "resumed"))

    def _on_pause(self, req: Any) -> Any:
        self._pause(bool(req.data))
        return self._set_bool_response(success=True, message="paused" if req.data else "resumed")

    # -- the laser's mount, once -----------------------------------------------------------
    def _resolve_mount(self, scan: LaserScan, now_s: float) -> Pose2D | None:
        base = self.frames[1]
        frame = scan.frame_id.lstrip("/")
        try:
            t = self.tf_buffer.lookup_transform(base, frame, self.rospy.Time(0))
            mount = convert.pose_from_transform(t.transform)
            self.rospy.loginfo(
                f"mazebot: laser '{frame}' at x {mount.x_m:.3f} m, y {mount.y_m:.3f} m, "
                f"yaw {mount.yaw_rad:.3f} rad on '{base}' (from tf)"
            )
            if abs(mount.y_m) > 0.02:
                self.rospy.logwarn(
                    f"mazebot: the laser's sideways offset {mount.y_m:.3f} m is ignored"
                )
            return mount
        except Exception as err:  # tf2 raises several lookup errors; all mean "not yet"
            if self.first_scan_s is None:
                self.first_scan_s = now_s
            if now_s - self.first_scan_s < self.s.laser_wait:
                return None
            mount = Pose2D(self.config.laser.mount_x_m, 0.0, 0.0)
            self.rospy.logwarn(
                f"mazebot: no tf from '{base}' to the laser frame '{frame}' ({type(err).__name__}); "
                f"using the TurtleBot 2's Kinect mount (x {mount.x_m} m); publish it on tf to "
                "use yours"
            )
            return mount

    def _make_brain(self, mount: Pose2D) -> Brain:
        overrides = {"laser.mount_x_m": mount.x_m}
        config = with_overrides(self.config, overrides, "tf")
        return Brain(config, self.s.strategy, self.s.mapper, self.s.seed)

    # -- the tick --------------------------------------------------------------------------
    def _tick(self, event: Any) -> None:
        try:
            self._tick_once(event)
        except self.rospy.exceptions.ROSException:  # a topic closed as rospy shuts down
            if not self._stopping():
                raise

    def _tick_once(self, event: Any) -> None:
        with self.lock:
            odom, scan, bumpers, stamp = self.odom, self.scan, tuple(self.bumpers), self.odom_stamp
            self.scan = None
        if odom is None or self.ended is not None:
            return
        if event is not None and event.last_duration is not None:
            self.late_ticks += int(event.last_duration > self.config.sim.dt_s)
        with self.brain_lock:
            if self.ended is not None:
                return
            if self.brain is None:
                mount = None if scan is None else self._resolve_mount(scan, odom.stamp_s)
                if mount is None:
                    self.out.twist()
                    return
                self.mount, self.brain = mount, self._make_brain(mount)
            t_s = self.rospy.get_time() - (self.t0_s or 0.0)  # robot time by the ROS clock
            if self.s.time_limit > 0 and t_s >= self.s.time_limit:
                self._end_locked("time")
                return
            if t_s - odom.stamp_s > self.config.safety.scan_timeout_s:
                self._stale_odom(t_s - odom.stamp_s)
                return
            self.stale_odom = False
            t_work = time.perf_counter()
            at_scan = None if scan is None else self._pair(scan)  # (a waiting scan as it came)
            if scan is not None and at_scan is not None:  # the scan at the odometry of its stamp
                assert self.mount is not None
                self.brain.sense(at_scan, convert.rotate_scan(scan, self.mount.yaw_rad))
            if at_scan is None or odom.stamp_s > at_scan.stamp_s:  # then the newest odometry
                self.brain.sense(odom, None)
            self.sense_ms.append(1e3 * (time.perf_counter() - t_work))
            if self.paused:
                self.ticks_ms.append(1e3 * (time.perf_counter() - t_work))
                self.out.twist()
                self.out.set_status("paused")
                status, d = "paused", None
            else:
                d = self.brain.decide(t_s, odom, bumpers)  # type: ignore[arg-type]
                self.ticks_ms.append(1e3 * (time.perf_counter() - t_work))
                self.out.twist(d.twist.linear_x, d.twist.angular_z)
                status = d.output.status
                self.out.set_status("returning" if self.homing and status != "done" else status)
            with self.lock:
                self.map_odom = convert.map_to_odom(self.brain.pose, odom.pose)
            self._publish_map(odom.stamp_s, stamp)
            if d is not None and odom.stamp_s - self.last_plan_s >= PLAN_PERIOD_S:
                self.last_plan_s = odom.stamp_s
                self.out.plan(d.output.telemetry, stamp)
            if status == "done" and self.s.return_home and not self.homing:
                self.rospy.loginfo("mazebot: the maze is explored; returning to the start pose")
                self.homing = True
                self.brain.strategy = ReturnHome(self.config.strategies.frontier)
                self.out.set_status("returning")
            elif status == "done":
                where = "back at the start" if self.homing else "the maze is explored"
                self.rospy.loginfo(f"mazebot: {where}")
                self._end_locked("done")

    def _stale_odom(self, age_s: float) -> None:
        """No odometry for longer than a scan may be missing: stop, say so once."""
        self.out.twist()
        self.out.set_status("stale_odom")
        if not self.stale_odom:
            self.stale_odom = True
            self.rospy.logwarn(f"mazebot: no odometry for {age_s:.1f} s; stopped until it returns")

    def _publish_map(self, t_s: float, stamp: Any, force: bool = False) -> None:
        assert self.brain is not None
        version = self.brain.map_version  # a new map after a lost one counts
        due = t_s - self.last_map_s >= self.s.map_update_interval
        if version != self.last_map_version and (due or force):
            self.last_map_s, self.last_map_version = t_s, version
            self.out.grid(self.brain.mapper.grid(), stamp)

    def _stopping(self) -> bool:
        """rospy closes the topics in its client hooks, before `is_shutdown()` turns true.

        After "done" the node keeps spinning and keeps `map -> odom` on tf, for RViz.
        """
        return bool(self.rospy.core.is_shutdown_requested())

    def _publish_tf(self, _event: Any) -> None:
        if self.brain is None or self._stopping():
            return
        with self.lock:
            pose, odom_frame = self.map_odom, self.frames[0]
        stamp = self.rospy.Time.now() + self.rospy.Duration(self.s.transform_tolerance)
        if self.last_tf_stamp is not None and stamp <= self.last_tf_stamp:
            return  # simulated time moves in steps: one transform per stamp (tf2 drops repeats)
        self.last_tf_stamp = stamp
        try:
            self.out.map_odom(pose, odom_frame, stamp)
        except self.rospy.exceptions.ROSException:  # the topic closed as rospy shuts down
            if not self._stopping():
                raise

    # -- the end: stop, save ----------------------------------------------------------------
    def end(self, reason: str) -> None:
        with self.brain_lock:
            self._end_locked(reason)

    def _end_locked(self, reason: str) -> None:
        if self.ended is not None:
            return
        self.ended = reason
        self.timer.shutdown()
        try:
            self.out.twist()
            self.out.set_status(reason)
            if self.brain is not None and self.odom_stamp is not None:
                self._publish_map(1e18, self.odom_stamp, force=True)
        except Exception:  # publishing after rospy shut down: the map file matters more
            pass
        self._save(reason)

    def _save(self, reason: str) -> None:
        if not self.s.map_dir or self.brain is None:
            self.rospy.loginfo(f"mazebot: ended ({reason}); no map saved")
            return
        from mazebot.atomic import atomic_write_text
        from mazebot.record.mapfile import write_map

        d = Path(self.s.map_dir).expanduser()
        try:
            d.mkdir(parents=True, exist_ok=True)
            pgm, yml = write_map(self.brain.mapper.grid(), d)
        except OSError as err:
            self.rospy.logerr(f"mazebot: ended ({reason}); cannot save the map in {d}: {err}")
            return
        odom = self.odom
        mount = self.mount
        report = {
            "end_reason": reason,
            "robot_time_s": None if odom is None else round(odom.stamp_s, 3),
            "strategy": self.s.strategy,
            "mapper": self.s.mapper,
            "seed": self.s.seed,
            "laser_mount": None if mount is None else [mount.x_m, mount.y_m, mount.yaw_rad],
            "returned_home": self.homing and reason == "done",
            "tick_work": tick_stats(self.ticks_ms),
            "sense_work": tick_stats(self.sense_ms),
            "late_ticks": self.late_ticks,
            "scan_pairing": self.pairing | {"out_of_order_odometry": self.history.out_of_order},
            "scans_dropped": self.scans_dropped,
            "maps_lost": self.brain.maps_lost,
            "relocalisations": self.brain.relocalisation_record(
                0.0 if odom is None else odom.stamp_s
            ),
            "tick_work_ms": [round(v, 3) for v in self.ticks_ms],
        }
        atomic_write_text(d / "explore.json", json.dumps(report) + "\n")
        self.rospy.loginfo(f"mazebot: ended ({reason}); saved {yml} and {pgm.name}")


def check_map_dir(map_dir: str) -> None:
    """Fail at the start, not at the end, when the map cannot be saved where asked."""
    if not map_dir:
        return
    from mazebot.errors import ConfigError

    d = Path(map_dir).expanduser()
    try:
        d.mkdir(parents=True, exist_ok=True)
        probe = d / f".mazebot-write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise ConfigError(
            f"~map_dir / --map-dir: cannot write the map to {d} ({err.strerror}); pick another folder"
        ) from None


def run_explorer(config: MazebotConfig, settings: ExploreSettings, argv: list[str]) -> None:
    from mazebot.plugins import check_mapper, check_strategy
    from mazebot.ros.params import node_config, read_settings

    rospy = import_ros()
    wait_for_master(argv)
    rospy.init_node("mazebot_explorer", argv=argv, disable_signals=False)
    settings = read_settings(rospy.get_param, settings)
    check_strategy(settings.strategy, "~strategy / --strategy")
    check_mapper(settings.mapper, "~mapper / --mapper")
    if settings.mapper == "truth":
        from mazebot.errors import ConfigError

        raise ConfigError("~mapper / --mapper: 'truth' exists only in simulation; use slam or odom")
    check_map_dir(settings.map_dir)
    node = ExplorerNode(node_config(config, settings), settings)
    rospy.loginfo(
        f"mazebot explorer: strategy {settings.strategy}, mapper {settings.mapper}, "
        f"map to {settings.map_dir or '(not saved)'}"
    )
    heap.settle()  # no full garbage collection of the set-up inside a control tick
    rospy.spin()
    node.end("shutdown")
