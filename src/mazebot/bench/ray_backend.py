"""Scale-out backend: the same jobs as Ray tasks (Ray's scheduling, retries and object store).

`--ray auto` joins the cluster Ray finds itself (RAY_ADDRESS or a `ray start` on this host),
`--ray HOST:PORT` a given head, `--ray local` starts a private one-node cluster for the sweep.
Ray is optional at runtime (`pip install 'mazebot[ray]'`); without it, or with an address that
does not answer, `--ray` is one line and exit 2, before any run starts. Tasks run `run_job`
with one numba thread (`ray_task`), so their rows equal the local pool's; no job runtime
environment, so Ray's prestarted workers take the first tasks at once (a runtime environment
would have Ray start new workers for the sweep through its runtime-env agent). A head started
here (`--ray local`, `LocalHead`) runs its workers at the driver's priority (Ray's default is
nice 15: on a shared machine they would lose every core to any other process) and collects no
metrics. The driver keeps at most a few tasks per cluster CPU in flight and writes each row as
it arrives, exactly like the local pool.
"""

from __future__ import annotations

import json
import socket
from collections.abc import Iterator, Sequence
from typing import Any

from mazebot.bench.job import Job
from mazebot.bench.ray_task import run_job_one_thread
from mazebot.bench.worker import failed_row
from mazebot.errors import ConfigError

# a head of our own (`--ray local`, `LocalHead`): workers at the driver's priority, no metrics
HEAD_SYSTEM_CONFIG = {"worker_niceness": 0, "enable_metrics_collection": False}


def _check_reachable(address: str, timeout_s: float = 5.0) -> None:
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(f"--ray: expected 'auto', 'local' or HOST:PORT, got '{address}'")
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as err:
        raise ConfigError(
            f"--ray: no Ray cluster answers at {address} ({err.strerror or err}); "
            "start one with `ray start --head` or pass the head's HOST:PORT"
        ) from None


class RayBackend:
    name = "ray"

    def __init__(self, address: str, workers: int) -> None:
        try:
            import ray
        except ImportError:
            raise ConfigError(
                "--ray: Ray is not installed; pip install 'mazebot[ray]' or drop --ray"
            ) from None
        if address not in ("auto", "local"):
            _check_reachable(address)
        kwargs: dict[str, Any] = {"log_to_driver": False, "logging_level": "WARNING",
                                  "configure_logging": True}  # fmt: skip
        if address == "local":
            kwargs.update(num_cpus=workers, include_dashboard=False,
                          _system_config=HEAD_SYSTEM_CONFIG)  # fmt: skip
        try:
            ray.init(address=None if address == "local" else address, **kwargs)
        except Exception as err:
            raise ConfigError(
                f"--ray {address}: cannot join the cluster: {' '.join(str(err).split())}"
            ) from None
        self._ray = ray
        self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._task = ray.remote(num_cpus=1, max_retries=3)(run_job_one_thread)

    def run(
        self, jobs: Sequence[Job], keep: str = "none", keep_dir: str | None = None
    ) -> Iterator[dict[str, Any]]:
        ray = self._ray
        queue = list(reversed(jobs))
        inflight: dict[Any, Job] = {}
        while queue or inflight:
            while queue and len(inflight) < 2 * self.workers:
                job = queue.pop()
                inflight[self._task.remote(job, keep, keep_dir)] = job
            ready, _ = ray.wait(list(inflight), num_returns=1)
            for ref in ready:
                job = inflight.pop(ref)
                try:
                    yield ray.get(ref)
                except ray.exceptions.RayError as err:
                    yield failed_row(job, f"ray: {' '.join(str(err).split())[:300]}")

    def close(self, kill: bool = False) -> None:
        self._ray.shutdown()


class LocalHead:
    """A private Ray head on 127.0.0.1 (`ray start --head --block`) for tests and benchmarks.

    Its own process group, temp dir and auth token, so it never touches another Ray on the
    machine; `close()` ends exactly that group. `env` is what a client needs to join it.
    """

    def __init__(self, cpus: int, start_timeout_s: float = 120.0) -> None:
        import os
        import secrets
        import subprocess
        import sys
        import tempfile
        import time
        from pathlib import Path

        self.temp = tempfile.mkdtemp(prefix="mzray", dir="/tmp")  # unix sockets: short paths
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = int(s.getsockname()[1])
        self.address = f"127.0.0.1:{port}"
        self.env = {**os.environ, "RAY_AUTH_TOKEN": secrets.token_hex(32),
                    "RAY_USAGE_STATS_ENABLED": "0"}  # fmt: skip
        ray_cli = str(Path(sys.executable).parent / "ray")
        t0 = time.monotonic()
        self._proc = subprocess.Popen(
            [ray_cli, "start", "--head", "--block", "--node-ip-address=127.0.0.1",
             f"--port={port}", f"--num-cpus={cpus}", "--include-dashboard=false",
             "--disable-usage-stats", "--object-store-memory=100000000",
             f"--temp-dir={self.temp}", f"--system-config={json.dumps(HEAD_SYSTEM_CONFIG)}"],
            env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True,
        )  # fmt: skip
        while True:
            if self._proc.poll() is not None:
                self.close()
                raise RuntimeError("ray start --head exited")
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                if time.monotonic() - t0 > start_timeout_s:
                    self.close()
                    raise RuntimeError(f"no Ray head after {start_timeout_s:g} s") from None
                time.sleep(0.5)
        self.startup_s = time.monotonic() - t0

    def cpu_s(self) -> float:
        """CPU time (user + system, s) used so far by the head's live processes (GCS, raylet,
        agents, idle workers) and the children they reaped; the workers of a finished job are
        not reaped by them and not counted (their runs' CPU is in the rows' `cpu_s`)."""
        import os
        from pathlib import Path

        sid, tick, total = os.getsid(self._proc.pid), os.sysconf("SC_CLK_TCK"), 0.0
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[3]) == sid:  # from proc(5)'s 3rd field: session, utime … cstime
                total += sum(int(f) for f in fields[11:15]) / tick
        return total

    def close(self) -> None:
        import contextlib
        import os
        import shutil
        import signal
        import subprocess

        with contextlib.suppress(ProcessLookupError):
            os.killpg(self._proc.pid, signal.SIGTERM)
        with contextlib.suppress(subprocess.TimeoutExpired):
            self._proc.wait(timeout=20)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self._proc.pid, signal.SIGKILL)  # whatever of the group is left
        self._proc.wait()
        shutil.rmtree(self.temp, ignore_errors=True)
