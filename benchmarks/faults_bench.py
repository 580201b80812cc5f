"""Faults: every preset against the fault-free run of the same mazes and seeds, and a soak.

    .venv/bin/python benchmarks/faults_bench.py [--presets none,veer,...] [--mazes 1-20]
        [--seeds 1-3] [--strategy frontier] [--mapper slam] [--time 480] [--jobs 2]
        [--out results.json] [--keep DIR]

Every run goes through the CLI's own path (`build_spec` + `execute`: the telemetry recorder
and every output file), into a temporary directory that is checked (each file of
`RUN_FILES` and telemetry.jsonl present, run.json parses) and then deleted unless --keep.
A run that raises counts as a crash (the traceback is kept in the results). Per run: coverage,
bumps (true contacts), t95, violations, penetration, maps declared lost, and the recovery: for
every fault that ends while no other one is active, the robot time until the base moves again
(true speed ≥ 0.02 m/s or yaw rate ≥ 0.1 rad/s). Prints Markdown for docs/benchmarks.md.
The soak is `--presets all --mazes 1-20 --seeds 1-50` (1,000 runs).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import tempfile
import time
import traceback
from multiprocessing import Pool
from pathlib import Path
from typing import Any

from bench_common import parse_seeds
from mazebot.atomic import atomic_write_text

MOVE_V_MPS, MOVE_W_RADPS = 0.02, 0.1


def recovery_delays(faults: dict[str, Any], traj: Any, end_t_s: float) -> list[float]:
    """Robot seconds from each isolated fault's end until the base moves again."""
    import numpy as np

    spans = [
        (n["start_s"], n["start_s"] + n["duration_s"])
        for n in faults.get("schedule", [])
        if n["kind"] != "veer"
    ]
    t, v, w = traj[:, 0], traj[:, 12], traj[:, 13]
    moving = (np.abs(v) >= MOVE_V_MPS) | (np.abs(w) >= MOVE_W_RADPS)
    out = []
    for i, (_, end) in enumerate(spans):
        if end + 5.0 > end_t_s:
            continue
        if any(j != i and a <= end + 5.0 and b >= end for j, (a, b) in enumerate(spans)):
            continue  # another fault is active at or soon after this one's end
        after = np.nonzero((t >= end - 1e-9) & moving)[0]
        out.append(float(t[after[0]] - end) if len(after) else end_t_s - end)
    return out


def run_one(job: tuple[str, int, int, str, str, float, str | None]) -> dict[str, Any]:
    from mazebot.cli.run import build_spec, execute
    from mazebot.record.run_output import RUN_FILES
    from mazebot.record.telemetry import TelemetryRecorder

    preset, maze, seed, strategy, mapper, time_s, keep = job
    row: dict[str, Any] = {"preset": preset, "maze": maze, "seed": seed}
    out = Path(tempfile.mkdtemp(prefix=f"faults-{preset}-{maze}-{seed}-"))
    t0 = time.perf_counter()
    try:
        spec = build_spec(None, maze, strategy, mapper, time_s, None, None, preset)
        # the maze comes from `maze`; the run's noise and fault schedule from `seed`
        spec = type(spec)(spec.world, spec.config, spec.strategy, spec.mapper, seed, time_s)
        sinks = [TelemetryRecorder(out, meta={"seed": seed})]
        res = execute(spec, out, sinks, False, 1.0, quiet=True)
        missing = [f for f in (*RUN_FILES, "telemetry.jsonl") if not (out / f).is_file()]
        json.loads((out / "run.json").read_text())
        m = res.measures
        rec = recovery_delays(res.faults, res.trajectory, res.robot_time_s)
        row.update(
            ok=True,
            missing=missing,
            coverage=m["coverage"],
            t95_s=m["t95_s"],
            bumps=m["collisions"],
            violations=m["violations"],
            penetration_m=m["max_penetration_m"],
            maps_lost=m["maps_lost"],
            lost_reasons=[x["reason"] for x in res.faults.get("maps_lost", [])],
            faults=sum(1 for n in res.faults.get("log", []) if n["phase"] == "start"),
            recoveries=len(rec),
            recovery_max_s=max(rec) if rec else None,
            robot_time_s=res.robot_time_s,
            end_reason=res.end_reason,
        )
    except Exception:  # a crash is a result here, not the end of the sweep
        row.update(ok=False, error=traceback.format_exc(limit=8))
    finally:
        row["wall_s"] = time.perf_counter() - t0
        if keep:
            shutil.copytree(out, Path(keep) / out.name, dirs_exist_ok=True)
        shutil.rmtree(out, ignore_errors=True)
    return row


