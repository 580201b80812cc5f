"""`mazebot bench --ray` against a real Ray head on 127.0.0.1: the same rows as the local pool.

The head (`mazebot.bench.ray_backend.LocalHead`) is `ray start --head --block` in its own
process group, with its own temp dir and auth token, so it never touches another Ray on the
machine, and is ended by that group.
Skips by name when Ray is not installed (`pip install 'mazebot[ray]'`).
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from mazebot.bench.results import comparable_rows as rows

pytest.importorskip("ray", reason="Ray is not installed (pip install 'mazebot[ray]')")

MAZEBOT = [sys.executable, "-m", "mazebot"]
SWEEP = ["--worlds", "random:4-5", "--strategies", "wander", "--mappers", "odom,truth",
         "--time", "15", "--worst", "0", "--quiet"]  # fmt: skip


@pytest.fixture(scope="module")
def ray_head() -> Iterator[tuple[str, dict[str, str]]]:
    from mazebot.bench.ray_backend import LocalHead

    head = LocalHead(cpus=2)
    try:
        yield head.address, head.env
    finally:
        head.close()


def test_ray_rows_equal_local_rows(tmp_path: Path, ray_head: tuple[str, dict[str, str]]) -> None:
    address, env = ray_head
    local = subprocess.run([*MAZEBOT, "bench", *SWEEP, "--jobs", "2", "--out", "local"],
                           cwd=tmp_path, capture_output=True, text=True, timeout=300)  # fmt: skip
    assert local.returncode == 0, local.stderr
    remote = subprocess.run([*MAZEBOT, "bench", *SWEEP, "--ray", address, "--out", "ray"],
                            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)  # fmt: skip
    assert remote.returncode == 0, remote.stderr
    a, b = rows(tmp_path / "local" / "results.jsonl"), rows(tmp_path / "ray" / "results.jsonl")
    assert len(a) == 4 and all(r["status"] == "ok" for r in a.values())
    assert a == b
    assert (tmp_path / "local" / "summary.md").read_text() == (
        tmp_path / "ray" / "summary.md"
    ).read_text()
