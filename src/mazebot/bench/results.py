"""The results file of a sweep: JSON Lines, one row per finished run, appended and fsynced.

Guarantees: a row is on disk (flushed and fsynced) before the sweep counts it done, so killing
the sweep at any moment loses at most the runs in flight; a torn last line (a kill in the middle
of a write) is cut off when the file is opened again; rows are keyed by `Job.key` and the last
row of a key wins. pandas reads it with `pd.read_json(path, lines=True)`, DuckDB with
`read_json_auto(path)`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import orjson

from mazebot.errors import RunError

RESULTS_NAME = "results.jsonl"


class ResultsFile:
    def __init__(self, path: Path) -> None:
        self.path = path

    def load(self) -> dict[str, dict[str, Any]]:
        """Every finished row by key; repairs a torn last line first."""
        if not self.path.exists():
            return {}
        data = self.path.read_bytes()
        end = data.rfind(b"\n") + 1
        if end < len(data):  # the kill hit mid-write: drop the partial row
            with self.path.open("r+b") as fh:
                fh.truncate(end)
                os.fsync(fh.fileno())
            data = data[:end]
        rows: dict[str, dict[str, Any]] = {}
        for i, line in enumerate(data.splitlines(), 1):
            if not line.strip():
                continue
            try:
                row = orjson.loads(line)
            except orjson.JSONDecodeError:
                raise RunError(
                    f"{self.path}: line {i} is not a JSON row; remove it or choose another --out"
                ) from None
            if not isinstance(row, dict) or "key" not in row:
                raise RunError(f"{self.path}: line {i} has no 'key'; not a mazebot bench file")
            rows[row["key"]] = row
        return rows

    def append(self, row: dict[str, Any]) -> None:
        line = orjson.dumps(row, option=orjson.OPT_SERIALIZE_NUMPY) + b"\n"
        new = not self.path.exists()
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            view = memoryview(line)
            while view:
                view = view[os.write(fd, view) :]
            os.fsync(fd)
        finally:
            os.close(fd)
        if new:  # the file's directory entry must survive a crash too
            dfd = os.open(self.path.parent, os.O_RDONLY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)


STEP_FIELDS = ("step_mean_ms", "step_max_ms", "step_cpu_mean_ms", "step_cpu_max_ms")
TIMING_FIELDS = ("wall_s", "cpu_s", *STEP_FIELDS, "host", "pid")
# where and how fast: not part of a run's result


def comparable_rows(path: Path) -> dict[str, dict[str, Any]]:
    """The rows of a results file by key, without `TIMING_FIELDS`: equal for equal jobs."""
    return {
        k: {f: v for f, v in r.items() if f not in TIMING_FIELDS}
        for k, r in ResultsFile(path).load().items()
    }
