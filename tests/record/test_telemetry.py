"""The telemetry format and recorder: round trips, map throttling, strict JSON, atomic files."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from mazebot.mapping.grid import OccupancyGrid
from mazebot.monitor.synthetic import synthetic_frames
from mazebot.record.telemetry import (
    FILE_NAME,
    FORMAT,
    FrameEncoder,
    TelemetryRecorder,
    decode_map,
    decode_ranges,
    dumps,
    encode_map,
    encode_ranges,
    known_bounds,
)


def _strict(line: str) -> dict:
    def refuse(name: str) -> None:
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(line, parse_constant=refuse)


def record(tmp_path: Path, n: int, **kw: object) -> tuple[list[dict], list]:
    frames = list(synthetic_frames(n))
    rec = TelemetryRecorder(tmp_path, **kw)  # type: ignore[arg-type]
    for f in frames:
        rec.on_frame(f)
    rec.close()
    lines = (tmp_path / FILE_NAME).read_text().splitlines()
    return [_strict(x) for x in lines], frames


def test_header_one_line_per_frame_and_end(tmp_path: Path) -> None:
    recs, frames = record(tmp_path, 50, meta={"seed": 7})
    assert recs[0]["type"] == "header" and recs[0]["format"] == FORMAT
    assert recs[0]["version"] == 1 and recs[0]["meta"] == {"seed": 7}
    assert recs[0]["strategy"] == "grid" and recs[0]["simulated"] is True
    assert recs[-1] == {"type": "end", "t_s": pytest.approx(4.9)}
    body = [r for r in recs[1:-1] if r["type"] == "frame"]
    assert len(body) == 50
    f0, r0 = frames[10], body[10]
    assert r0["t_s"] == pytest.approx(f0.t_s)
    assert r0["pose"] == pytest.approx([f0.pose.x_m, f0.pose.y_m, f0.pose.yaw_rad], abs=1e-4)
    assert r0["cmd"] == [0.2, 0.2] and r0["bumpers"] == [False, False, False]
    assert r0["strategy_state"]["perception_grid"][12][12] == -2  # numpy -> plain lists
    assert body[31]["bumpers"] == [False, True, False] and body[31]["status"] == "bumper"
    assert body[-1]["bumps"] == 1 and body[-1]["violation_ticks"] == 1
    assert not (tmp_path / (FILE_NAME + ".part")).exists()


def test_maps_only_when_the_version_changes_and_at_most_every_period(tmp_path: Path) -> None:
    recs, frames = record(tmp_path, 100, map_period_s=0.0)
    versions = [r["map_version"] for r in recs if r["type"] == "map"]
    assert versions == sorted(set(f.map_version for f in frames))  # each change once
    recs, frames = record(tmp_path, 100, map_period_s=1.0)
    maps = [r for r in recs if r["type"] == "map"]
    times = [m["t_s"] for m in maps[:-1]]  # the last is the final map, written on close
    assert all(b - a >= 1.0 - 1e-6 for a, b in itertools.pairwise(times))
    assert maps[-1]["map_version"] == frames[-1].map_version  # the final map is always there
    # a map record always precedes the frames that show it
    kinds = [r["type"] for r in recs]
    assert kinds.index("map") < kinds.index("frame")


def test_map_round_trip_keeps_every_cell(tmp_path: Path) -> None:
    data = np.full((200, 300), -1, dtype=np.int8)
    data[50:90, 120:200] = 0
    data[60, 130:150] = 100
    data[70, 140] = 37
    grid = OccupancyGrid(0.05, -7.5, -5.0, data)
    rec = encode_map(grid, 3, 1.25)
    assert (rec["width"], rec["height"]) == (80, 40)  # only the known rectangle is sent
    assert rec["origin_x_m"] == pytest.approx(-7.5 + 120 * 0.05)
    assert rec["origin_y_m"] == pytest.approx(-5.0 + 50 * 0.05)
    back = decode_map(_strict(dumps(rec)), full=True)
    assert np.array_equal(back.data, data)
    assert (back.origin_x_m, back.origin_y_m, back.resolution_m) == (-7.5, -5.0, 0.05)
    crop = decode_map(rec)
    assert crop.value_at(-7.5 + 130.5 * 0.05, -5.0 + 60.5 * 0.05) == 100
    assert len(rec["data"]) < 1000  # compressed


def test_an_all_unknown_map_encodes_empty() -> None:
    grid = OccupancyGrid(0.05, 0.0, 0.0, np.full((40, 40), -1, dtype=np.int8))
    assert known_bounds(grid.data) == (0, 0, 0, 0)
    rec = encode_map(grid, 0, 0.0)
    assert rec["width"] == 0 and rec["height"] == 0
    assert (decode_map(rec, full=True).data == -1).all()


def test_ranges_round_trip_to_a_millimetre_with_nan_kept() -> None:
    r = np.array([0.45, 1.2345, np.nan, 9.999, np.inf, 0.0, 3.0004])
    back = decode_ranges(encode_ranges(r))
    assert back[[0, 1, 3, 6]] == pytest.approx([0.45, 1.2345, 9.999, 3.0], abs=6e-4)
    assert np.isnan(back[[2, 4, 5]]).all()


def test_non_finite_and_numpy_values_become_strict_json() -> None:
    rec = {"a": float("nan"), "b": [np.float32(1.5), np.int64(3), np.bool_(True)], "c": np.inf}
    out = _strict(dumps(rec))
    assert out == {"a": None, "b": [1.5, 3, True], "c": None}
    odd = {"x": np.arange(3), "y": np.zeros((2, 2))[:, 0], 5: {1, 2}, "big": 2**70}
    assert _strict(dumps(odd)) == {"x": [0, 1, 2], "y": [0.0, 0.0], "5": [1, 2],
                                            "big": 2**70}  # fmt: skip


def test_encoder_counts_presses_not_ticks() -> None:
    enc = FrameEncoder()
    for f in synthetic_frames(60, bump_ticks=(5, 6, 7, 20, 40, 41)):
        enc.observe(f)
    assert enc.bumps == 3
    assert enc.violation_ticks == 1


def test_a_run_killed_before_close_leaves_only_the_part_file(tmp_path: Path) -> None:
    rec = TelemetryRecorder(tmp_path)
    for f in synthetic_frames(20):
        rec.on_frame(f)
    rec._file.flush()  # type: ignore[union-attr]  # what the OS has at a kill
    assert not (tmp_path / FILE_NAME).exists()
    assert (tmp_path / (FILE_NAME + ".part")).exists()
    rec.close()
    assert (tmp_path / FILE_NAME).exists()
    rec.close()  # twice is harmless
    rec.on_frame(next(synthetic_frames(1)))  # after close: ignored


def test_recorder_cost_stays_small_per_frame(tmp_path: Path) -> None:
    """Size, not speed: a frame line with a 640-beam scan stays under 4 kB."""
    recs, _ = record(tmp_path, 10)
    lines = (tmp_path / FILE_NAME).read_text().splitlines()
    frame_lines = [x for x, r in zip(lines, recs, strict=True) if r["type"] == "frame"]
    assert max(len(x) for x in frame_lines) < 4000
    assert all(not math.isnan(r["t_s"]) for r in recs if r["type"] == "frame")


def test_encode_text_equals_the_plain_encoding_frame_by_frame() -> None:
    fast, plain = FrameEncoder(), FrameEncoder()
    for f in synthetic_frames(120):  # the perception grid changes every 10 ticks
        fast.observe(f)
        plain.observe(f)
        a = _strict(fast.encode_text(f, include_scan=True))
        b = _strict(dumps(plain.encode(f, include_scan=True)))
        assert a == b


def test_a_list_mutated_in_place_is_not_served_stale() -> None:
    frames = list(synthetic_frames(2))
    shared = [[0] * 10 for _ in range(10)]
    enc = FrameEncoder()
    for k, f in enumerate(frames):
        shared[0][0] = k  # the same object, changed between ticks
        f.strategy_state["perception_grid"] = shared
        out = _strict(enc.encode_text(f, include_scan=False))
        assert out["strategy_state"]["perception_grid"][0][0] == k
