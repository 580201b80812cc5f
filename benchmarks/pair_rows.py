"""Two `mazebot bench` results files, job by job: what a change did to the same runs.

    .venv/bin/python benchmarks/pair_rows.py BEFORE/results.jsonl AFTER/results.jsonl [--all]

Rows are paired by world and seed (the key without its config hash, which a new config field
changes). Prints how many pairs are identical (coverage series and distance), then for each
side over the pairs: median and mean of the mean speed, median t95 / bound (95 % not reached
counts as 99), violations, runs with a press, runs below 0.99 coverage, runs "done"; then the
ATE per world class, before → after (median, mean, worst) and the runs above 0.06 m. `--all`
adds one line per changed pair. Reads only the rows: no run, no clock.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path
from typing import Any


def load(path: Path) -> dict[tuple[str, int], dict[str, Any]]:
    rows = (json.loads(line) for line in path.read_text().splitlines() if line.strip())
    return {(r["world"], r["seed"]): r for r in rows if r.get("status") == "ok"}


def same(a: dict[str, Any], b: dict[str, Any]) -> bool:
    return a["coverage_series"] == b["coverage_series"] and a["distance_m"] == b["distance_m"]


def line(r: dict[str, Any]) -> str:
    ratio = r["t95_over_bound"]
    return (f"{r['end_reason']}@{r['robot_time_s']:.0f} coverage {r['coverage']:.3f} presses "
            f"{r['collisions']} violations {r['violations']} t95/bound "
            f"{'—' if ratio is None else f'{ratio:.1f}'} speed {r['mean_speed_mps']:.3f}")  # fmt: skip


def summary(rows: list[dict[str, Any]]) -> str:
    speed = [r["mean_speed_mps"] for r in rows]
    ratio = [99.0 if r["t95_over_bound"] is None else r["t95_over_bound"] for r in rows]
    return (f"speed median {statistics.median(speed):.4f} mean {statistics.fmean(speed):.4f} | "
            f"t95/bound median {statistics.median(ratio):.2f} | violations "
            f"{sum(r['violations'] for r in rows)} | runs pressing "
            f"{sum(r['collisions'] > 0 for r in rows)} | coverage < 0.99 "
            f"{sum(r['coverage'] < 0.99 for r in rows)} | done "
            f"{sum(r['end_reason'] == 'done' for r in rows)}")  # fmt: skip


def ate_by_class(
    before: dict[tuple[str, int], dict[str, Any]], after: dict[tuple[str, int], dict[str, Any]],
    keys: list[tuple[str, int]],
) -> list[str]:  # fmt: skip
    def stats(rows: list[dict[str, Any]]) -> tuple[float, float, float]:
        ate = [r["ate_m"] for r in rows]
        return statistics.median(ate), statistics.fmean(ate), max(ate)

    out = []
    for cls in sorted({after[k]["world_class"] for k in keys}):
        ks = [k for k in keys if after[k]["world_class"] == cls]
        (m0, a0, w0), (m1, a1, w1) = stats([before[k] for k in ks]), stats([after[k] for k in ks])
        out.append(f"ATE {cls} ({len(ks)}): median {m0:.3f} -> {m1:.3f}, mean {a0:.3f} -> "
                   f"{a1:.3f}, worst {w0:.3f} -> {w1:.3f}")  # fmt: skip
    high = [sum(side[k]["ate_m"] > 0.06 for k in keys) for side in (before, after)]
    out.append(f"ATE all: median {statistics.median(before[k]['ate_m'] for k in keys):.3f} -> "
               f"{statistics.median(after[k]['ate_m'] for k in keys):.3f}; runs > 0.06 m "
               f"{high[0]} -> {high[1]}")  # fmt: skip
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--all", action="store_true", help="one line per changed pair")
    a = ap.parse_args()
    before, after = load(a.before), load(a.after)
    keys = [k for k in after if k in before]
    if not keys:
        raise SystemExit(f"{a.after}: no job in common with {a.before}")
    if a.all:
        for k in keys:
            if not same(before[k], after[k]):
                print(f"{k[0]} s{k[1]} | {line(before[k])} | {line(after[k])}")
    print(f"pairs {len(keys)}, identical {sum(same(before[k], after[k]) for k in keys)}")
    print("before:", summary([before[k] for k in keys]))
    print("after: ", summary([after[k] for k in keys]))
    print("\n".join(ate_by_class(before, after, keys)))


if __name__ == "__main__":
    main()
