"""Reading a telemetry recording (format in `mazebot.record.telemetry`, docs/telemetry.md).

`read_telemetry(path)` loads a whole recording into memory, keeping every frame and map line as
the exact text written (the replay server sends them unchanged) beside the few numbers replay
needs to seek (frame times and positions). A run directory, a `telemetry.jsonl` file or a
`telemetry.jsonl.part` left by a killed run are all accepted; a truncated last line is dropped.
Anything else that is wrong raises `RunError` with one line naming the file, the line and the fix.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mazebot.errors import RunError
from mazebot.record.telemetry import FILE_NAME, FORMAT, FORMAT_VERSION, PART_SUFFIX


@dataclass(frozen=True, slots=True, eq=False)
class Recording:
    """A loaded recording.

    `frame_lines[k]` is frame k's JSON text, `frame_t_s[k]` its robot time and `frame_xy[k]`
    its estimated position. `map_lines[i]` takes effect from frame `map_from[i]` on (a final
    map written after the last frame has `map_from == len(frame_lines)`).
    """

    path: Path
    header: dict[str, Any]
    frame_lines: list[str]
    frame_t_s: np.ndarray
    frame_xy: np.ndarray
    map_lines: list[str]
    map_from: np.ndarray
    complete: bool

    @property
    def n_frames(self) -> int:
        return len(self.frame_lines)

    @property
    def duration_s(self) -> float:
        return float(self.frame_t_s[-1])

    def index_at(self, t_s: float) -> int:
        """The last frame at or before robot time `t_s` (0 before the first)."""
        k = int(np.searchsorted(self.frame_t_s, t_s, side="right")) - 1
        return min(max(k, 0), self.n_frames - 1)

    def map_index_for(self, k: int) -> int | None:
        """The map in effect when frame k is shown (the final map once k is the last frame)."""
        limit = k + 1 if k >= self.n_frames - 1 else k
        i = int(np.searchsorted(self.map_from, limit, side="right")) - 1
        return i if i >= 0 else None


def resolve_recording(path: str | os.PathLike[str]) -> Path:
    """The recording file for a run directory or a file path."""
    p = Path(path)
    if p.is_dir():
        for name in (FILE_NAME, FILE_NAME + PART_SUFFIX):
            if (p / name).is_file():
                return p / name
        raise RunError(
            f"{p}: no {FILE_NAME} in this directory; give the output directory of a "
            f"`mazebot run` (every run records its telemetry there)"
        )
    if p.is_file():
        return p
    raise RunError(f"{p}: no such run directory or recording; check the path")


def read_telemetry(path: str | os.PathLike[str]) -> Recording:
    """Load a recording (run directory or file); RunError if it is missing or malformed."""
    file = resolve_recording(path)
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise RunError(f"{file}: cannot be read ({err}); check the file") from err
    raw_lines = text.split("\n")
    if raw_lines and raw_lines[-1] == "":
        raw_lines.pop()
    if not raw_lines:
        raise RunError(f"{file}: empty; the run recorded nothing (re-run it)")

    header: dict[str, Any] | None = None
    frame_lines: list[str] = []
    times: list[float] = []
    xy: list[tuple[float, float]] = []
    map_lines: list[str] = []
    map_from: list[int] = []
    complete = False
    last = len(raw_lines) - 1
    for i, line in enumerate(raw_lines):
        try:
            rec = json.loads(line)
            kind = rec["type"]
        except (json.JSONDecodeError, TypeError, KeyError) as err:
            if i == last and i > 0:
                break  # a run killed mid-write: keep what is complete
            raise RunError(
                f"{file}: line {i + 1}: not a telemetry record ({err}); the recording is "
                f"damaged, re-run to record it again"
            ) from err
        if i == 0:
            if kind != "header" or rec.get("format") != FORMAT:
                raise RunError(
                    f"{file}: line 1: not a {FORMAT} header; give a telemetry.jsonl that "
                    f"`mazebot run` wrote"
                )
            if rec.get("version") != FORMAT_VERSION:
                raise RunError(
                    f"{file}: line 1: version: {rec.get('version')!r} is not supported; this "
                    f"mazebot reads version {FORMAT_VERSION}"
                )
            header = rec
        elif kind == "frame":
            try:
                t_s = float(rec["t_s"])
                pose = rec["pose"]
                xy.append((float(pose[0]), float(pose[1])))
            except (KeyError, TypeError, ValueError, IndexError) as err:
                raise RunError(
                    f"{file}: line {i + 1}: frame: t_s/pose missing or malformed ({err}); "
                    f"the recording is damaged"
                ) from err
            times.append(t_s)
            frame_lines.append(line)
        elif kind == "map":
            map_lines.append(line)
            map_from.append(len(frame_lines))
        elif kind == "end":
            complete = True
        # unknown record types are skipped: later versions may add some
    if not frame_lines:
        raise RunError(f"{file}: no frames; the run ended before its first tick (re-run it)")
    assert header is not None
    return Recording(
        path=file,
        header=header,
        frame_lines=frame_lines,
        frame_t_s=np.asarray(times, dtype=np.float64),
        frame_xy=np.asarray(xy, dtype=np.float64).reshape(-1, 2),
        map_lines=map_lines,
        map_from=np.asarray(map_from, dtype=np.int64),
        complete=complete,
    )
