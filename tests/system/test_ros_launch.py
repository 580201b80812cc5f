"""The shipped launch files under a real `roslaunch`: `mazebot ros sim` + `mazebot ros explore`
on simulated time, and RViz (Debian's) under Xvfb with the shipped config."""

from __future__ import annotations

import json
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from ros_helpers import Procs, wait_for

from mazebot.record.mapfile import read_map
from mazebot.ros.files import write_package

SMALL_WORLD = """version: 1
name: small
arena: {width: 2.0, height: 1.6}
obstacles:
  - {type: box, x: 1.4, y: 0.8, length: 0.3, width: 0.3, yaw_deg: 0}
start: {x: 0.5, y: 0.6, yaw_deg: 0}
"""


def launch(procs: Procs, tmp_path: Path, *args: str, **env: str) -> Path:
    pkg = tmp_path / "pkg"
    write_package(pkg)
    world = tmp_path / "small.yaml"
    world.write_text(SMALL_WORLD)
    map_dir = tmp_path / "map"
    path = f"{pkg}:{procs.env.get('ROS_PACKAGE_PATH', '')}".rstrip(":")
    procs.start("launch", ["roslaunch", "mazebot_ros", "sim_explore.launch",
                           f"sim_args:=--world {world}", f"map_dir:={map_dir}", *args],
                ROS_PACKAGE_PATH=path, **env)  # fmt: skip
    return map_dir


@pytest.mark.timeout(240)
def test_roslaunch_sim_and_explorer_explore_return_home_and_save_the_map(
    procs: Procs, tmp_path: Path
) -> None:
    map_dir = launch(procs, tmp_path, "speed:=2", "mapper:=odom", "time_limit:=150",
                     "return_home:=true")  # fmt: skip
    report_file = map_dir / "explore.json"
    wait_for(report_file.is_file, 180, "the explorer to finish and save the map")
    report = json.loads(report_file.read_text())
    log = procs.log("launch")
    assert report["end_reason"] == "done" and report["returned_home"], log[-3000:]
    assert "returning to the start pose" in log and "back at the start" in log
    assert 10.0 < report["robot_time_s"] < 150.0
    assert report["laser_mount"] == pytest.approx([-0.087, 0.0, 0.0], abs=1e-3)  # sim's tf
    grid = read_map(map_dir / "map.yaml")
    free_m2 = (grid.data == 0).sum() * grid.resolution_m**2
    assert 1.5 < free_m2 < 2.0 * 1.6  # most of the 2 × 1.6 m arena, nothing outside it
    assert "Traceback" not in log and "publishing /clock" in log


def rviz_unavailable() -> str | None:
    for tool in ("rviz", "Xvfb"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed (Debian's rviz and xvfb; `make test` installs them)"
    return None


@pytest.mark.timeout(240)
def test_rviz_draws_the_map_with_the_shipped_config(procs: Procs, tmp_path: Path) -> None:
    why = rviz_unavailable()
    if why:
        pytest.skip(why)
    from PIL import ImageGrab

    xvfb = procs.start("xvfb", ["Xvfb", "-displayfd", "1", "-screen", "0", "1024x768x24",
                                "-nolisten", "tcp"])  # fmt: skip
    number = lambda: re.search(r"^(\d+)$", procs.log("xvfb"), re.M)  # noqa: E731
    wait_for(lambda: number() or xvfb.poll() is not None, 20, "Xvfb to pick a display")
    if xvfb.poll() is not None or not number():
        pytest.skip(f"Xvfb could not start: {procs.log('xvfb')[-300:]}")
    display = ":" + number().group(1)
    map_dir = launch(procs, tmp_path, "rviz:=true", "mapper:=odom", "time_limit:=12",
                     DISPLAY=display)  # fmt: skip
    wait_for(lambda: "rviz-3" in procs.log("launch"), 60, "roslaunch to start rviz")
    time.sleep(20.0)  # the robot looks around; the map grows
    shot = ImageGrab.grab(xdisplay=display)
    shot.save(tmp_path / "rviz.png")
    view = np.asarray(shot.convert("RGB"))[80:680, 370:940].astype(int)
    white = (view.min(axis=2) > 235).sum()  # free cells
    black = (view.max(axis=2) < 40).sum()  # walls
    assert white > 2000 and black > 100, f"no map in {tmp_path / 'rviz.png'}"
    assert len(np.unique(view.reshape(-1, 3), axis=0)) > 20  # not a uniform picture
    log = procs.log("launch")
    tf_errors = [ln for ln in log.splitlines() if ("ERROR" in ln or "WARN" in ln)
                 and any(w in ln.lower() for w in ("tf", "transform", "frame", "extrapolat"))]  # fmt: skip
    assert not tf_errors, tf_errors[:5]
    # the time limit (12 s of simulated time) ended the run and saved the map; RViz still draws it
    report = json.loads((map_dir / "explore.json").read_text())
    assert report["end_reason"] == "time" and report["robot_time_s"] == pytest.approx(12.0, abs=0.3)
