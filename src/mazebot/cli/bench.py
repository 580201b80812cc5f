"""`mazebot bench`: a sweep of runs (worlds × strategies × mappers × seeds) with a report.

A thin adapter over `mazebot.bench`: options and/or a suite file → jobs, the local pool or Ray,
a progress bar (done, failed, ETA), then summary.md/.csv and plots in the output directory.
Running the same command again resumes: finished runs are skipped. Ctrl-C stops cleanly (the
runs in flight are lost, every finished one is on disk).
"""

from __future__ import annotations

import signal
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from mazebot.cli.common import progress_bar
from mazebot.errors import ConfigError
from mazebot.plugins import DEFAULT_MAPPER, DEFAULT_STRATEGY, mapper_names, strategy_names

console = Console(stderr=True)


def _suite(
    suite_file: Path | None, options: dict[str, Any], config: Path | None
) -> Any:  # -> Suite
    from mazebot.bench.suite import build_suite, read_suite
    from mazebot.config import load_config

    data: dict[str, Any] = read_suite(suite_file) if suite_file is not None else {}
    labels = {}
    for k, v in options.items():
        if v is not None:
            data[k] = v
            labels[k] = f"--{k}"
    source = str(suite_file) if suite_file is not None else "mazebot bench"
    base = suite_file.parent if suite_file is not None else Path.cwd()
    return build_suite(data, source, base, load_config(config), labels)


def _backend(ray: str | None, jobs: int) -> Any:
    if ray is not None:
        from mazebot.bench.ray_backend import RayBackend

        return RayBackend(ray, jobs)
    from mazebot.bench.local import LocalPool

    return LocalPool(jobs)


def register(app: typer.Typer) -> None:
    @app.command("bench")
    def bench_cmd(
        suite: Annotated[
            Path | None, typer.Argument(help="suite file (YAML)", show_default="none: options only")
        ] = None,
        worlds: Annotated[
            list[str] | None,
            typer.Option(
                "--worlds",
                help="world source (repeatable): random:1-20, FILE, FOLDER",
                show_default="random:1-20",
            ),
        ] = None,
        strategies: Annotated[
            str | None,
            typer.Option(
                help="comma-separated, of " + " | ".join(strategy_names()),
                show_default=DEFAULT_STRATEGY,
            ),
        ] = None,
        mappers: Annotated[
            str | None,
            typer.Option(
                help="comma-separated, of " + " | ".join(mapper_names()),
                show_default=DEFAULT_MAPPER,
            ),
        ] = None,
        seeds: Annotated[
            str | None, typer.Option(help="run seeds of file worlds: 1-3", show_default="1")
        ] = None,
        time: Annotated[
            float | None,
            typer.Option(
                "--time", help="robot s per run", show_default="contest.time_limit_s, 480"
            ),
        ] = None,
        config: Annotated[
            Path | None, typer.Option(help="base YAML config", show_default="built-in settings")
        ] = None,
        jobs: Annotated[
            int | None, typer.Option(help="local workers", show_default="the number of cores")
        ] = None,
        ray: Annotated[
            str | None,
            typer.Option(
                help="run on Ray: auto | local | HOST:PORT", show_default="off: the local pool"
            ),
        ] = None,
        out: Annotated[
            Path | None, typer.Option(help="output directory", show_default="bench/<suite name>")
        ] = None,
        keep: Annotated[str, typer.Option(help="none | telemetry | maps | all")] = "none",
        retry_failed: Annotated[bool, typer.Option(help="rerun runs recorded as failed")] = False,
        worst: Annotated[int, typer.Option(help="summary pictures of the N worst runs")] = 4,
        quiet: Annotated[bool, typer.Option(help="no progress bar, no table")] = False,
    ) -> None:
        """Sweep worlds × strategies × mappers × seeds; resumable; table and plots."""
        from mazebot.bench.local import default_jobs
        from mazebot.bench.worker import KEEP_CHOICES

        if keep not in KEEP_CHOICES:
            raise ConfigError(f"--keep: expected one of {', '.join(KEEP_CHOICES)}, got '{keep}'")
        if jobs is not None and jobs < 1:
            raise ConfigError(f"--jobs: expected at least 1 worker, got {jobs}")
        if worst < 0:
            raise ConfigError(f"--worst: expected 0 or more, got {worst}")
        options = {"worlds": worlds or None, "strategies": strategies, "mappers": mappers,
                   "seeds": seeds, "time": time}  # fmt: skip
        s = _suite(suite, options, config)
        n_workers = jobs or default_jobs()
        out_dir = out or Path("bench") / s.name
        run_sweep_cli(s, out_dir, ray, n_workers, keep, retry_failed, worst, quiet)


def run_sweep_cli(
    s: Any, out_dir: Path, ray: str | None, n_workers: int, keep: str,
    retry_failed: bool, worst: int, quiet: bool,
) -> list[dict[str, Any]]:  # fmt: skip
    from mazebot.atomic import atomic_write_text
    from mazebot.bench import sweep
    from mazebot.bench.results import RESULTS_NAME, ResultsFile

    results = ResultsFile(out_dir / RESULTS_NAME)
    jobs = s.jobs()
    p = sweep.plan(jobs, results, retry_failed)
    kept = out_dir / "runs" if keep != "none" else None
    backends: list[Any] = [_backend(ray, n_workers)] if p.pending else []  # fails before any file

    def backend() -> Any:
        if not backends:
            backends.append(_backend(ray, n_workers))
        return backends[0]

    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out_dir / "suite.yaml", s.to_yaml())
    if not quiet:
        where = f"Ray ({ray})" if ray else f"{n_workers} workers"
        console.print(
            f"{s.name}: {len(jobs)} runs, {p.skipped} already in {results.path}, "
            f"{len(p.pending)} to go on {where}"
        )
    failed = sum(1 for r in p.rows.values() if r.get("status") != "ok")
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # `kill` stops as Ctrl-C does
    try:
        with progress_bar(
            "[bold]{task.description}", "failed {task.fields[failed]}", console, quiet
        ) as progress:
            task = progress.add_task("runs", total=len(jobs), completed=p.skipped, failed=failed)

            def on_row(row: dict[str, Any]) -> None:
                nonlocal failed
                failed += row.get("status") != "ok"
                progress.update(task, advance=1, failed=failed)

            rows = (
                sweep.run_sweep(p, backend(), results, on_row, keep, kept) if p.pending else p.rows
            )
        ordered = sweep.ordered(jobs, rows)
        pictures: list[tuple[str, Path]] = []
        if worst:

            def rerun(js: list[Any], wdir: Path) -> None:
                for _ in backend().run(js, "maps", str(wdir)):
                    pass

            pictures = sweep.worst_pictures(jobs, ordered, worst, out_dir, kept, rerun)
    except KeyboardInterrupt:
        for b in backends:
            b.close(kill=True)
        console.print(
            f"interrupted: finished runs are in {results.path}; run the same command to resume"
        )
        sys.exit(130)
    for b in backends:
        b.close()
    written = sweep.write_report(ordered, out_dir, pictures)
    if not quiet:
        from mazebot.bench.table import failures, markdown_table

        print(markdown_table(ordered))
        for r in failures(ordered):
            print(f"FAILED {r['key']}: {r.get('error')}")
        console.print(f"wrote {out_dir}/ ({RESULTS_NAME}, {', '.join(written)})")
    return ordered
