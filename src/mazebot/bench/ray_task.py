"""The function Ray runs for one job: `run_job` with one numba thread, in any worker.

Importing this module imports no numba (nor the runner), so a worker Ray started before the
sweep (a prestarted idle worker, without a job runtime environment) can take a job: the thread
count is set here, before the first kernel import, and again through numba in a worker that
imported numba earlier. Rows do not depend on it (the kernels' results never depend on the
thread count); the point is that N workers use N cores, as the local pool's do.
"""

from __future__ import annotations

import os
from typing import Any


def run_job_one_thread(job: Any, keep: str = "none", keep_dir: str | None = None) -> dict:
    os.environ["NUMBA_NUM_THREADS"] = "1"  # read by numba at its first import in this worker
    import numba

    numba.set_num_threads(1)
    from mazebot.bench.worker import run_job

    return run_job(job, keep, keep_dir)
