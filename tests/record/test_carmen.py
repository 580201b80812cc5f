from __future__ import annotations

import math
from pathlib import Path

import pytest

from mazebot.errors import BagError
from mazebot.record.carmen import read_carmen


def _flaser(t: float, n: int = 180, r: float = 2.0, x: float = 0.0) -> str:
    ranges = " ".join(f"{r:.2f}" for _ in range(n))
    # laser 0.1 m ahead of the robot, robot at (x, 0, 0)
    return f"FLASER {n} {ranges} {x + 0.1:.3f} 0.0 0.0 {x:.3f} 0.0 0.0 {t:.3f} host {t:.3f}"


def _robotlaser(t: float, n: int = 4) -> str:
    ranges = " ".join("3.0" for _ in range(n))
    return (
        f"ROBOTLASER1 0 -0.5 1.0 {1.0 / (n - 1):.6f} 30.0 0.01 0 {n} {ranges} 0 "
        f"0.2 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.5 0.5 0.0 {t:.3f} host {t:.3f}"
    )


def test_reads_odom_and_flaser(tmp_path: Path) -> None:
    lines = ["# a comment", "PARAM robot_use_laser on"]
    for i in range(5):
        lines.append(f"ODOM {0.1 * i:.2f} 0.0 0.0 0.1 0.0 0.0 {0.2 * i:.3f} host {0.2 * i:.3f}")
        lines.append(_flaser(0.2 * i + 0.1, x=0.1 * i))
    p = tmp_path / "a.log"
    p.write_text("\n".join(lines) + "\n")
    log = read_carmen(p)
    assert len(log.scans) == 5 and len(log.odom_stamps_s) == 5
    s = log.scans[0]
    assert len(s.ranges) == 180 and s.angle_min == pytest.approx(-math.pi / 2)
    assert s.angle_min + s.angle_increment * 179 == pytest.approx(math.pi / 2)
    assert log.laser_pose is not None and log.laser_pose.x_m == pytest.approx(0.1)
    assert log.warnings == ()


def test_robotlaser_and_odometry_from_laser_lines(tmp_path: Path) -> None:
    p = tmp_path / "b.log"
    p.write_text("\n".join(_robotlaser(0.1 * i) for i in range(3)) + "\n")
    log = read_carmen(p)
    assert len(log.scans) == 3 and len(log.scans[0].ranges) == 4
    assert log.scans[0].angle_min == pytest.approx(-0.5) and log.scans[0].range_max == 30.0
    assert log.laser_pose.x_m == pytest.approx(0.2)
    assert any("no ODOM" in w for w in log.warnings)


def test_unknown_and_malformed_lines_are_warned_about(tmp_path: Path) -> None:
    p = tmp_path / "c.log"
    p.write_text(
        "\n".join(
            [
                _flaser(0.0),
                "WEIRDTHING 1 2 3",
                "WEIRDTHING 4",
                "FLASER 180 1 2",
                "ODOM 0 0 0 0 0 0 0 h 0",
            ]
        )
    )
    log = read_carmen(p)
    assert len(log.scans) == 1
    assert any("unknown type: WEIRDTHING ×2" in w for w in log.warnings)
    assert any("malformed lines: FLASER ×1" in w for w in log.warnings)


def test_a_log_without_laser_lines(tmp_path: Path) -> None:
    p = tmp_path / "d.log"
    p.write_text("ODOM 0 0 0 0 0 0 0 h 0\n")
    with pytest.raises(BagError, match="no FLASER or ROBOTLASER1"):
        read_carmen(p)
    with pytest.raises(BagError, match="cannot read"):
        read_carmen(tmp_path / "missing.log")
