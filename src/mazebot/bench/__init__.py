"""Sweeps of many runs: suite files, a local process pool, a Ray backend, tables and plots.

`suite` validates a sweep into `Job`s, `worker.run_job` runs one job into a row, `local` and
`ray_backend` execute jobs, `results` appends rows crash-safely, `sweep` resumes and reports,
`table` and `plots` summarize. The `mazebot bench` command (cli/bench.py) is the adapter.
"""
