"""`mazebot bound` and `mazebot world random --kind` through the installed console script."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

MAZEBOT = Path(sys.executable).parent / "mazebot"


def run(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(MAZEBOT), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=120
    )


def test_bound_of_a_spiral_maze(tmp_path: Path) -> None:
    r = run("world", "random", "--kind", "spiral", "--seed", "2", "-o", "s.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = run("bound", "s.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    m = re.search(r"t95 ([\d.]+) s, t99 ([\d.]+) s, all ([\d.]+) s", r.stdout)
    assert m is not None, r.stdout
    t95, t99, t100 = map(float, m.groups())
    assert 0 < t95 <= t99 <= t100 < 120
    slow = run("bound", "s.yaml", "--speed", "0.125", cwd=tmp_path)
    assert f"t95 {2 * t95:.1f}"[:-1] in slow.stdout  # half the speed, twice the time


def test_bound_bad_inputs_are_one_line_errors(tmp_path: Path) -> None:
    for args in (("bound", "missing.yaml"), ("bound", "x.yaml", "--start", "1,2")):
        (tmp_path / "x.yaml").write_text("version: 1\narena: {width: 3, height: 3}\n")
        r = run(*args, cwd=tmp_path)
        assert r.returncode == 2
        assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    r = run("world", "random", "--kind", "spirals", "--seed", "1", "-o", "a.yaml", cwd=tmp_path)
    assert r.returncode == 2 and "did you mean 'spiral'" in r.stderr
    assert not (tmp_path / "a.yaml").exists()
