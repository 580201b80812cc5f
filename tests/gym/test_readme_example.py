"""The README's Gymnasium example runs as written: one random-policy episode, coverage printed."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def readme_example() -> str:
    text = (REPO / "README.md").read_text()
    section = text.split("## A Gymnasium environment for learned explorers", 1)[1]
    return section.split("```python\n", 1)[1].split("```", 1)[0]


def test_readme_example_runs_one_episode_and_prints_coverage() -> None:
    code = readme_example()
    assert "env.step(env.action_space.sample())" in code
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stderr
    m = re.fullmatch(
        r"coverage (\d\.\d{3}) after (\d+) s, (\d+) bumps, 0 speed-rule violations\n", done.stdout
    )
    assert m, done.stdout
    assert 0.0 < float(m.group(1)) <= 1.0
    assert int(m.group(2)) == 480  # a random policy does not finish the maze: the time limit


def test_mazebot_without_the_gym_package_does_not_import_gymnasium() -> None:
    code = (
        "import sys, mazebot.cli, mazebot.runner, mazebot.monitor\n"
        "assert 'gymnasium' not in sys.modules, 'gymnasium imported'\n"
        "import mazebot.gym\n"
        "assert 'gymnasium' in sys.modules\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
