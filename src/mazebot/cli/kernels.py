"""Numba's compile cache, seen from the command line: will this run compile, and compile ahead.

The simulator's, the mappers' and the explorers' kernels are `numba.njit(cache=True)`: the first
run after an install (or after a kernel's source changed) compiles them, about 30 s of CPU,
and later runs load them from numba's cache beside the sources in a fraction of a second.
`kernels_cold()` says whether that compile is due, so `mazebot run` can say so instead of
sitting silent; `python -m mazebot.cli.kernels` (run by `make setup`) compiles them ahead by
short runs of the real command — the default strategy and mapper, once with a kidnap (the map
check and re-localisation, so a robot's first re-localisation does not stall a tick compiling),
then every strategy with odometry mapping — so the first `make run` starts as fast as the
second.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

KIDNAP = "version: 1\nfaults:\n  - {kind: kidnap, at_s: 12, distance_m: 0.8, direction_deg: 180}\n"
COMPILE_NOTE = "compiling numba kernels (once after install or update, ~30 s of CPU)"


def _representatives() -> list[Any]:
    """One kernel per area a default run compiles: simulator, SLAM, planning, views, bound,
    the governor's obstacle memory, re-localisation."""
    from mazebot.eval.explorable import first_view
    from mazebot.explore.dijkstra import dijkstra
    from mazebot.explore.nbv_rays import view_gains
    from mazebot.obstacle_kernels import grid_nearest_along
    from mazebot.relocalise import bound_volume
    from mazebot.sim.physics import advance
    from mazebot.slam.matcher import match_all

    return [advance, match_all, dijkstra, view_gains, first_view, grid_nearest_along, bound_volume]


def kernels_cold() -> bool:
    """True when numba's cache holds no up-to-date compiled code for a representative kernel.

    Reads numba's cache index (an internal of numba's; if it ever moves, this says "warm" and
    the run just compiles without the note)."""
    try:
        for kernel in _representatives():
            if not kernel._cache._cache_file._load_index():  # {} when absent or stale
                return True
    except Exception:
        return False
    return False


def warm_up(seed: int = 1) -> float:
    """Compile the kernels through short runs of `mazebot run`; returns the wall time (s)."""
    from mazebot.plugins import strategy_names

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="mazebot-warmup-") as tmp:
        kidnap = Path(tmp) / "kidnap.yaml"
        kidnap.write_text(KIDNAP)
        runs = [["--time", "30"]]  # the default strategy and mapper (SLAM)
        runs += [["--time", "30", "--faults", str(kidnap)]]  # the map check, re-localisation
        runs += [
            ["--time", "3", "--strategy", name, "--mapper", "odom"] for name in strategy_names()
        ]
        for k, args in enumerate(runs):
            cmd = [sys.executable, "-m", "mazebot", "run", "--seed", str(seed), "--quiet"]
            cmd += [*args, "--out", f"{tmp}/{k}"]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    if not kernels_cold():
        print("numba kernels: already compiled (cache up to date)")
        return
    print(COMPILE_NOTE + ", ahead of the first run ...", flush=True)
    print(f"numba kernels compiled in {warm_up():.0f} s")


if __name__ == "__main__":
    main()
