"""Benchmark mazebot's SLAM on the public logs (Intel, ACES, FR079) against the relations.

    .venv/bin/python benchmarks/slam_bench.py [--data DIR] [--logs intel,aces,fr079]
        [--backend rbpf|graph] [--particles N] [--seeds 1-10] [--out results.json]

Every (log, seed) runs the real command line, `mazebot slam LOG --relations LOG.relations`, in a
fresh process (so the wall time includes start-up and loading numba's cache, as a user sees it),
then reads DIR/slam.json; CPU time is the child process's (user + system, start-up included),
the load average is the machine's when the run ended. Prints a Markdown table for docs/benchmarks.md; `--out` writes every
run's numbers as JSON (atomically).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_common import parse_seeds, shared_dir
from mazebot.atomic import atomic_write_text

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("MAZEBOT_SLAM_DATA") or shared_dir() / "data" / "slam")


def run(
    log: Path, particles: int | None, seed: int, work: Path, backend: str | None = None
) -> dict:
    out = work / f"{log.stem}-{seed}"
    cmd = [sys.executable, "-m", "mazebot", "slam", str(log), "--out", str(out), "--quiet",
           "--seed", str(seed), "--relations", str(log.with_suffix(".relations"))]  # fmt: skip
    if particles is not None:
        cmd += ["--particles", str(particles)]
    if backend is not None:
        cmd += ["--backend", backend]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_s = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    if p.returncode != 0:
        raise SystemExit(f"{log}: mazebot slam failed: {p.stderr.strip()}")
    rep = json.loads((out / "slam.json").read_text())
    r = rep["relations"]
    return {
        "log": log.stem, "seed": seed, "backend": rep.get("backend", "rbpf"),
        "particles": rep["settings"]["particles"] if rep.get("backend") != "graph" else "-",
        "closures": rep.get("loop_closures", {}).get("kept", 0),
        "wall_s": rep["wall_time_s"], "cpu_s": round(cpu_s, 1), "load": os.getloadavg()[0],
        "peak_mb": rep["peak_memory_mb"], "updates": rep["processed_scans"], "scans": rep["scans"],
        "trans_m": r["trans_mean_m"], "trans_std_m": r["trans_std_m"],
        "rot_deg": r["rot_mean_deg"], "rot_std_deg": r["rot_std_deg"], "relations": r["used"],
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument("--logs", default="intel,aces")
    ap.add_argument("--particles", type=int, default=None, help="default: the config's")
    ap.add_argument("--seeds", default="1")
    ap.add_argument(
        "--backend", choices=["rbpf", "graph"], default=None, help="default: the config's"
    )
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.logs.split(","):
            for seed in parse_seeds(a.seeds):
                row = run(a.data / f"{name}.bag", a.particles, seed, Path(tmp), a.backend)
                rows.append(row)
                print(json.dumps(row), file=sys.stderr)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}\n"
    )
    print(
        "| log | back end | seed | particles | updates / scans | closures kept | translational (m) | rotational (deg) | CPU (s) | wall (s) at load | peak memory (MB) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['log']} | {r['backend']} | {r['seed']} | {r['particles']} | {r['updates']} / {r['scans']} | {r['closures']} | "
            f"{r['trans_m']:.3f} ± {r['trans_std_m']:.3f} | {r['rot_deg']:.2f} ± {r['rot_std_deg']:.2f} | "
            f"{r['cpu_s']:.1f} | {r['wall_s']:.1f} at {r['load']:.1f} | {r['peak_mb']:.0f} |"
        )
    for name in a.logs.split(","):
        rs = [r for r in rows if r["log"] == name]
        t = [r["trans_m"] for r in rs]
        print(
            f"\n{name}, {len(rs)} seed(s): translational mean {sum(t) / len(t):.3f} m, worst "
            f"{max(t):.3f} m; rotational mean {sum(r['rot_deg'] for r in rs) / len(rs):.2f} deg; "
            f"wall worst {max(r['wall_s'] for r in rs):.1f} s; "
            f"peak memory worst {max(r['peak_mb'] for r in rs):.0f} MB"
        )
    if a.out is not None:
        atomic_write_text(a.out, json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
