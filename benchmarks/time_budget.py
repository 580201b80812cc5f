"""Where a run's time goes: every tick of a recorded run sorted into what the robot was doing.

    .venv/bin/python benchmarks/time_budget.py RUN_DIR... [--until S] [--markdown]

Reads `mazebot run`'s `trajectory.csv` (the true speed) and `telemetry.jsonl` (what the strategy
asked, what the governor sent and why, the true edge distance) of each run directory, up to
`--until` seconds of robot time (default: the whole run), and prints the share of ticks in
each class (true speed v, yaw rate w):

- turn: in place (|v| < 0.02 m/s, |w| > 0.2 rad/s) — `look` (the strategy's status `scanning`:
  looks at a viewpoint, the start, the confirming look), `heading` (exploring: turning to the
  route's heading, or the arc guard's turn on the spot), `bump` (backing off, escaping);
- slow: driving at 0.02–0.11 m/s — `rule` (the true edge within the contest's 0.25 m: the rule
  requires it), else, the rule allowing more: `asked` (the strategy asked ≤ 0.105 m/s: `plan`
  its plan did not call the way fast — `plan+` where the governor would have let the top
  speed through on that arc, its clearance above the rule's 0.25 m + margin —, `goal` the goal within 0.4 m, `heading` the heading
  error's cosine took the request under 0.099 m/s),
  `gov:LAYER` (the governor capped a faster request; LAYER is the nearest of its layers:
  scan, map, unknown, memory), `ramp` (nothing capped it: the base accelerating or braking);
- fast: above 0.11 m/s;
- stopped: neither — `bump` (the strategy's status `bumper` or reversing), `blocked` (the
  governor refused the motion), `wait` (the strategy asked nothing: planning, arrival).

Reversing (v < −0.02 m/s) counts as `stopped/bump`. Plain reading of the run's files, no I/O
beyond them.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

import numpy as np

FAST_MPS = 0.11
MOVE_MPS = 0.02
TURN_RADPS = 0.2
RULE_EDGE_M = 0.25
ASKED_SLOW_MPS = 0.105
HEADING_SLOW_MPS = 0.099
GOAL_SLOW_M = 0.4

CLASSES = (
    "turn/look", "turn/heading", "turn/bump",
    "slow/rule", "slow/asked:plan+", "slow/asked:plan", "slow/asked:goal", "slow/asked:heading", "slow/gov:map", "slow/gov:unknown", "slow/gov:memory",
    "slow/gov:scan", "slow/ramp",
    "fast",
    "stopped/bump", "stopped/blocked", "stopped/wait",
)  # fmt: skip
_LAYERS = ("scan", "map", "unknown", "memory")


def classify(v: float, w: float, frame: dict) -> str:
    """The class of one tick (see the module docstring)."""
    status = frame.get("status", "")
    safety = frame.get("safety_state") or {}
    if v < -MOVE_MPS:
        return "stopped/bump"
    if abs(v) < MOVE_MPS:
        if abs(w) > TURN_RADPS:
            if status == "scanning":
                return "turn/look"
            return "turn/bump" if status == "bumper" else "turn/heading"
        if status == "bumper":
            return "stopped/bump"
        return "stopped/blocked" if safety.get("state") == "blocked" else "stopped/wait"
    if v > FAST_MPS:
        return "fast"
    edge = frame.get("min_obstacle_edge_m")
    if edge is not None and edge <= RULE_EDGE_M:
        return "slow/rule"
    desired = frame.get("desired") or [0.0, 0.0]
    if desired[0] <= ASKED_SLOW_MPS:
        if desired[0] < HEADING_SLOW_MPS:
            return "slow/asked:heading"
        goal = (frame.get("strategy_state") or {}).get("goal")
        pose = frame.get("pose")
        if goal and pose and np.hypot(goal[0] - pose[0], goal[1] - pose[1]) <= GOAL_SLOW_M:
            return "slow/asked:goal"
        near = (frame.get("safety_state") or {}).get("near")
        return "slow/asked:plan" if near or near is None else "slow/asked:plan+"
    cap = safety.get("cap_mps")
    if cap is not None and cap < desired[0] - 1e-6:
        dist = {k: safety.get(f"clearance_{k}_m") for k in _LAYERS}
        known = {k: d for k, d in dist.items() if d is not None}
        layer = min(known, key=lambda k: known[k]) if known else "scan"
        return f"slow/gov:{layer}"
    return "slow/ramp"


def budget(run_dir: Path, until_s: float | None) -> tuple[Counter[str], int, float]:
    """(counts per class, ticks, mean true speed) of one run directory up to `until_s`."""
    tr = np.genfromtxt(run_dir / "trajectory.csv", delimiter=",", names=True)
    frames = []
    with (run_dir / "telemetry.jsonl").open() as fh:
        for line in fh:
            if line.startswith('{"type":"frame"'):
                frames.append(json.loads(line))
    n = min(len(frames), len(tr))
    counts: Counter[str] = Counter()
    speeds = []
    for i in range(n):
        t = float(tr["t_s"][i])
        if until_s is not None and t >= until_s:
            break
        v, w = float(tr["actual_v_mps"][i]), float(tr["actual_w_radps"][i])
        counts[classify(v, w, frames[i])] += 1
        speeds.append(abs(v))
    return counts, sum(counts.values()), float(np.mean(speeds)) if speeds else 0.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path, help="run directories of `mazebot run`")
    ap.add_argument("--until", type=float, default=None, help="robot time to stop at, s")
    ap.add_argument("--markdown", action="store_true", help="one table row per run")
    args = ap.parse_args()
    rows = [(d, *budget(d, args.until)) for d in args.runs]
    if args.markdown:
        print("| run | ticks | mean speed m/s | " + " | ".join(CLASSES) + " |")
        print("|---" * (len(CLASSES) + 3) + "|")
    for d, counts, n, speed in rows:
        shares = [100.0 * counts.get(c, 0) / max(n, 1) for c in CLASSES]
        if args.markdown:
            print(
                f"| {d.name} | {n} | {speed:.3f} | " + " | ".join(f"{s:.1f}" for s in shares) + " |"
            )
        else:
            print(f"{d}: {n} ticks, mean speed {speed:.3f} m/s")
            for c, s in zip(CLASSES, shares, strict=True):
                print(f"  {c:18s} {s:5.1f} %")


if __name__ == "__main__":
    main()
