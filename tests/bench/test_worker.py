from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from mazebot.bench import worker
from mazebot.bench.local import LocalPool
from mazebot.bench.suite import build_suite
from mazebot.bench.worker import TIMING_FIELDS, run_job
from mazebot.config import MazebotConfig
from mazebot.runner import RunSpec, run_episode
from mazebot.world.io import save_world
from mazebot.world.random_maze import random_world


def _jobs(tmp_path: Path, worlds: list[str], time_s: float = 3.0):  # type: ignore[no-untyped-def]
    data = {"worlds": worlds, "strategies": ["wander"], "mappers": ["odom"], "time": time_s}
    return build_suite(data, "t", tmp_path, MazebotConfig()).jobs()


def _strip(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k not in TIMING_FIELDS}


def test_a_row_holds_the_runs_measures_and_no_per_tick_data(tmp_path: Path) -> None:
    (job,) = _jobs(tmp_path, ["random:2"], 12.0)
    row = run_job(job)
    assert row["status"] == "ok" and row["error"] is None and row["end_reason"] == "time"
    ref = run_episode(
        RunSpec(job.world.resolve(2, 0.178), MazebotConfig(), "wander", "odom", 2, 12.0)
    )
    for k, v in ref.measures.items():
        assert row[k] == v, k
    assert row["robot_time_s"] == 12.0 and row["seed"] == 2 and row["world"] == "random-2"
    assert len(row["coverage_series"]) == 3  # t = 0, 5, 10 s
    assert row["coverage_series"][-1] <= row["coverage"] + 1e-4
    assert row["bound_t95_s"] > 0 and row["done_below_099"] is False
    assert row["t95_over_bound"] is None  # t95 not reached in 12 s
    # the rule (0.1 m/s near walls) can only lengthen the bound; the route's rule speed lies
    # between the rule's two caps
    assert row["rule_bound_t95_s"] >= row["bound_t95_s"] and row["t95_over_rule_bound"] is None
    assert 0.10 <= row["rule_route_speed_mps"] <= 0.25
    assert 0.0 < row["mean_speed_mps"] <= 0.25 and 0.0 <= row["fast_share"] <= 1.0
    assert 0.0 < row["step_mean_ms"] <= row["step_max_ms"] and row["cpu_s"] > 0
    # this thread's CPU time in a step never exceeds the step's wall time (1 ms of clock slack)
    assert 0.0 < row["step_cpu_mean_ms"] <= row["step_cpu_max_ms"] <= row["step_max_ms"] + 1.0
    assert ("wander", "odom") in worker._warmed  # kernels warmed once, before the timed run
    assert _strip(run_job(job)) == _strip(row)  # identical job, identical row
    assert not any(tmp_path.iterdir())  # nothing written without --keep


def test_keep_maps_writes_the_run_directory(tmp_path: Path) -> None:
    (job,) = _jobs(tmp_path, ["random:2"])
    run_job(job, "maps", str(tmp_path / "kept"))
    d = tmp_path / "kept" / job.slug
    assert (d / "summary.png").is_file() and (d / "run.json").is_file()
    assert not (d / "telemetry.jsonl").exists()


def test_a_run_that_raises_is_a_failed_row(tmp_path: Path) -> None:
    save_world(random_world(1), tmp_path / "gone.yaml")
    (job,) = _jobs(tmp_path, ["gone.yaml"])
    (tmp_path / "gone.yaml").unlink()  # vanishes between validation and the run
    row = run_job(job)
    assert row["status"] == "failed"
    assert row["error"].startswith("WorldError: ") and "gone.yaml" in row["error"]
    assert "\n" not in row["error"] and "coverage" not in row


def test_local_pool_rows_equal_in_process_rows(tmp_path: Path) -> None:
    save_world(random_world(1), tmp_path / "gone.yaml")
    jobs = _jobs(tmp_path, ["random:1-2", "gone.yaml"])
    (tmp_path / "gone.yaml").unlink()
    pool = LocalPool(2)
    try:
        rows = {r["key"]: r for r in pool.run(jobs)}
    finally:
        pool.close()
    assert set(rows) == {j.key for j in jobs}
    assert {r["pid"] for r in rows.values()}.isdisjoint({os.getpid()})
    for j in jobs:
        assert _strip(rows[j.key]) == _strip(run_job(j))
    assert sum(r["status"] == "failed" for r in rows.values()) == 1


def test_ten_thousand_contest_runs_fit_in_tens_of_megabytes(tmp_path: Path) -> None:
    """The results file of a 10,000-run sweep of 480 s runs: one line per run, no per-tick data
    (the coverage series is the only part that grows with the run: one value per 5 s)."""
    from mazebot.bench.results import ResultsFile

    (job,) = _jobs(tmp_path, ["random:2"], 12.0)
    row = run_job(job)
    row["coverage_series"] = [0.1234] * (int(480 / row["series_dt_s"]) + 1)  # a 480 s run's
    results = ResultsFile(tmp_path / "results.jsonl")
    results.append(row)
    size = (tmp_path / "results.jsonl").stat().st_size
    assert 10_000 * size < 30e6, size  # measured about 1.5 KB a row
