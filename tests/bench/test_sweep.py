from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from mazebot.bench import sweep
from mazebot.bench.results import ResultsFile
from mazebot.bench.suite import build_suite
from mazebot.config import MazebotConfig


def _jobs(tmp_path: Path):  # type: ignore[no-untyped-def]
    data = {
        "worlds": ["random:1-3"],
        "strategies": ["wander", "wall"],
        "mappers": ["odom"],
        "time": 30,
    }
    return build_suite(data, "t", tmp_path, MazebotConfig()).jobs()


def _row(job: Any, coverage: float, status: str = "ok") -> dict[str, Any]:
    return {"key": job.key, "status": status, "world_class": "random", "strategy": job.strategy,
            "mapper": job.mapper, "time_s": 30.0, "coverage": coverage, "t95_s": None,
            "collisions": 1, "violations": 0, "max_penetration_m": 0.0, "longest_stuck_s": 0.0,
            "stuck_s": 0.0, "wall_s": 1.0, "coverage_series": [0.1, 0.3, coverage][: 2 + int(coverage > 0.5)],
            "series_dt_s": 5.0}  # fmt: skip


def test_plan_skips_finished_runs_and_optionally_failed_ones(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path)
    res = ResultsFile(tmp_path / "r.jsonl")
    res.append(_row(jobs[0], 0.5))
    res.append(_row(jobs[1], 0.5, "failed"))
    res.append({"key": "another-suite|x", "status": "ok"})
    p = sweep.plan(jobs, res)
    assert p.skipped == 2 and len(p.pending) == len(jobs) - 2
    assert set(p.rows) == {jobs[0].key, jobs[1].key}  # rows of other suites stay out
    assert len(sweep.plan(jobs, res, retry_failed=True).pending) == len(jobs) - 1


def test_run_sweep_writes_each_row_before_reporting_it_and_drops_interrupted(
    tmp_path: Path,
) -> None:
    jobs = _jobs(tmp_path)
    res = ResultsFile(tmp_path / "r.jsonl")
    seen: list[int] = []

    class Fake:
        name, workers = "fake", 1

        def run(self, js: Any, keep: str = "none", keep_dir: str | None = None) -> Any:
            for i, j in enumerate(js):
                yield _row(j, 0.2, "interrupted" if i == 1 else "ok")

        def close(self, kill: bool = False) -> None: ...

    def on_row(row: dict[str, Any]) -> None:
        seen.append(len(res.load()))

    rows = sweep.run_sweep(sweep.plan(jobs, res), Fake(), res, on_row)
    assert len(rows) == len(jobs) - 1 and seen == list(range(1, len(jobs)))
    assert jobs[1].key not in res.load()  # an interrupted run is redone on resume


def test_report_files_and_worst_pictures(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path)
    rows = [_row(j, 0.1 * (i + 1)) for i, j in enumerate(jobs)]
    reran: list[str] = []

    def rerun(js: list[Any], wdir: Path) -> None:
        for j in js:
            reran.append(j.key)
            (wdir / j.slug).mkdir(parents=True)
            plt.imsave(wdir / j.slug / "summary.png", [[0.0, 1.0]])

    pics = sweep.worst_pictures(jobs, rows, 2, tmp_path, None, rerun)
    assert reran == [jobs[0].key, jobs[1].key] and len(pics) == 2
    assert pics[0][0].startswith(jobs[0].key) and "coverage 0.100" in pics[0][0]
    assert sweep.worst_pictures(jobs, rows, 2, tmp_path, None, rerun) == pics
    assert len(reran) == 2  # pictures already there are not rerun
    written = sweep.write_report(rows, tmp_path, pics)
    assert written == ["summary.md", "summary.csv", "coverage.png", "boxes.png", "worst.png"]
    for name in written[2:]:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "summary.md").read_text().count("\n") == 2 + 2
