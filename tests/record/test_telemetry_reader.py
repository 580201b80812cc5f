"""Reading recordings: what replay needs, truncated files, and one-line errors for bad ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mazebot.errors import RunError
from mazebot.monitor.synthetic import synthetic_frames
from mazebot.record.telemetry import FILE_NAME, TelemetryRecorder
from mazebot.record.telemetry_reader import read_telemetry


def make_recording(run_dir: Path, n: int = 80, close: bool = True) -> TelemetryRecorder:
    rec = TelemetryRecorder(run_dir, map_period_s=0.0)
    for f in synthetic_frames(n):
        rec.on_frame(f)
    if close:
        rec.close()
    else:
        rec._file.flush()  # type: ignore[union-attr]
    return rec


def test_reads_a_run_directory(tmp_path: Path) -> None:
    make_recording(tmp_path)
    r = read_telemetry(tmp_path)
    assert r.complete and r.n_frames == 80
    assert r.duration_s == pytest.approx(7.9)
    assert r.header["strategy"] == "grid"
    assert r.frame_xy.shape == (80, 2)
    assert np.all(np.diff(r.frame_t_s) > 0)
    assert r.index_at(3.05) == 30 and r.index_at(-1.0) == 0 and r.index_at(1e9) == 79
    # the map in effect at frame k was recorded at or before it
    i = r.map_index_for(23)
    assert i is not None and r.map_from[i] <= 23
    assert r.map_index_for(79) == len(r.map_lines) - 1
    assert read_telemetry(tmp_path / FILE_NAME).n_frames == 80  # the file itself works too


def test_a_killed_run_reads_from_the_part_file_and_drops_a_torn_line(tmp_path: Path) -> None:
    make_recording(tmp_path, 40, close=False)
    part = tmp_path / (FILE_NAME + ".part")
    text = part.read_text()
    part.write_text(text + '{"type": "frame", "t_s": 4.0, "pose": [0,')  # torn mid-write
    r = read_telemetry(tmp_path)
    assert not r.complete and r.n_frames == 40


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", r"empty"),
        ("not json\n", r"line 1: not a telemetry record"),
        ('{"type": "header", "format": "other"}\n', r"line 1: not a mazebot-telemetry header"),
        (
            '{"type": "header", "format": "mazebot-telemetry", "version": 99}\n',
            r"line 1: version: 99 is not supported",
        ),
        ('{"type": "header", "format": "mazebot-telemetry", "version": 1}\n', r"no frames"),
        (
            '{"type": "header", "format": "mazebot-telemetry", "version": 1}\n'
            "garbage\n"
            '{"type": "end", "t_s": 0}\n',
            r"line 2: not a telemetry record",
        ),
        (
            '{"type": "header", "format": "mazebot-telemetry", "version": 1}\n'
            '{"type": "frame", "t_s": 0.0}\n{"type": "end", "t_s": 0}\n',
            r"line 2: frame: t_s/pose missing",
        ),
    ],
)
def test_bad_recordings_are_one_line_errors(tmp_path: Path, content: str, message: str) -> None:
    (tmp_path / FILE_NAME).write_text(content)
    with pytest.raises(RunError, match=message) as err:
        read_telemetry(tmp_path)
    assert "\n" not in str(err.value) and str(tmp_path) in str(err.value)


def test_missing_directory_and_missing_recording(tmp_path: Path) -> None:
    with pytest.raises(RunError, match="no such run directory"):
        read_telemetry(tmp_path / "nope")
    with pytest.raises(RunError, match=f"no {FILE_NAME} in this directory"):
        read_telemetry(tmp_path)
