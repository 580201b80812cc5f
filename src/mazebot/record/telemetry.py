"""The telemetry stream: its JSON-lines format, the recorder every run writes, and the reader.

Format `mazebot-telemetry` version 1 (docs/telemetry.md): UTF-8 JSON, one object per line, each
with a "type": first a "header", then "map" and "frame" records in time order (a frame shows
the most recent map record before it; maps are written when they changed, at most once per
`map_period_s` of robot time, and once more at the end), and an "end" record when the run
closed cleanly. The live dashboard sends exactly these objects over its WebSocket, so the
replay server can stream a recording's lines unchanged.

Guarantees: every line is strict JSON (non-finite numbers become null, numpy values become plain
numbers and lists); maps are int8 grids compressed with zlib and base64-encoded; scan ranges are
little-endian uint16 millimetres, 0 meaning no return (NaN); the recording is written to
`telemetry.jsonl.part` and renamed to `telemetry.jsonl` on close, so a complete file is never
half-written (`mazebot.record.telemetry_reader` reads both, and drops a torn last line).
"""

from __future__ import annotations

import base64
import json
import math
import os
import zlib
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import orjson

from mazebot.mapping.grid import UNKNOWN, OccupancyGrid
from mazebot.msgs import LaserScan, Pose2D, Twist
from mazebot.telemetry import Frame

FORMAT = "mazebot-telemetry"
FORMAT_VERSION = 1
FILE_NAME = "telemetry.jsonl"
PART_SUFFIX = ".part"


# ---------------------------------------------------------------- encoding helpers


def _default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, (set, frozenset)):
        return sorted(obj)
    return str(obj)


