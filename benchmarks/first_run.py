"""Cold and warm `make run` from a fresh clone (issue 9): what a new user waits for.

Clones the repository into a temporary folder, then times `make setup` (venv, packages and the
numba warm-up), the first `make run` and a second one (same seed). With `--cold-kernels` it
also deletes numba's cache after set-up before the first run, which is what a first run cost
before set-up compiled the kernels ahead. Prints one JSON object; with `--out`, writes it too.

    NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/first_run.py --seed 4 [--cold-kernels]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import tempfile
import time
from pathlib import Path

from mazebot.atomic import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]


def timed(cmd: list[str], cwd: Path) -> dict[str, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {
        "wall_s": round(time.perf_counter() - t0, 1),
        "cpu_s": round(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, 1),
        "load_1min": os.getloadavg()[0],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=4)
    ap.add_argument("--cold-kernels", action="store_true", help="delete numba's cache first")
    ap.add_argument("--out", type=Path, help="also write the JSON here")
    args = ap.parse_args()
    env_note = {k: os.environ.get(k) for k in ("NUMBA_NUM_THREADS",)}
    with tempfile.TemporaryDirectory(prefix="mazebot-first-run-") as tmp:
        clone = Path(tmp) / "mazebot"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        rec: dict[str, object] = {"machine": platform.node(), "env": env_note}
        rec["setup"] = timed(["make", "setup"], clone)
        if args.cold_kernels:
            for p in clone.rglob("*.nb[ic]"):
                p.unlink()
        run = ["make", "run", f"ARGS=--seed {args.seed} --quiet --out out-%d"]
        rec["run_1"] = timed([*run[:-1], run[-1] % 1], clone)
        rec["run_2"] = timed([*run[:-1], run[-1] % 2], clone)
        rec["cold_kernels"] = args.cold_kernels
    text = json.dumps(rec, indent=1)
    print(text)
    if args.out:
        atomic_write_text(args.out, text + "\n")


if __name__ == "__main__":
    main()
