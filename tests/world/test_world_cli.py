"""`mazebot world random|import|show` and `mazebot bound` through the installed console script."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from mazebot.world.io import load_world
from mazebot.world.random_maze import random_world

MAZEBOT = Path(sys.executable).parent / "mazebot"


def run(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(MAZEBOT), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=120
    )


def test_random_then_show(tmp_path: Path) -> None:
    r = run("world", "random", "--seed", "11", "-o", "m.yaml", "--png", "m.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "wrote m.yaml" in r.stdout
    assert load_world(tmp_path / "m.yaml") == random_world(11)
    assert (tmp_path / "m.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    r = run("world", "show", "m.yaml", "-o", "again.png", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "again.png").stat().st_size > 1000


def test_import_gazebo_world(tmp_path: Path, shared_file: Callable[[str], Path]) -> None:
    src = shared_file("worlds/gazebo/mie443-2021-world_practice.world")
    r = run("world", "import", src, "-o", "practice.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    w = load_world(tmp_path / "practice.yaml")
    assert (w.width_m, w.height_m, len(w.obstacles)) == (5.85, 5.85, 33)


def test_import_reports_each_model_left_out(tmp_path: Path) -> None:
    src = Path(__file__).resolve().parents[1] / "data" / "small-maze.world"
    r = run("world", "import", src, "-o", "small.yaml", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.strip().splitlines()
    assert all(line.startswith(f"mazebot: warning: {src}: ") for line in lines)
    dropped = sorted(
        line.removeprefix(f"mazebot: warning: {src}: ").split(": ")[0] for line in lines
    )
    assert dropped == [
        "<include> model://sun",
        "model 'box_outside'",
        "model 'loose_box'",
        "model 'statue' link 'link' collision 'c'",
    ]
    assert "wrote small.yaml: small-maze: 4 x 3 m, 1 boxes, 1 cylinders" in r.stdout
    w = load_world(tmp_path / "small.yaml")
    assert (len(w.obstacles), w.start is not None) == (2, True)


@pytest.mark.parametrize(
    ("args", "expect"),
    [
        (("world", "show", "bad.yaml", "-o", "x.png"), "bad.yaml: version: unsupported version 7"),
        (("world", "show", "none.yaml", "-o", "x.png"), "none.yaml: (file): cannot read the file"),
        (("world", "import", "bad.world", "-o", "x.yaml"), "bad.world: line 1: malformed XML"),
        (
            ("world", "random", "--seed", "1", "-o", "x.world"),
            "x.world: -o: world files are written as YAML",
        ),
    ],
)
def test_bad_input_exits_2_with_one_line(
    tmp_path: Path, args: tuple[str, ...], expect: str
) -> None:
    (tmp_path / "bad.yaml").write_text("version: 7\narena: {width: 2, height: 2}\n")
    (tmp_path / "bad.world").write_text("<sdf><world>")
    r = run(*args, cwd=tmp_path)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("mazebot: error: ") and expect in lines[0]
    assert (
        not (tmp_path / "x.png").exists()
        and not (tmp_path / "x.yaml").exists()
        and not (tmp_path / "x.world").exists()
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
    # at the rule's speed (0.1 m/s near walls: most of a spiral) it takes longer, at most 2.5×
    rule = re.search(r"at the rule's speed .*: t95 ([\d.]+) s", r.stdout)
    assert rule is not None, r.stdout
    assert t95 < float(rule.group(1)) <= 2.5 * t95 + 0.1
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
