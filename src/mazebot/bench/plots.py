"""Pictures of a sweep: coverage-over-time bands, box plots, and the worst runs' summaries.

`coverage.png`: per strategy × mapper the median coverage over robot time with the 10–90 %
band (a run that ended early keeps its last coverage). `boxes.png`: t95 (runs that never
reached 95 % drawn at the time limit) and collisions per strategy × mapper. `worst.png`: the
summary pictures of the lowest-coverage runs stacked, captioned with their key. Files are
written atomically.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from mazebot.atomic import atomic_write_bytes


def _save(fig: Any, path: Path) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


def _by_pair(rows: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {}
    for r in sorted(rows, key=lambda r: r["key"]):
        if r.get("status") == "ok":
            out.setdefault(f"{r['strategy']}/{r['mapper']}", []).append(r)
    return dict(sorted(out.items()))


def coverage_bands(rows: list[dict[str, Any]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for label, rs in _by_pair(rows).items():
        series = [r["coverage_series"] for r in rs if r.get("coverage_series")]
        if not series:
            continue
        n = max(len(s) for s in series)
        a = np.array([s + [s[-1]] * (n - len(s)) for s in series], dtype=float)
        t = np.arange(n) * float(rs[0].get("series_dt_s", 5.0))
        lo, med, hi = np.quantile(a, [0.1, 0.5, 0.9], axis=0)
        (line,) = ax.plot(t, med, lw=1.8, label=f"{label} (n={len(series)})")
        ax.fill_between(t, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    ax.axhline(0.95, color="0.5", lw=0.8, ls="--")
    ax.set(xlabel="robot time (s)", ylabel="coverage", ylim=(0, 1.01),
           title="coverage over time: median and 10–90 % of runs")  # fmt: skip
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    _save(fig, path)


def box_plots(rows: list[dict[str, Any]], path: Path) -> None:
    pairs = _by_pair(rows)
    reach = [sum(r.get("t95_s") is not None for r in rs) for rs in pairs.values()]
    labels = [
        f"{k}\n{n}/{len(rs)} reach 95 %" for (k, rs), n in zip(pairs.items(), reach, strict=True)
    ]
    t95 = [[r["t95_s"] if r.get("t95_s") is not None else r["time_s"] for r in rs]
           for rs in pairs.values()]  # fmt: skip
    col = [[r["collisions"] for r in rs] for rs in pairs.values()]
    limit = max((r["time_s"] for rs in pairs.values() for r in rs), default=1.0)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    for ax, data, title in ((axes[0], t95, "t95 (s); not reached = at the time limit"),
                            (axes[1], col, "collisions (bumper presses)")):  # fmt: skip
        if data:
            ax.boxplot(data, showfliers=True)
            ax.set_xticks(range(1, len(labels) + 1), labels)
        ax.set_title(title, fontsize=10)
        ax.tick_params(axis="x", labelsize=8)
        ax.grid(alpha=0.3, axis="y")
    axes[0].axhline(limit, color="0.5", lw=0.8, ls="--")
    axes[0].set_ylim(0, limit * 1.05)
    axes[1].set_ylim(bottom=0)
    fig.tight_layout()
    _save(fig, path)


def worst_grid(items: list[tuple[str, Path]], path: Path) -> None:
    """Stack the summary pictures `items` (caption, summary.png) into one picture."""
    if not items:
        return
    fig, axes = plt.subplots(len(items), 1, figsize=(12, 4.1 * len(items)), squeeze=False)
    for ax, (caption, png) in zip(axes[:, 0], items, strict=True):
        ax.imshow(plt.imread(png))
        ax.set_title(caption, fontsize=9)
        ax.axis("off")
    fig.tight_layout()
    _save(fig, path)