def _sanitise(obj: Any) -> Any:
    """A copy of `obj` with non-finite floats replaced by None (strict JSON has no NaN)."""
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _sanitise(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_sanitise(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _sanitise(obj.tolist())
    return obj


def _dumps_std(record: dict[str, Any]) -> str:
    try:
        return json.dumps(record, separators=(",", ":"), allow_nan=False, default=_default)
    except ValueError:
        return json.dumps(
            _sanitise(json.loads(json.dumps(record, default=_default))),
            separators=(",", ":"),
            allow_nan=False,
        )


_OPTIONS = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_NON_STR_KEYS


def dumps(record: dict[str, Any]) -> str:
    """Compact strict JSON for one record (no NaN/Infinity: those become null)."""
    try:
        return orjson.dumps(record, default=_default, option=_OPTIONS).decode("utf-8")
    except (TypeError, orjson.JSONEncodeError):  # e.g. an int beyond 64 bits
        return _dumps_std(record)


def known_bounds(data: np.ndarray) -> tuple[int, int, int, int]:
    """(row0, col0, rows, cols) of the smallest rectangle holding every known cell."""
    rows = np.flatnonzero(data.max(axis=1) > UNKNOWN)  # unknown (-1) is the smallest code
    if rows.size == 0:
        return 0, 0, 0, 0
    band = data[rows[0] : rows[-1] + 1]
    cols = np.flatnonzero(band.max(axis=0) > UNKNOWN)
    return int(rows[0]), int(cols[0]), int(rows[-1] - rows[0] + 1), int(cols[-1] - cols[0] + 1)


def encode_map(grid: OccupancyGrid, map_version: int, t_s: float) -> dict[str, Any]:
    """A "map" record: the known part of the grid (the smallest rectangle holding every known
    cell; all else is unknown), int8, row 0 = lowest y, zlib-compressed, base64-encoded.
    `full` gives the whole grid's geometry [width, height, origin_x_m, origin_y_m]."""
    full = np.asarray(grid.data, dtype=np.int8)
    r0, c0, h, w = known_bounds(full)
    crop = np.ascontiguousarray(full[r0 : r0 + h, c0 : c0 + w])
    res = float(grid.resolution_m)
    return {
        "type": "map",
        "t_s": round(float(t_s), 3),
        "map_version": int(map_version),
        "resolution_m": res,
        "origin_x_m": round(float(grid.origin_x_m) + c0 * res, 6),
        "origin_y_m": round(float(grid.origin_y_m) + r0 * res, 6),
        "width": w,
        "height": h,
        "full": [int(full.shape[1]), int(full.shape[0]), grid.origin_x_m, grid.origin_y_m],
        "encoding": "int8-zlib-base64",
        "data": base64.b64encode(zlib.compress(crop.tobytes(), 1)).decode("ascii"),
    }


def decode_map(record: dict[str, Any], *, full: bool = False) -> OccupancyGrid:
    """The OccupancyGrid of a "map" record: its known rectangle, or (`full`) the whole grid."""
    raw = zlib.decompress(base64.b64decode(record["data"]))
    h, w, res = int(record["height"]), int(record["width"]), float(record["resolution_m"])
    data = np.frombuffer(raw, dtype=np.int8).reshape(h, w).copy()
    ox, oy = float(record["origin_x_m"]), float(record["origin_y_m"])
    if not full:
        return OccupancyGrid(res, ox, oy, data)
    fw, fh, fox, foy = record["full"]
    out = np.full((int(fh), int(fw)), UNKNOWN, dtype=np.int8)
    c0, r0 = round((ox - fox) / res), round((oy - foy) / res)
    out[r0 : r0 + h, c0 : c0 + w] = data
    return OccupancyGrid(res, float(fox), float(foy), out)


def encode_ranges(ranges: np.ndarray) -> str:
    """Ranges (m, NaN = no return) as base64 of little-endian uint16 millimetres, 0 = none."""
    mm = np.asarray(ranges, dtype=np.float64) * 1000.0
    mm[~((mm > 0.0) & (mm < np.inf))] = 0.0  # NaN, ±inf (REP 117: no return), ≤ 0
    np.minimum(mm, 65535.0, out=mm)  # beyond 65.5 m: clipped
    mm += 0.5  # round to the nearest millimetre
    return base64.b64encode(mm.astype("<u2").tobytes()).decode("ascii")


def decode_ranges(text: str) -> np.ndarray:
    """The float32 ranges in metres of `encode_ranges` output (NaN where there was none)."""
    mm = np.frombuffer(base64.b64decode(text), dtype="<u2").astype(np.float32)
    out = mm / np.float32(1000.0)
    out[mm == 0] = np.nan
    return out


def _pose(p: Pose2D | None) -> list[float] | None:
    if p is None:
        return None
    return [round(p.x_m, 4), round(p.y_m, 4), round(p.yaw_rad, 5)]


def _twist(t: Twist) -> list[float]:
    return [round(t.linear_x, 4), round(t.angular_z, 4)]


def encode_scan(scan: LaserScan) -> dict[str, Any]:
    return {
        "stamp_s": round(scan.stamp_s, 4),
        "angle_min": scan.angle_min,
        "angle_increment": scan.angle_increment,
        "range_min": scan.range_min,
        "range_max": scan.range_max,
        "ranges_mm": encode_ranges(scan.ranges),
    }


class FrameEncoder:
    """Turns Frames into "frame" records and keeps the run's running counts.

    `observe` must see every frame (even those a sink does not send) so the counts stay right:
    `bumps` counts presses (a bumper going from released to pressed), `violation_ticks` the
    ticks that broke the speed rule (simulation only; None on a robot).
    """

    def __init__(self) -> None:
        self.bumps = 0
        self.violation_ticks: int | None = None
        self._prev_bumpers = (False, False, False)

    def observe(self, frame: Frame) -> None:
        b = frame.bumpers
        for now, before in zip(b, self._prev_bumpers, strict=True):
            if now and not before:
                self.bumps += 1
        self._prev_bumpers = (bool(b[0]), bool(b[1]), bool(b[2]))
        if frame.violation is not None:
            self.violation_ticks = (self.violation_ticks or 0) + int(bool(frame.violation))

    def encode(
        self,
        frame: Frame,
        *,
        include_scan: bool,
        bumpers: tuple[bool, bool, bool] | None = None,
    ) -> dict[str, Any]:
        """The "frame" record (call `observe(frame)` first). `bumpers` overrides the state
        shown (a live sink that skips frames latches presses it skipped)."""
        b = frame.bumpers if bumpers is None else bumpers
        return {
            "type": "frame",
            "t_s": round(frame.t_s, 3),
            "time_limit_s": frame.time_limit_s,
            "pose": _pose(frame.pose),
            "odom_pose": _pose(frame.odom_pose),
            "true_pose": _pose(frame.true_pose_map),
            "cmd": _twist(frame.cmd),
            "desired": _twist(frame.desired),
            "velocity": _twist(frame.velocity),
            "bumpers": [bool(b[0]), bool(b[1]), bool(b[2])],
            "bumps": self.bumps,
            "strategy": frame.strategy,
            "status": frame.status,
            "map_version": int(frame.map_version),
            "scan_is_new": bool(frame.scan_is_new),
            "scan": encode_scan(frame.scan) if include_scan and frame.scan is not None else None,
            "coverage": None if frame.coverage is None else round(float(frame.coverage), 4),
            "violation": None if frame.violation is None else bool(frame.violation),
            "violation_ticks": self.violation_ticks,
            "min_obstacle_edge_m": frame.min_obstacle_edge_m,
            "strategy_state": frame.strategy_state,
            "safety_state": frame.safety_state,
            "extra": frame.extra,
        }

    def encode_text(
        self,
        frame: Frame,
        *,
        include_scan: bool,
        bumpers: tuple[bool, bool, bool] | None = None,
    ) -> str:
        """`dumps(encode(...))`: one frame's line."""
        return dumps(self.encode(frame, include_scan=include_scan, bumpers=bumpers))


def dumps_value(value: Any) -> str:
    """Strict compact JSON of one value (non-finite numbers become null)."""
    return dumps({"v": value})[5:-1]


def header_record(frame: Frame, meta: dict[str, Any] | None = None) -> dict[str, Any]:
    return {
        "type": "header",
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "tick_s": frame.tick_s,
        "time_limit_s": frame.time_limit_s,
        "robot_radius_m": frame.robot_radius_m,  # the dashboard draws the config's robot
        "laser_mount_x_m": frame.laser_mount_x_m,
        "strategy": frame.strategy,
        "simulated": frame.true_pose_map is not None,
        "meta": meta or {},
    }


# ---------------------------------------------------------------- the recorder


class TelemetryRecorder:
    """A FrameSink writing RUN_DIR/telemetry.jsonl: one line per frame, maps when they change.

    A map is written when `map_version` differs from the last one written and at least
    `map_period_s` of robot time has passed since (0 = every change); the final map is always
    written on close. Call `close()` at the end of the run (also after Ctrl-C): it writes the
    "end" record and renames the file into place.
    """

    def __init__(
        self,
        run_dir: str | os.PathLike[str],
        *,
        map_period_s: float = 1.0,
        meta: dict[str, Any] | None = None,
        file_name: str = FILE_NAME,
    ) -> None:
        self.path = Path(run_dir) / file_name
        self._part = self.path.with_name(self.path.name + PART_SUFFIX)
        self._map_period_s = float(map_period_s)
        self._meta = meta
        self._encoder = FrameEncoder()
        self._file: TextIO | None = None
        self._closed = False
        self._last_map_version: int | None = None
        self._last_map_t_s = -math.inf
        self._last_frame: Frame | None = None
        self.frames_written = 0
        self.maps_written = 0

    def _open(self, frame: Frame) -> TextIO:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        f = open(self._part, "w", encoding="utf-8", buffering=1 << 20)  # noqa: SIM115
        f.write(dumps(header_record(frame, self._meta)) + "\n")
        return f

    def _write_map(self, f: TextIO, frame: Frame) -> None:
        f.write(dumps(encode_map(frame.grid, frame.map_version, frame.t_s)) + "\n")
        self._last_map_version = frame.map_version
        self._last_map_t_s = frame.t_s
        self.maps_written += 1

    def on_frame(self, frame: Frame) -> None:
        if self._closed:
            return
        f = self._file
        if f is None:
            f = self._file = self._open(frame)
        self._encoder.observe(frame)
        if frame.map_version != self._last_map_version and (
            self._last_map_version is None
            or frame.t_s - self._last_map_t_s >= self._map_period_s - 1e-9
        ):
            self._write_map(f, frame)
        f.write(self._encoder.encode_text(frame, include_scan=frame.scan_is_new) + "\n")
        self._last_frame = frame
        self.frames_written += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        f = self._file
        if f is None:
            return
        last = self._last_frame
        if last is not None and last.map_version != self._last_map_version:
            self._write_map(f, last)
        f.write(dumps({"type": "end", "t_s": None if last is None else last.t_s}) + "\n")
        f.flush()
        os.fsync(f.fileno())
        f.close()
        os.replace(self._part, self.path)
