"""The summary of a sweep: one line per world class × strategy × mapper, Markdown and CSV.

Pure functions of the rows (order does not matter: an interrupted-and-resumed sweep gives the
same table as an uninterrupted one). Medians are the mean of the two middle values for even
counts (as `statistics.median`); quantiles interpolate linearly; a t95 that was not reached
counts as infinite ("—"), so a median is "—" when fewer than half the runs reached 95 %.
t95 / bound appears when the rows carry the physical lower bound (`bound_t95_s`). The Markdown
table holds no wall times (it depends on the rows' results only); the CSV adds them.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from typing import Any

ALL = "all"


def quantile(values: Sequence[float], q: float) -> float:
    """Linear-interpolation quantile that keeps infinities (no inf − inf)."""
    v = sorted(values)
    if not v:
        return math.nan
    pos = q * (len(v) - 1)
    lo, hi = math.floor(pos), math.ceil(pos)
    if lo == hi or v[lo] == v[hi]:
        return float(v[lo])
    if math.isinf(v[hi]):
        return math.inf
    return float(v[lo] + (v[hi] - v[lo]) * (pos - lo))


def _t95(row: dict[str, Any]) -> float:
    t = row.get("t95_s")
    return math.inf if t is None else float(t)


def group_rows(rows: Iterable[dict[str, Any]]) -> dict[tuple[str, str, str], list[dict[str, Any]]]:
    """(world class, strategy, mapper) → rows, with an 'all' class when there are several."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    rows = sorted(rows, key=lambda r: r["key"])
    classes = {r["world_class"] for r in rows}
    for r in rows:
        groups.setdefault((r["world_class"], r["strategy"], r["mapper"]), []).append(r)
        if len(classes) > 1:
            groups.setdefault((ALL, r["strategy"], r["mapper"]), []).append(r)
    return dict(sorted(groups.items(), key=lambda kv: (kv[0][0] == ALL, kv[0])))


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The numbers of one group."""
    ok = [r for r in rows if r.get("status") == "ok"]
    out: dict[str, Any] = {"runs": len(rows), "failed": len(rows) - len(ok)}
    if not ok:
        return out
    cov = [float(r["coverage"]) for r in ok]
    t95 = [_t95(r) for r in ok]
    out |= {
        "coverage_median": quantile(cov, 0.5), "coverage_p10": quantile(cov, 0.1),
        "coverage_min": min(cov),
        "t95_median_s": quantile(t95, 0.5), "t95_p90_s": quantile(t95, 0.9), "t95_max_s": max(t95),
        "t95_reached": sum(1 for t in t95 if not math.isinf(t)),
    }  # fmt: skip
    if all(r.get("bound_t95_s") for r in ok):
        ratio = [_t95(r) / float(r["bound_t95_s"]) for r in ok]
        out |= {"t95_over_bound_median": quantile(ratio, 0.5), "t95_over_bound_max": max(ratio)}
    for name in ("collisions", "longest_stuck_s", "stuck_s", "wall_s"):
        vals = [float(r.get(name) or 0.0) for r in ok]
        out[f"{name}_median"], out[f"{name}_max"] = quantile(vals, 0.5), max(vals)
    out["violations_total"] = sum(int(r.get("violations") or 0) for r in ok)
    out["penetration_max_m"] = max(float(r.get("max_penetration_m") or 0.0) for r in ok)
    return out


def _f(x: Any, fmt: str) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return "—" if math.isinf(x) else format(x, fmt)


def markdown_table(rows: list[dict[str, Any]]) -> str:
    groups = group_rows(rows)
    bound = any("t95_over_bound_median" in summarize(rs) for rs in groups.values())
    head = ["world class", "strategy", "mapper", "runs", "failed",
            "coverage median / p10 / worst", "t95 s median / p90 / worst (reach 95 %)"]  # fmt: skip
    if bound:
        head.append("t95 / bound median / worst")
    head += ["collisions median / worst", "violations total", "penetration max m",
             "longest stuck s median / worst", "time stuck s median / worst"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (wc, s, m), rs in groups.items():
        g = summarize(rs)
        if "coverage_median" not in g:
            cells = [wc, s, m, str(g["runs"]), str(g["failed"])] + ["n/a"] * (len(head) - 5)
        else:
            cells = [
                wc, s, m, str(g["runs"]), str(g["failed"]),
                f"{g['coverage_median']:.3f} / {g['coverage_p10']:.3f} / {g['coverage_min']:.3f}",
                f"{_f(g['t95_median_s'], '.0f')} / {_f(g['t95_p90_s'], '.0f')} / "
                f"{_f(g['t95_max_s'], '.0f')} ({g['t95_reached']})",
            ]  # fmt: skip
            if bound:
                cells.append(
                    f"{_f(g.get('t95_over_bound_median'), '.2f')} / "
                    f"{_f(g.get('t95_over_bound_max'), '.2f')}"
                )
            cells += [
                f"{g['collisions_median']:.0f} / {g['collisions_max']:.0f}",
                str(g["violations_total"]), f"{g['penetration_max_m']:.3f}",
                f"{g['longest_stuck_s_median']:.1f} / {g['longest_stuck_s_max']:.1f}",
                f"{g['stuck_s_median']:.1f} / {g['stuck_s_max']:.1f}",
            ]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def csv_table(rows: list[dict[str, Any]]) -> str:
    groups = group_rows(rows)
    summaries = [({"world_class": k[0], "strategy": k[1], "mapper": k[2]} | summarize(rs))
                 for k, rs in groups.items()]  # fmt: skip
    fields: list[str] = []
    for s in summaries:
        fields += [k for k in s if k not in fields]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for s in summaries:
        w.writerow({k: (round(v, 6) if isinstance(v, float) else v) for k, v in s.items()})
    return buf.getvalue()


def failures(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    return sorted((r for r in rows if r.get("status") != "ok"), key=lambda r: r["key"])


def worst_rows(rows: Iterable[dict[str, Any]], n: int) -> list[dict[str, Any]]:
    """The `n` finished runs with the lowest coverage (ties by key)."""
    ok = [r for r in rows if r.get("status") == "ok"]
    return sorted(ok, key=lambda r: (float(r["coverage"]), r["key"]))[:n]