def _med(xs: list[float]) -> str:
    return f"{statistics.median(xs):.3f}" if xs else "—"


def table(rows: list[dict[str, Any]], presets: list[str]) -> str:
    base = {(r["maze"], r["seed"]): r for r in rows if r["preset"] == "none" and r.get("ok")}
    lines = [
        "| preset | runs | crashes / missing outputs | coverage median / worst (fault-free) "
        "| bumps median / worst (fault-free) | t95 s median (fault-free; reach 95 %) "
        "| violations | penetration max m | maps lost (runs) | recovery ≤ 5 s / faults, worst s |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for p in presets:
        rs = [r for r in rows if r["preset"] == p]
        ok = [r for r in rs if r.get("ok")]
        crashes = len(rs) - len(ok)
        missing = sum(1 for r in ok if r["missing"])
        cov = [r["coverage"] for r in ok]
        bcov = [
            base[(r["maze"], r["seed"])]["coverage"] for r in ok if (r["maze"], r["seed"]) in base
        ]
        bumps = [r["bumps"] for r in ok]
        bb = [base[(r["maze"], r["seed"])]["bumps"] for r in ok if (r["maze"], r["seed"]) in base]
        t95 = [r["t95_s"] for r in ok if r["t95_s"] is not None]
        bt = [base[k]["t95_s"] for k in base if base[k]["t95_s"] is not None]
        rec = [r["recovery_max_s"] for r in ok if r["recovery_max_s"] is not None]
        n_rec = sum(r["recoveries"] for r in ok)
        late = sum(1 for r in ok if (r["recovery_max_s"] or 0) > 5.0)
        lost = sum(1 for r in ok if r["maps_lost"])
        lines.append(
            f"| {p} | {len(rs)} | {crashes} / {missing} "
            f"| {_med(cov)} / {min(cov, default=float('nan')):.3f} ({_med(bcov)} / "
            f"{min(bcov, default=float('nan')):.3f}) "
            f"| {statistics.median(bumps) if bumps else '—'} / {max(bumps, default=0)} "
            f"({statistics.median(bb) if bb else '—'} / {max(bb, default=0)}) "
            f"| {_med(t95)} ({_med(bt)}; {len(t95)}/{len(ok)}) "
            f"| {sum(r['violations'] for r in ok)} "
            f"| {max((r['penetration_m'] for r in ok), default=0.0):.3f} "
            f"| {lost} "
            f"| {n_rec - late} runs-ok of {n_rec} faults, {max(rec, default=0.0):.1f} |"
        )
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--presets", default="none,veer,dropout,ghosts,odom-jump,stuck-bumper,kidnap,lag,all"
    )
    ap.add_argument("--mazes", default="1-20")
    ap.add_argument("--seeds", default="1-3")
    ap.add_argument("--strategy", default="frontier")
    ap.add_argument("--mapper", default="slam")
    ap.add_argument("--time", type=float, default=480.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--keep", default=None, help="copy every run's directory here")
    a = ap.parse_args()
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    presets = a.presets.split(",")
    jobs = [
        (p, m, s, a.strategy, a.mapper, a.time, a.keep)
        for m in parse_seeds(a.mazes)
        for s in parse_seeds(a.seeds)
        for p in presets
    ]
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    with Pool(a.jobs) as pool:
        for row in pool.imap_unordered(run_one, jobs):
            rows.append(row)
            flag = "ok" if row.get("ok") else "CRASH"
            print(
                f"{len(rows)}/{len(jobs)} {row['preset']} maze {row['maze']} seed {row['seed']}: "
                f"{flag} cov {row.get('coverage', float('nan')):.3f} lost {row.get('maps_lost')} "
                f"rec {row.get('recovery_max_s')} {row['wall_s']:.1f} s",
                flush=True,
            )
            if a.out is not None and len(rows) % 20 == 0:
                atomic_write_text(a.out, json.dumps({"partial": True, "rows": rows}, indent=1))
    wall = time.perf_counter() - t0
    meta = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": platform.node(),
        "load": os.getloadavg(),
        "wall_s": wall,
        "args": vars(a) | {"out": str(a.out), "keep": a.keep},
    }
    if a.out is not None:
        atomic_write_text(a.out, json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    print(f"\n{len(rows)} runs in {wall:.0f} s wall, load {os.getloadavg()}\n")
    print(table(rows, presets))


if __name__ == "__main__":
    main()
