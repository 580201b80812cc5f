"""`mazebot bench --ray` against a real Ray head on 127.0.0.1: the same rows as the local pool.

The head is started with `ray start --head --block` in its own process group (its own temp
dir and auth token, so it never touches another Ray on the machine) and ended by that group.
Skips by name when Ray is not installed (`pip install 'mazebot[ray]'`).
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from mazebot.bench.results import comparable_rows as rows

pytest.importorskip("ray", reason="Ray is not installed (pip install 'mazebot[ray]')")

MAZEBOT = [sys.executable, "-m", "mazebot"]
SWEEP = ["--worlds", "random:4-5", "--strategies", "wander", "--mappers", "odom,truth",
         "--time", "15", "--worst", "0", "--quiet"]  # fmt: skip


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def ray_head() -> Iterator[tuple[str, dict[str, str]]]:
    temp = tempfile.mkdtemp(prefix="mzray", dir="/tmp")  # unix socket paths must stay short
    port = _free_port()
    env = {**os.environ, "RAY_AUTH_TOKEN": secrets.token_hex(32), "RAY_USAGE_STATS_ENABLED": "0"}
    ray_cli = str(Path(sys.executable).parent / "ray")
    head = subprocess.Popen(
        [ray_cli, "start", "--head", "--block", "--node-ip-address=127.0.0.1", f"--port={port}",
         "--num-cpus=2", "--include-dashboard=false", "--disable-usage-stats",
         "--object-store-memory=100000000", f"--temp-dir={temp}"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while True:
            assert head.poll() is None, "ray start --head exited"
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the Ray head did not come up in 120 s"
                time.sleep(0.5)
        yield f"127.0.0.1:{port}", env
    finally:
        os.killpg(head.pid, signal.SIGTERM)
        with contextlib.suppress(subprocess.TimeoutExpired):
            head.wait(timeout=20)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(head.pid, signal.SIGKILL)  # whatever of the group is left
        head.wait()
        shutil.rmtree(temp, ignore_errors=True)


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
