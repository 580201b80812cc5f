"""A sweep from jobs to files: skip what the results file holds, run the rest, write the report.

`run_sweep` streams the pending jobs through a backend (local pool or Ray) and appends each
row to the results file as it arrives; `write_report` turns the rows into summary.md,
summary.csv, coverage.png, boxes.png and worst.png. Both are deterministic in the rows, so
resuming an interrupted sweep gives the same report as an uninterrupted one.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from mazebot.atomic import atomic_write_text
from mazebot.bench import plots, table
from mazebot.bench.job import Job
from mazebot.bench.results import ResultsFile


class Backend(Protocol):
    name: str
    workers: int

    def run(
        self, jobs: Sequence[Job], keep: str = "none", keep_dir: str | None = None
    ) -> Iterator[dict[str, Any]]: ...

    def close(self, kill: bool = False) -> None: ...


@dataclass(frozen=True, slots=True)
class Plan:
    jobs: tuple[Job, ...]
    pending: tuple[Job, ...]
    rows: dict[str, dict[str, Any]]  # finished rows of this suite, by key

    @property
    def skipped(self) -> int:
        return len(self.jobs) - len(self.pending)


def plan(jobs: Sequence[Job], results: ResultsFile, retry_failed: bool = False) -> Plan:
    have = results.load()
    keys = {j.key for j in jobs}
    rows = {k: r for k, r in have.items() if k in keys}

    def finished(j: Job) -> bool:
        r = rows.get(j.key)
        return r is not None and (r.get("status") == "ok" or not retry_failed)

    return Plan(tuple(jobs), tuple(j for j in jobs if not finished(j)), rows)


def run_sweep(
    p: Plan,
    backend: Backend,
    results: ResultsFile,
    on_row: Callable[[dict[str, Any]], None] = lambda row: None,
    keep: str = "none",
    keep_dir: Path | None = None,
) -> dict[str, dict[str, Any]]:
    """Run the pending jobs; every row is on disk before `on_row` sees it. Returns all rows."""
    rows = dict(p.rows)
    for row in backend.run(p.pending, keep, None if keep_dir is None else str(keep_dir)):
        if row.get("status") == "interrupted":
            continue  # not a result: the run is redone on resume
        results.append(row)
        rows[row["key"]] = row
        on_row(row)
    return rows


def ordered(jobs: Sequence[Job], rows: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    return [rows[j.key] for j in jobs if j.key in rows]


def write_report(
    rows: list[dict[str, Any]], out: Path, worst: list[tuple[str, Path]] | None = None
) -> list[str]:
    """The summary files and plots; returns the names written."""
    atomic_write_text(out / "summary.md", table.markdown_table(rows))
    atomic_write_text(out / "summary.csv", table.csv_table(rows))
    written = ["summary.md", "summary.csv"]
    if any(r.get("status") == "ok" for r in rows):
        plots.coverage_bands(rows, out / "coverage.png")
        plots.box_plots(rows, out / "boxes.png")
        written += ["coverage.png", "boxes.png"]
    if worst:
        plots.worst_grid(worst, out / "worst.png")
        written.append("worst.png")
    return written


def worst_pictures(
    jobs: Sequence[Job],
    rows: list[dict[str, Any]],
    n: int,
    out: Path,
    kept: Path | None,
    rerun: Callable[[list[Job], Path], None],
) -> list[tuple[str, Path]]:
    """Summary pictures of the `n` lowest-coverage runs: kept ones, else rerun (deterministic)."""
    by_key = {j.key: j for j in jobs}
    worst = [by_key[r["key"]] for r in table.worst_rows(rows, n) if r["key"] in by_key]
    wdir = out / "worst"
    missing = [j for j in worst
               if not (kept and (kept / j.slug / "summary.png").is_file())
               and not (wdir / j.slug / "summary.png").is_file()]  # fmt: skip
    if missing:
        rerun(missing, wdir)
    cov = {r["key"]: r["coverage"] for r in rows}
    items = []
    for j in worst:
        png = kept / j.slug / "summary.png" if kept else None
        if png is None or not png.is_file():
            png = wdir / j.slug / "summary.png"
        if png.is_file():
            items.append((f"{j.key}   coverage {cov[j.key]:.3f}", png))
    return items
