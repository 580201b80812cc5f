"""The Makefile's Debian install recipe (`make system-deps`), the first thing `make test` runs.

Two checks: the recipe's shell logic, run by the real `make` against stand-in `id`, `sudo` and
`apt-get` (as root: apt-get directly; as a user: through sudo; with neither: one line, exit 2),
and, under `make test`, that this very run went through apt-get's install branch for every
package of the Makefile's one `DEBS` list.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
MAKE = shutil.which("make")
TOOLS = ("sh", "env", "rm", "mv", "cat", "grep", "echo")


def debs() -> list[str]:
    """The Makefile's `DEBS :=` line: the single list of Debian packages."""
    (line,) = re.findall(r"^DEBS := (.+)$", (REPO / "Makefile").read_text(), flags=re.M)
    return line.split()


APT_STUB = """#!/bin/sh
echo "DEBIAN_FRONTEND=$DEBIAN_FRONTEND $*" >> "$CALLS"
case "$*" in *install*) for p in "$@"; do case "$p" in -*|install|*=*) ;; *)
  echo "$p is already the newest version (1.0)." ;; esac; done;
  echo "0 upgraded, 0 newly installed, 0 to remove and 0 not upgraded." ;; esac
"""


def stub_path(tmp_path: Path, uid: int, with_sudo: bool) -> Path:
    """A PATH holding only the tools the recipe needs, with `id`, `apt-get` (and `sudo`) faked."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in TOOLS:
        real = shutil.which(tool)
        assert real, tool
        (bin_dir / tool).symlink_to(real)
    scripts = {"id": f"#!/bin/sh\necho {uid}\n", "apt-get": APT_STUB}
    if with_sudo:
        scripts["sudo"] = '#!/bin/sh\necho "sudo" >> "$CALLS"\nexec "$@"\n'
    for name, text in scripts.items():
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    return bin_dir


def make_system_deps(tmp_path: Path, uid: int, with_sudo: bool) -> subprocess.CompletedProcess:
    assert MAKE
    env = {
        "PATH": str(stub_path(tmp_path, uid, with_sudo)),
        "CALLS": str(tmp_path / "calls"),
        "HOME": str(tmp_path),
    }
    return subprocess.run(
        [MAKE, "-s", "-C", str(REPO), "system-deps", f"APT_LOG={tmp_path / 'apt.log'}"],
        env=env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip


def test_as_root_apt_get_runs_directly_every_time(tmp_path: Path) -> None:
    p = make_system_deps(tmp_path, uid=0, with_sudo=False)
    assert p.returncode == 0, p.stderr
    calls = (tmp_path / "calls").read_text().splitlines()
    assert len(calls) == 2 and "sudo" not in calls
    assert calls[0].startswith("DEBIAN_FRONTEND=noninteractive ") and calls[0].endswith(" update")
    assert calls[1].startswith("DEBIAN_FRONTEND=noninteractive ")
    assert calls[1].endswith("install -y " + " ".join(debs()))
    log = (tmp_path / "apt.log").read_text()
    assert all(f"{pkg} is already the newest version" in log for pkg in debs())


def test_as_a_user_apt_get_runs_through_sudo(tmp_path: Path) -> None:
    p = make_system_deps(tmp_path, uid=1000, with_sudo=True)
    assert p.returncode == 0, p.stderr
    calls = (tmp_path / "calls").read_text().splitlines()
    assert calls[0] == "sudo" and calls[2] == "sudo"
    assert calls[3].startswith("DEBIAN_FRONTEND=noninteractive ") and "install -y" in calls[3]


def test_a_user_without_sudo_gets_one_line(tmp_path: Path) -> None:
    p = make_system_deps(tmp_path, uid=1000, with_sudo=False)
    assert p.returncode != 0
    line, *rest = p.stderr.strip().splitlines()
    assert all(r.startswith("make: ***") for r in rest)  # make's own note of the failed recipe
    assert "run as root or install sudo" in line and "chromium" in line
    assert not (tmp_path / "calls").exists()


def test_this_make_test_ran_the_real_install_branch() -> None:
    """`make test` passes MAZEBOT_APT_LOG: the recipe deleted the old log, ran apt-get install
    for the whole list and kept its output only when it succeeded."""
    log_path = os.environ.get("MAZEBOT_APT_LOG")
    if not log_path:
        pytest.skip(
            "run through `make test`: it installs the Debian packages and sets MAZEBOT_APT_LOG"
        )
    log = Path(log_path).read_text()
    for pkg in debs():
        assert f"{pkg} is already the newest version" in log or f"Setting up {pkg} " in log, pkg
