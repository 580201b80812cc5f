"""Scale-out backend: the same jobs as Ray tasks (Ray's scheduling, retries and object store).

`--ray auto` joins the cluster Ray finds itself (RAY_ADDRESS or a `ray start` on this host),
`--ray HOST:PORT` a given head, `--ray local` starts a private one-node cluster for the sweep.
Ray is optional at runtime (`pip install 'mazebot[ray]'`); without it, or with an address that
does not answer, `--ray` is one line and exit 2, before any run starts. Tasks run `run_job`
with `NUMBA_NUM_THREADS=1`, so their rows equal the local pool's. The driver keeps at most a few
tasks per cluster CPU in flight and writes each row as it arrives, exactly like the local pool.
"""

from __future__ import annotations

import socket
from collections.abc import Iterator, Sequence
from typing import Any

from mazebot.bench.job import Job
from mazebot.bench.worker import failed_row, run_job
from mazebot.errors import ConfigError

RUNTIME_ENV = {"env_vars": {"NUMBA_NUM_THREADS": "1"}}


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
        kwargs: dict[str, Any] = {"runtime_env": RUNTIME_ENV, "log_to_driver": False,
                                  "logging_level": "WARNING", "configure_logging": True}  # fmt: skip
        if address == "local":
            kwargs.update(num_cpus=workers, include_dashboard=False)
        try:
            ray.init(address=None if address == "local" else address, **kwargs)
        except Exception as err:
            raise ConfigError(
                f"--ray {address}: cannot join the cluster: {' '.join(str(err).split())}"
            ) from None
        self._ray = ray
        self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._task = ray.remote(num_cpus=1, max_retries=3)(run_job)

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
