"""`mazebot bench --ray` against a real Ray head on 127.0.0.1: the same rows as the local pool.

The head (`mazebot.bench.ray_backend.LocalHead`) is `ray start --head --block` in its own
process group, with its own temp dir and auth token, so it never touches another Ray on the
machine, and is ended by that group.
Skips by name when Ray is not installed (`pip install 'mazebot[ray]'`).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from mazebot.bench.results import comparable_rows as rows

pytest.importorskip("ray", reason="Ray is not installed (pip install 'mazebot[ray]')")

MAZEBOT = [sys.executable, "-m", "mazebot"]
SWEEP = ["--worlds", "random:4-5", "--strategies", "wander", "--mappers", "odom,truth",
         "--time", "15", "--worst", "0", "--quiet"]  # fmt: skip


@pytest.fixture(scope="module")
def head() -> Iterator[Any]:
    from mazebot.bench.ray_backend import LocalHead

    head = LocalHead(cpus=2)
    try:
        yield head
    finally:
        head.close()


@pytest.fixture(scope="module")
def ray_head(head: Any) -> tuple[str, dict[str, str]]:
    return head.address, head.env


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


PROBE = """
import os, ray
ray.init(address=os.environ["PROBE_ADDRESS"], log_to_driver=False, logging_level="ERROR")

@ray.remote(num_cpus=1)
def probe():
    return os.nice(0)

print(sorted(ray.get([probe.remote() for _ in range(4)])))
"""


def test_a_head_of_our_own_runs_its_workers_at_the_drivers_priority(head: Any) -> None:
    """Ray's default worker niceness (15) would lose every core to any other process."""
    p = subprocess.run([sys.executable, "-c", PROBE], env={**head.env, "PROBE_ADDRESS": head.address},
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert p.returncode == 0, p.stderr
    ours = os.nice(0)  # the head started from this process, at its priority (0 unless niced)
    assert p.stdout.strip().splitlines()[-1] == str([ours] * 4), p.stdout


def test_ray_local_starts_a_private_cluster_with_the_same_rows(tmp_path: Path) -> None:
    small = ["--worlds", "random:4", "--strategies", "wander", "--mappers", "odom", "--time", "5",
             "--worst", "0", "--quiet"]  # fmt: skip
    for name, backend in (("local", ["--jobs", "1"]), ("ray", ["--ray", "local"])):
        p = subprocess.run([*MAZEBOT, "bench", *small, *backend, "--out", name], cwd=tmp_path,
                           capture_output=True, text=True, timeout=300)  # fmt: skip
        assert p.returncode == 0, p.stderr
    a, b = rows(tmp_path / "local" / "results.jsonl"), rows(tmp_path / "ray" / "results.jsonl")
    assert len(a) == 1 and a == b
