"""`mazebot monitor RUN_DIR` as a user runs it: serves a recording; bad input exits 2, one line."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from mazebot.monitor.synthetic import synthetic_frames
from mazebot.record.telemetry import FILE_NAME, TelemetryRecorder

pytestmark = pytest.mark.timeout(60)
CMD = [sys.executable, "-c", "from mazebot.cli import main; main()", "monitor"]


def test_missing_run_dir_is_exit_2_with_one_line(tmp_path: Path) -> None:
    p = subprocess.run([*CMD, str(tmp_path / "nope")], capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "no such run directory" in lines[0]
    assert "Traceback" not in p.stderr


def test_damaged_recording_is_exit_2_with_one_line(tmp_path: Path) -> None:
    (tmp_path / FILE_NAME).write_text("garbage\n")
    p = subprocess.run([*CMD, str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 2 and "line 1" in p.stderr and "Traceback" not in p.stderr


def test_serves_a_recording_until_ctrl_c(tmp_path: Path) -> None:
    rec = TelemetryRecorder(tmp_path)
    for f in synthetic_frames(30):
        rec.on_frame(f)
    rec.close()
    proc = subprocess.Popen(
        [*CMD, str(tmp_path), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        url = None
        deadline = time.monotonic() + 30
        assert proc.stdout is not None
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            m = re.search(r"dashboard: (http://127\.0\.0\.1:\d+/)", line)
            url = m.group(1) if m else None
        assert url is not None, "no dashboard address printed"
        health = None
        while health is None and time.monotonic() < deadline:
            try:
                health = httpx.get(url + "healthz").json()
            except httpx.HTTPError:
                time.sleep(0.1)
        assert health == {"mode": "replay", "clients": 0, "frames": 30, "duration_s": 2.9}
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=15) in (0, 130)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
