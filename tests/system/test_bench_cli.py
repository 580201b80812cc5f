"""End to end: `mazebot bench` in a subprocess — a sweep, its resume after SIGKILL, bad input."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from mazebot.bench.results import comparable_rows as rows

MAZEBOT = [sys.executable, "-m", "mazebot"]
SWEEP = ["--worlds", "random:1-3", "--strategies", "wander,wall", "--mappers", "odom",
         "--time", "15", "--jobs", "2", "--worst", "1"]  # fmt: skip


def bench(*args: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*MAZEBOT, "bench", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )


def test_sweep_then_rerun_skips_everything(tmp_path: Path) -> None:
    p = bench(*SWEEP, "--out", "a", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    out = tmp_path / "a"
    for name in ("results.jsonl", "suite.yaml", "summary.md", "summary.csv", "coverage.png",
                 "boxes.png", "worst.png"):  # fmt: skip
        assert (out / name).is_file(), name
    got = rows(out / "results.jsonl")
    assert len(got) == 6 and all(r["status"] == "ok" for r in got.values())
    assert "| random | wall | odom | 3 | 0 |" in p.stdout
    size = (out / "results.jsonl").stat().st_size
    assert size < 6 * 3000  # light: no per-tick data
    again = bench(*SWEEP, "--out", "a", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert "6 already in" in again.stderr and "0 to go" in again.stderr
    assert (out / "results.jsonl").stat().st_size == size


def test_sigkill_midway_then_resume_gives_the_uninterrupted_result(tmp_path: Path) -> None:
    full = bench(*SWEEP, "--out", "full", "--quiet", cwd=tmp_path)
    assert full.returncode == 0, full.stderr
    res = tmp_path / "cut" / "results.jsonl"
    proc = subprocess.Popen(
        [*MAZEBOT, "bench", *SWEEP, "--out", "cut", "--quiet"], cwd=tmp_path,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            if res.exists() and res.read_text().count("\n") >= 2:
                break
            assert proc.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its workers, at once
        proc.wait()
    cut = rows(res)
    assert 2 <= len(cut) < 6
    resumed = bench(*SWEEP, "--out", "cut", cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(cut)} already in" in resumed.stderr
    after = rows(res)
    assert after == rows(tmp_path / "full" / "results.jsonl")
    assert all(after[k] == v for k, v in cut.items())  # finished runs were not redone
    assert (tmp_path / "cut" / "summary.md").read_text() == (
        tmp_path / "full" / "summary.md"
    ).read_text()


def test_bad_input_is_one_line_exit_2_before_any_output(tmp_path: Path) -> None:
    suite = tmp_path / "s.yaml"
    cases = {
        "worlds: [random:1-2]\nstrategies: [wander, wallz]\n": "s.yaml: strategies: unknown strategy 'wallz'",
        "worlds: [random:1-2]\nmappers: [slamm]\n": "s.yaml: mappers: unknown mapper 'slamm'",
        "worlds: [random:1-2, maze_nowhere.world]\n": "s.yaml: worlds[1]: unknown world source",
        "worlds: [random:1-2]\nconfig: {robot: {radius: 1}}\n": "s.yaml: config: unknown key 'robot.radius'",
    }
    for text, message in cases.items():
        suite.write_text(text)
        p = bench(str(suite), "--out", "o", cwd=tmp_path)
        assert p.returncode == 2, (text, p.stderr)
        assert p.stderr.count("\n") == 1 and message in p.stderr, p.stderr
        assert "Traceback" not in p.stderr
    p = bench("--worlds", "random:1", "--time", "5", "--ray", "127.0.0.1:9", "--out", "o",
              cwd=tmp_path)  # fmt: skip
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert "--ray: no Ray cluster answers at 127.0.0.1:9" in p.stderr
    assert not (tmp_path / "o").exists()
