"""Bad input through the real `mazebot` command: exit 2, one line on stderr in the one
`mazebot: error:` style, no traceback, and an earlier run's directory left exactly as it was."""

from __future__ import annotations

import hashlib
import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

MAZEBOT = [sys.executable, "-m", "mazebot"]


def mazebot(*args: str | Path, cwd: Path, env: dict[str, str] | None = None, timeout: float = 120):
    return subprocess.run(
        [*MAZEBOT, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout,
        env={**os.environ, **(env or {})},
    )  # fmt: skip


def snapshot(d: Path) -> dict[str, tuple[int, str]]:
    return {
        str(p.relative_to(d)): (p.stat().st_mtime_ns, hashlib.sha256(p.read_bytes()).hexdigest())
        for p in sorted(d.rglob("*"))
        if p.is_file()
    }


@pytest.fixture(scope="module")
def earlier(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, tuple[int, str]]]:
    """A finished run's directory and its files' (mtime, sha256)."""
    work = tmp_path_factory.mktemp("bad-inputs")
    p = mazebot("run", "--seed", "3", "--time", "3", "--quiet", "--out", "prev", cwd=work)
    assert p.returncode == 0, p.stderr
    return work / "prev", snapshot(work / "prev")


def assert_one_line_error(p: subprocess.CompletedProcess, *expect: str) -> str:
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "Traceback" not in p.stderr and "╭" not in p.stderr
    (line,) = p.stderr.strip().splitlines()
    assert line.startswith("mazebot: error: ")
    for e in expect:
        assert e in line, line
    return line


def test_out_naming_an_earlier_run_is_refused_unless_forced(earlier) -> None:
    prev, before = earlier
    p = mazebot("run", "--seed", "4", "--time", "2", "--out", prev, cwd=prev.parent)
    assert_one_line_error(p, f"--out: {prev} already holds files", "--force")
    assert snapshot(prev) == before
    assert "robot time" not in p.stdout  # refused before the run (and its progress bar) began


def test_out_naming_a_file(earlier, tmp_path: Path) -> None:
    prev, before = earlier
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    p = mazebot("run", "--seed", "4", "--time", "2", "--out", target, cwd=tmp_path)
    assert_one_line_error(p, f"--out: {target} is a file")
    assert target.read_text() == "mine" and snapshot(prev) == before


def test_force_overwrites_a_run_directory(tmp_path: Path) -> None:
    out = tmp_path / "again"
    out.mkdir()
    (out / "run.json").write_text("{}")
    p = mazebot(
        "run", "--seed", "4", "--time", "2", "--quiet", "--force", "--out", out, cwd=tmp_path
    )
    assert p.returncode == 0, p.stderr
    assert '"seed": 4' in (out / "run.json").read_text()


@pytest.mark.parametrize(
    ("world_text", "expect"),
    [
        (
            "version: 1\nname: huge\narena: {width: 1000000000000.0, height: 3}\n",
            ["arena.width: 1e+12 m is larger than mazebot simulates", "at most 50 m"],
        ),
        ("version: 1\nname: neg\narena: {width: -1, height: 3}\n", ["arena.width", "not positive"]),
    ],
)
def test_world_sizes_out_of_bounds(earlier, tmp_path: Path, world_text: str, expect: list) -> None:
    prev, before = earlier
    world = tmp_path / "w.yaml"
    world.write_text(world_text)
    p = mazebot("run", "--world", world, "--time", "2", "--out", tmp_path / "o", cwd=tmp_path)
    assert_one_line_error(p, str(world), *expect)
    assert not (tmp_path / "o").exists() and snapshot(prev) == before


def test_config_sizes_that_become_allocations(earlier, tmp_path: Path) -> None:
    prev, before = earlier
    cfg = tmp_path / "c.yaml"
    for text, expect in [
        ("mapper: {resolution_m: 0.000001}\n", "mapper: size_m / resolution_m = 24000000 cells"),
        ("slam: {live: {resolution_m: 0.000001}}\n", "slam.live: map_extent_m / (resolution_m"),
        ("laser: {beams: 100000000}\n", "laser.beams"),
    ]:
        cfg.write_text(text)
        p = mazebot("run", "--seed", "1", "--config", cfg, "--out", tmp_path / "o", cwd=tmp_path)
        assert_one_line_error(p, str(cfg), expect)
    assert not (tmp_path / "o").exists() and snapshot(prev) == before


