"""End to end: `mazebot run` as a user runs it, in a subprocess."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mazebot.record.mapfile import read_map
from mazebot.record.run_output import RUN_FILES
from mazebot.runner import RunSpec, run_episode
from mazebot.world.random_maze import random_world

MAZEBOT = [sys.executable, "-m", "mazebot"]
SMALL_WORLD = Path(__file__).resolve().parents[1] / "data" / "small-maze.world"  # shipped SDF


def run(*args: str, cwd: Path, timeout: float = 240) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*MAZEBOT, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


def test_run_writes_every_output(tmp_path: Path) -> None:
    out = tmp_path / "r"
    p = run("run", "--seed", "1", "--time", "60", "--out", str(out), "--quiet", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for name in RUN_FILES:
        assert (out / name).is_file(), name
    rec = json.loads((out / "run.json").read_text())
    assert rec["seed"] == 1
    assert rec["robot_time_s"] == pytest.approx(60.0, abs=0.11)
    assert rec["config"]["laser"]["beams"] == 640
    assert len(rec["series"]) >= 60
    for key in ("coverage", "wall_recall", "wall_precision", "false_free", "t95_s",
                "collisions", "violations", "ate_m"):  # fmt: skip
        assert key in rec["measures"]
    assert 0.0 < rec["measures"]["coverage"] <= 1.0
    grid = read_map(out / "map.yaml")
    assert (grid.data == 0).sum() > 100
    traj = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert traj.shape[1] == 14 and len(traj) >= 600
    assert (
        "world" in (out / "world.yaml").read_text() or "arena" in (out / "world.yaml").read_text()
    )


def test_run_takes_a_gazebo_world_directly(tmp_path: Path) -> None:
    world = SMALL_WORLD
    p = run("run", "--world", str(world), "--strategy", "wander", "--time", "30",
            "--out", str(tmp_path / "g"), "--quiet", cwd=tmp_path)  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "g" / "map.pgm").is_file()


def test_bad_inputs_exit_2_with_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: 1\nname: x\narena: {width: -1, height: 3}\n")
    p = run("run", "--world", str(bad), "--out", str(tmp_path / "o"), cwd=tmp_path)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert str(bad) in p.stderr and len(p.stderr.strip().splitlines()) == 1
    p = run("run", "--seed", "1", "--strategy", "wandr", "--out", str(tmp_path / "o"), cwd=tmp_path)
    assert p.returncode == 2 and "did you mean 'wander'" in p.stderr
    assert not (tmp_path / "o").exists()


def test_ctrl_c_still_writes_everything(tmp_path: Path) -> None:
    out = tmp_path / "int"
    proc = subprocess.Popen(
        [*MAZEBOT, "run", "--seed", "2", "--realtime", "--out", str(out), "--quiet"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        # as from a terminal: a suite started in the background (`make test &`, nohup) hands
        # its children SIGINT ignored, and Python then installs no Ctrl-C handler at all
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    # wait for the first tick (the recorder's part file), not a fixed time: set-up takes longer
    # on a loaded machine, and Ctrl-C before the run starts is a plain exit 130
    part = out / "telemetry.jsonl.part"
    deadline = time.monotonic() + 120
    while not part.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(2.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    rec = json.loads((out / "run.json").read_text())
    assert rec["end_reason"] == "interrupted"
    assert 0.5 < rec["robot_time_s"] < 60
    for name in RUN_FILES:
        assert (out / name).is_file(), name


def test_same_seed_same_run() -> None:
    world = random_world(5)
    a = run_episode(RunSpec(world, strategy="wander", mapper="odom", seed=5, time_s=60))
    b = run_episode(RunSpec(world, strategy="wander", mapper="odom", seed=5, time_s=60))
    c = run_episode(RunSpec(world, strategy="wander", mapper="odom", seed=6, time_s=60))
    assert np.array_equal(a.trajectory, b.trajectory)
    assert np.array_equal(a.grid.data, b.grid.data)
    assert not np.array_equal(a.trajectory, c.trajectory)


def test_start_option_places_the_robot_or_explains_why_not(tmp_path: Path) -> None:
    out = tmp_path / "s"
    p = run("run", "--seed", "1", "--start", "2.0,0.4,90", "--time", "2", "--strategy", "wander",
            "--out", str(out), "--quiet", cwd=tmp_path)  # fmt: skip
    if p.returncode == 0:
        assert "yaw_deg: 90" in (out / "world.yaml").read_text()
    else:  # seed 1's maze has something there: then the message says so
        assert p.returncode == 2 and "--start" in p.stderr
    p = run("run", "--seed", "1", "--start", "0.05,0.05,0", "--out", str(out), cwd=tmp_path)
    assert p.returncode == 2 and "overlaps" in p.stderr
    p = run("run", "--seed", "1", "--start", "nonsense", "--out", str(out), cwd=tmp_path)
    assert p.returncode == 2 and "x,y,yaw_deg" in p.stderr
