"""The embedded backend: a local process pool, one numba thread per worker.

Workers are spawned (not forked) with `NUMBA_NUM_THREADS=1` in their environment, so N
workers use N cores and never fight over them; they ignore SIGINT (the driver owns Ctrl-C and
ends them) and, on Linux, die with the driver even when it is SIGKILLed. Each worker leads its
own session: where the kernel shares CPU time between sessions (autogroup), N workers get N
shares on a busy machine instead of one shared between them, as Ray's workers (in the head's
session) do. Rows are yielded as runs finish. A worker that dies (a crash, the OOM killer)
breaks the pool: it is rebuilt and the runs in flight are tried again; a run that was in flight
at `MAX_ATTEMPTS` breaks is recorded as failed.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import sys
from collections import deque
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from mazebot.bench.job import Job
from mazebot.bench.worker import failed_row, run_job

MAX_ATTEMPTS = 3


def _init_worker() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform == "linux":  # die with the driver, even when it is SIGKILLed
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        if os.getppid() == 1:  # the driver died before prctl took effect
            os._exit(1)
        os.setsid()  # its own session: the kernel shares CPU between sessions (autogroup)


def default_jobs() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


class LocalPool:
    name = "local"

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._ex: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._ex is None:
            os.environ["NUMBA_NUM_THREADS"] = "1"  # inherited by the spawned workers
            self._ex = ProcessPoolExecutor(
                self.workers, mp_context=mp.get_context("spawn"), initializer=_init_worker
            )
        return self._ex

    def run(
        self, jobs: Sequence[Job], keep: str = "none", keep_dir: str | None = None
    ) -> Iterator[dict[str, Any]]:
        pending = deque((j, 0) for j in jobs)
        inflight: dict[Future[dict[str, Any]], tuple[Job, int]] = {}
        while pending or inflight:
            while pending and len(inflight) < 2 * self.workers:
                job, attempts = pending.popleft()
                fut = self._executor().submit(run_job, job, keep, keep_dir)
                inflight[fut] = (job, attempts)
            done, _ = wait(inflight, return_when=FIRST_COMPLETED)
            broken = False
            for fut in done:
                job, attempts = inflight.pop(fut)
                try:
                    yield fut.result()
                except BrokenProcessPool:
                    broken = True
                    if attempts + 1 >= MAX_ATTEMPTS:
                        yield failed_row(job, "worker process died (crash or out of memory)")
                    else:
                        pending.appendleft((job, attempts + 1))
            if broken:
                for fut, (job, attempts) in list(inflight.items()):
                    pending.appendleft((job, attempts + 1))
                    del inflight[fut]
                self._shutdown(kill=True)

    def _shutdown(self, kill: bool) -> None:
        ex, self._ex = self._ex, None
        if ex is None:
            return
        if kill:
            for p in list(getattr(ex, "_processes", {}).values()):
                p.kill()
        ex.shutdown(wait=not kill, cancel_futures=True)

    def close(self, kill: bool = False) -> None:
        self._shutdown(kill)
