"""Read a ROS 1 bag into a `RecordedLog` (laser scans, odometry, the laser's mount from /tf_static).

Uses the rosbags library for the bag container and decodes sensor_msgs/LaserScan and
nav_msgs/Odometry from their ROS 1 wire format directly (fast: no per-field Python objects).
Every problem a user can cause (missing file, truncated or corrupt bag, missing topic, a topic
of the wrong type) raises `BagError` with one line naming the file, the topic and the fix.
Scans whose beam count differs from the first scan's are kept (each scan carries its own
geometry) and reported in one warning.
"""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np

from mazebot.errors import BagError, did_you_mean
from mazebot.msgs import LaserScan, Pose2D
from mazebot.slam.log import RecordedLog

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
ODOM_TYPE = "nav_msgs/msg/Odometry"
TF_TYPE = "tf2_msgs/msg/TFMessage"
_HEADER = struct.Struct("<III")
_SCAN_FIELDS = struct.Struct("<7f")
_POSE = struct.Struct("<7d")


def _string_end(raw: bytes, offset: int) -> int:
    (n,) = struct.unpack_from("<I", raw, offset)
    end = offset + 4 + n
    if end > len(raw):
        raise ValueError("string runs past the message end")
    return end


def _header(raw: bytes) -> tuple[float, str, int]:
    _seq, sec, nsec = _HEADER.unpack_from(raw, 0)
    end = _string_end(raw, 12)
    return sec + nsec * 1e-9, raw[16:end].decode("utf-8", "replace"), end


def decode_scan(raw: bytes) -> LaserScan:
    """Decode a ROS 1 sensor_msgs/LaserScan (raises ValueError/struct.error when malformed)."""
    stamp, frame, off = _header(raw)
    a_min, a_max, a_inc, _ti, _st, r_min, r_max = _SCAN_FIELDS.unpack_from(raw, off)
    off += _SCAN_FIELDS.size
    (n,) = struct.unpack_from("<I", raw, off)
    off += 4
    if off + 4 * n > len(raw):
        raise ValueError("ranges run past the message end")
    ranges = np.frombuffer(raw, dtype="<f4", count=n, offset=off).astype(np.float32)
    return LaserScan(stamp, a_min, a_max, a_inc, r_min, r_max, ranges, frame)


def decode_odom(raw: bytes) -> tuple[float, float, float, float]:
    """Decode stamp, x, y, yaw of a ROS 1 nav_msgs/Odometry."""
    stamp, _frame, off = _header(raw)
    off = _string_end(raw, off)  # child_frame_id
    x, y, _z, qx, qy, qz, qw = _POSE.unpack_from(raw, off)
    yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return stamp, x, y, yaw


def decode_tf(raw: bytes) -> list[tuple[str, str, Pose2D]]:
    """Decode a ROS 1 tf2_msgs/TFMessage into (parent, child, planar pose) triples."""
    (count,) = struct.unpack_from("<I", raw, 0)
    off = 4
    out = []
    for _ in range(count):
        _seq, _sec, _nsec = _HEADER.unpack_from(raw, off)
        end = _string_end(raw, off + 12)
        parent = raw[off + 16 : end].decode("utf-8", "replace")
        off = end
        end = _string_end(raw, off)
        child = raw[off + 4 : end].decode("utf-8", "replace")
        off = end
        x, y, _z, qx, qy, qz, qw = _POSE.unpack_from(raw, off)
        off += _POSE.size
        yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        out.append((parent, child, Pose2D(x, y, yaw)))
    return out


def _laser_mount(reader: object, connections: list, frame: str) -> Pose2D | None:
    """The laser's pose on the base from /tf_static (a direct transform to the laser frame)."""
    for _conn, _t, raw in reader.messages(connections=connections):  # type: ignore[attr-defined]
        for _parent, child, pose in decode_tf(raw):
            if child.lstrip("/") == frame.lstrip("/"):
                return pose
    return None


def read_bag(path: str | Path, scan_topic: str = "/scan", odom_topic: str = "/odom") -> RecordedLog:
    """Read scans and odometry of a ROS 1 bag; see the module docstring for the guarantees."""
    from rosbags.rosbag1 import Reader, ReaderError

    p = Path(path)
    if not p.is_file():
        raise BagError(f"{p}: no such bag file; pass the path of a ROS 1 .bag")
    warnings: list[str] = []
    try:
        with Reader(p) as reader:
            by_topic = {c.topic: c for c in reader.connections}
            for topic, kind, want in (
                (scan_topic, "scan", SCAN_TYPE),
                (odom_topic, "odom", ODOM_TYPE),
            ):
                if topic not in by_topic:
                    raise BagError(
                        f"{p}: no topic '{topic}'{did_you_mean(topic, by_topic)}; "
                        f"topics: {', '.join(sorted(by_topic)) or 'none'}; pass --{kind}-topic"
                    )
                if by_topic[topic].msgtype != want:
                    raise BagError(
                        f"{p}: topic '{topic}' holds {by_topic[topic].msgtype}, not {want}; "
                        f"pass the right --{kind}-topic"
                    )
            scans: list[LaserScan] = []
            odom: list[tuple[float, float, float, float]] = []
            bad = 0
            conns = [by_topic[scan_topic], by_topic[odom_topic]]
            for conn, _t, raw in reader.messages(connections=conns):
                try:
                    if conn.topic == scan_topic:
                        scans.append(decode_scan(raw))
                    else:
                        odom.append(decode_odom(raw))
                except (ValueError, struct.error, UnicodeDecodeError):
                    bad += 1
            if bad:
                warnings.append(f"{p}: skipped {bad} malformed message(s)")
            mount = None
            if "/tf_static" in by_topic and by_topic["/tf_static"].msgtype == TF_TYPE and scans:
                try:
                    mount = _laser_mount(reader, [by_topic["/tf_static"]], scans[0].frame_id)
                except (ValueError, struct.error):  # not fatal: the config mount is used
                    warnings.append(f"{p}: /tf_static unreadable; using the configured laser mount")
    except ReaderError as err:
        raise BagError(
            f"{p}: not a readable ROS 1 bag ({err}); re-record or reindex it (rosbag reindex)"
        ) from None
    except (OSError, struct.error, ValueError, KeyError, IndexError) as err:
        raise BagError(
            f"{p}: corrupt or truncated bag ({type(err).__name__}: {err}); re-record or reindex it"
        ) from None
    return make_log(str(p), scans, odom, mount, warnings, scan_topic)


def make_log(
    source: str,
    scans: list[LaserScan],
    odom: list[tuple[float, float, float, float]],
    mount: Pose2D | None,
    warnings: list[str],
    scan_what: str = "scan",
) -> RecordedLog:
    """Sort, check and pack scans and odometry into a `RecordedLog` (shared by the readers)."""
    if not scans:
        raise BagError(
            f"{source}: no {scan_what} messages; record the laser or pass the right topic"
        )
    if not odom:
        raise BagError(f"{source}: no odometry messages; the filter needs odometry")
    scans.sort(key=lambda s: s.stamp_s)
    n_beams = len(scans[0].ranges)
    odd = sum(1 for s in scans if len(s.ranges) != n_beams)
    if odd:
        warnings.append(
            f"{source}: {odd} scan(s) have a beam count other than the first scan's {n_beams}; "
            "each is used with its own geometry"
        )
    arr = np.array(sorted(odom), dtype=np.float64)
    _, unique = np.unique(arr[:, 0], return_index=True)
    arr = arr[unique]
    return RecordedLog(
        source, tuple(scans), arr[:, 0].copy(), arr[:, 1:].copy(), mount, tuple(warnings)
    )
