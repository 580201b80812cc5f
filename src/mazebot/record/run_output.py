"""A run's output directory: map.pgm/map.yaml, world.yaml, run.json, trajectory.csv, summary.png.

Every file is written atomically. `run.json` carries the seed, the full config, strategy,
mapper, robot and wall time, the end reason, the final measures and their series (1 s of robot
time apart) and, in a run with faults, the schedule, every fault's start and end and each map
declared lost with its reason, so a run can be reproduced and compared from its directory alone.
"""

from __future__ import annotations

import io
import json
import platform
from pathlib import Path
from typing import Any

import numpy as np

from mazebot import __version__
from mazebot.atomic import atomic_write_text
from mazebot.config import dump_config
from mazebot.eval.run_record import TRAJECTORY_COLUMNS
from mazebot.record.mapfile import write_map
from mazebot.runner import RunResult

RUN_FILES = ("map.pgm", "map.yaml", "world.yaml", "run.json", "trajectory.csv", "summary.png")


def run_record(result: RunResult, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    spec = result.spec
    return {
        "mazebot_version": __version__,
        "seed": spec.seed,
        "world": spec.world.name,
        "strategy": spec.strategy,
        "mapper": spec.mapper,
        "time_limit_s": spec.duration_s,
        "robot_time_s": round(result.robot_time_s, 3),
        "wall_time_s": round(result.wall_time_s, 3),
        "end_reason": result.end_reason,
        "measures": result.measures,
        "series": result.series,
        "config": dump_config(spec.config),
        "python": platform.python_version(),
        **({"faults": result.faults} if result.faults else {}),
        **(extra or {}),
    }


def write_trajectory(result: RunResult, path: Path) -> None:
    buf = io.StringIO()
    buf.write(",".join(TRAJECTORY_COLUMNS) + "\n")
    np.savetxt(buf, result.trajectory, delimiter=",", fmt="%.5f")
    atomic_write_text(path, buf.getvalue())


def write_run(result: RunResult, out_dir: str | Path, extra: dict[str, Any] | None = None) -> Path:
    from mazebot.record.summary import render_summary
    from mazebot.world.io import save_world

    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    write_map(result.grid, d)
    save_world(result.spec.world, d / "world.yaml")
    write_trajectory(result, d / "trajectory.csv")
    atomic_write_text(d / "run.json", json.dumps(run_record(result, extra), indent=1) + "\n")
    render_summary(result, d / "summary.png")
    return d