def test_start_outside_the_arena_says_so(earlier, tmp_path: Path) -> None:
    prev, before = earlier
    p = mazebot("run", "--seed", "1", "--start", "99,99,0", "--out", tmp_path / "o", cwd=tmp_path)
    line = assert_one_line_error(p, "--start: (99, 99) is outside the arena", "[0, 4.87]")
    assert "overlaps" not in line
    p = mazebot("run", "--seed", "1", "--start", "0.1,0.1,0", "--out", tmp_path / "o", cwd=tmp_path)
    assert_one_line_error(p, "--start: the robot (radius 0.178 m) at (0.1, 0.1) overlaps")
    assert not (tmp_path / "o").exists() and snapshot(prev) == before


def test_usage_errors_share_the_style(tmp_path: Path) -> None:
    p = mazebot("run", "--bogus", cwd=tmp_path)
    assert_one_line_error(p, "No such option: --bogus", "see 'mazebot run --help'")
    p = mazebot("run", "--time", "soon", cwd=tmp_path)
    assert_one_line_error(p, "'--time'")
    p = mazebot("world", "import", cwd=tmp_path)
    assert_one_line_error(p, "Missing argument", "see 'mazebot world import --help'")


@pytest.mark.parametrize("node", ["explore", "sim"])
def test_ros_nodes_without_a_master_give_up(tmp_path: Path, node: str) -> None:
    with socket.socket() as s:  # a port where nothing listens
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    uri = f"http://127.0.0.1:{port}"
    # rospy alone would retry forever: the timeout is the hang check (start-up on a loaded
    # machine takes tens of seconds; the 5 s wait itself is timed in tests/ros/test_env.py)
    p = mazebot("ros", node, cwd=tmp_path, env={"ROS_MASTER_URI": uri}, timeout=150)
    assert_one_line_error(p, f"ROS_MASTER_URI={uri}", "roscore")


def _carmen_log(path: Path, scans: int = 6) -> Path:
    """A tiny CARMEN log: the robot creeps along x in a corridor 1 m wide."""
    lines = []
    for k in range(scans):
        x, t = 0.05 * k, 0.2 * k
        r = " ".join(["1.000"] * 181)
        lines.append(f"ODOM {x:.3f} 0 0 0 0 0 {t:.3f} host {t:.3f}")
        lines.append(f"FLASER 181 {r} {x:.3f} 0 0 {x:.3f} 0 0 {t:.3f} host {t:.3f}")
    path.write_text("\n".join(lines) + "\n")
    return path


def test_slam_out_naming_an_earlier_map_is_refused_unless_forced(tmp_path: Path) -> None:
    log = _carmen_log(tmp_path / "corridor.log")
    prev = tmp_path / "prev"
    prev.mkdir()
    (prev / "map.pgm").write_bytes(b"P5 1 1 255\n\x00")
    (prev / "slam.json").write_text('{"mine": true}')
    before = snapshot(prev)
    p = mazebot("slam", log, "--out", prev, "--particles", "2", cwd=tmp_path)
    assert_one_line_error(p, f"--out: {prev} already holds files (an earlier map?)", "--force")
    assert snapshot(prev) == before
    p = mazebot("slam", log, "--out", prev, "--particles", "2", "--quiet", "--force", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert '"mine"' not in (prev / "slam.json").read_text()


GAZEBO_WORLD = """<?xml version='1.0'?><sdf version='1.6'><world name='default'>{}</world></sdf>"""


def _box(name: str, x: float, y: float, sx: float, sy: float, yaw: float = 0.0,
         static: int = 1) -> str:  # fmt: skip
    return (
        f"<model name='{name}'><static>{static}</static><pose>{x} {y} 0.25 0 0 {yaw}</pose>"
        f"<link name='l'><collision name='c'><geometry><box><size>{sx} {sy} 0.5</size></box>"
        "</geometry></collision></link></model>"
    )


def test_run_on_a_gazebo_world_says_what_the_import_left_out(tmp_path: Path) -> None:
    walls = (
        _box("wall_bottom", 0, -1.55, 4.2, 0.1) + _box("wall_top", 0, 1.55, 4.2, 0.1)
        + _box("wall_left", -2.05, 0, 3.0, 0.1, 1.5707963267948966)
        + _box("wall_right", 2.05, 0, 3.0, 0.1, 1.5707963267948966)
    )  # fmt: skip
    body = walls + _box("loose", 0.5, 0.25, 0.4, 0.2, static=0) + _box("far", 5.0, 0.0, 0.3, 0.3)
    world = tmp_path / "small.world"
    world.write_text(GAZEBO_WORLD.format(body))
    p = mazebot("run", "--world", world, "--seed", "1", "--time", "2", "--strategy", "wander",
                "--mapper", "odom", "--quiet", "--out", tmp_path / "o", cwd=tmp_path)  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert lines == [
        f"mazebot: warning: {world}: model 'loose': not static (Gazebo may move it); left out",
        f"mazebot: warning: {world}: model 'far': outside the walls; left out",
    ]
    assert (tmp_path / "o" / "run.json").is_file()
