from __future__ import annotations

from pathlib import Path

import pytest

from mazebot.bench.results import ResultsFile
from mazebot.errors import RunError


def test_append_load_last_row_of_a_key_wins(tmp_path: Path) -> None:
    f = ResultsFile(tmp_path / "r.jsonl")
    assert f.load() == {}
    f.append({"key": "a", "status": "failed", "error": "x"})
    f.append({"key": "b", "status": "ok", "coverage": 0.5})
    f.append({"key": "a", "status": "ok", "coverage": 0.9})
    rows = f.load()
    assert rows["a"]["coverage"] == 0.9 and rows["b"]["coverage"] == 0.5
    assert len((tmp_path / "r.jsonl").read_text().splitlines()) == 3


def test_a_torn_last_line_is_cut_off_and_appending_goes_on(tmp_path: Path) -> None:
    p = tmp_path / "r.jsonl"
    f = ResultsFile(p)
    f.append({"key": "a", "status": "ok"})
    with p.open("ab") as fh:
        fh.write(b'{"key": "b", "sta')  # killed in the middle of a write
    assert set(f.load()) == {"a"}
    f.append({"key": "c", "status": "ok"})
    assert set(f.load()) == {"a", "c"}
    assert p.read_text().count("\n") == 2


def test_a_foreign_file_is_refused(tmp_path: Path) -> None:
    p = tmp_path / "r.jsonl"
    p.write_text('{"key": "a"}\nnot json\n')
    with pytest.raises(RunError, match="line 2 is not a JSON row"):
        ResultsFile(p).load()
    p.write_text('{"x": 1}\n')
    with pytest.raises(RunError, match="line 1 has no 'key'"):
        ResultsFile(p).load()
