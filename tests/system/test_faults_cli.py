"""End to end: `mazebot run --faults PRESET|FILE` as a user runs it, one short run per preset.

Each run uses a config that makes its preset's faults come early and often, so a 20 s run
meets several; it must end normally with every output written, 0 violations and 0
penetration, and show the faults and the governor's reaction in run.json and the telemetry.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mazebot.record.run_output import RUN_FILES

MAZEBOT = [sys.executable, "-m", "mazebot"]
OFTEN = {
    "veer": {},
    "dropout": {"dropout_gap_s": 3.0, "burst_gap_s": 3.0},
    "ghosts": {"ghost_gap_s": 1.5},
    "odom-jump": {"odom_jump_gap_s": 3.0},
    "stuck-bumper": {"stuck_bumper_gap_s": 3.0},
    "kidnap": {"kidnap_gap_s": 6.0},
    "lag": {"lag_gap_s": 3.0},
    "all": {"all_gap_s": 1.5},
}
KINDS = {
    "veer": {"veer"},
    "dropout": {"dropout", "nan_burst"},
    "ghosts": {"ghost"},
    "odom-jump": {"odom_jump", "odom_reset"},
    "stuck-bumper": {"stuck_bumper"},
    "kidnap": {"kidnap"},
    "lag": {"lag"},
}
# a governor state each preset must show at least once in 20 s
REACTION = {
    "dropout": {"stale_scan", "nan_scan"},
    "odom-jump": {"odom_jump"},
    "stuck-bumper": {"bumper", "bumper_stuck"},
    "lag": {"late_ticks"},
}


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*MAZEBOT, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def frames(out: Path) -> list[dict]:
    recs = (json.loads(line) for line in (out / "telemetry.jsonl").read_text().splitlines())
    return [r for r in recs if r.get("type") == "frame"]


@pytest.mark.parametrize("preset", list(OFTEN))
def test_every_preset_runs_to_the_end_with_every_output(tmp_path: Path, preset: str) -> None:
    cfg = tmp_path / "often.yaml"
    fields = {"first_s": 2.0, **OFTEN[preset]}
    cfg.write_text("faults:\n" + "".join(f"  {k}: {v}\n" for k, v in fields.items()))
    out = tmp_path / "r"
    p = run("run", "--seed", "2", "--time", "20", "--faults", preset, "--config", str(cfg),
            "--out", str(out), "--quiet", cwd=tmp_path)  # fmt: skip
    assert p.returncode == 0, p.stderr
    for name in (*RUN_FILES, "telemetry.jsonl"):
        assert (out / name).is_file(), name
    rec = json.loads((out / "run.json").read_text())
    assert rec["end_reason"] in ("time", "done")
    assert rec["config"]["faults"]["preset"] == preset
    m = rec["measures"]
    assert m["violations"] == 0 and m["max_penetration_m"] == 0.0
    f = rec["faults"]
    assert f["preset"] == preset and f["schedule"]
    started = {n["kind"] for n in f["log"] if n["phase"] == "start"}
    if preset == "veer":
        assert [s["kind"] for s in f["schedule"]] == ["veer"]
    elif preset == "all":
        assert len(started) >= 3
    else:
        assert started and started <= KINDS[preset]
    fr = frames(out)
    assert all(x["extra"]["faults"]["preset"] == preset for x in fr)
    if preset != "veer":
        shown = {e["kind"] for x in fr for e in x["extra"]["faults"]["events"]}
        assert started <= shown  # each fault appears in the telemetry as it happens
    states = {x["safety_state"]["state"] for x in fr}
    if preset in REACTION:
        assert states & REACTION[preset], states
    if preset == "lag":
        assert any(x["extra"]["brain"].startswith("skipped") for x in fr)


KIDNAP = "version: 1\nfaults:\n  - {kind: kidnap, at_s: 12, distance_m: 0.8, direction_deg: 180, turn_deg: 25}\n"


def kidnapped(
    tmp_path: Path, *config: str, faults: str = KIDNAP, time_s: int = 30
) -> tuple[subprocess.CompletedProcess[str], Path]:
    f = tmp_path / "kidnap.yaml"
    f.write_text(faults)
    out = tmp_path / "k"
    p = run("run", "--seed", "2", "--time", str(time_s), "--faults", str(f), "--out", str(out),
            *config, cwd=tmp_path)  # fmt: skip
    assert p.returncode == 0, p.stderr
    return p, out


def moves_within_5_s(out: Path, after_s: float) -> bool:
    moving = [x["t_s"] for x in frames(out) if x["t_s"] > after_s and abs(x["velocity"][1]) > 0.1]
    return bool(moving) and moving[0] - after_s <= 5.0


def test_a_kidnapped_robot_re_localises_in_its_map_and_moves_on(tmp_path: Path) -> None:
    # the second kidnap comes 8 s after the first re-localisation: it is re-localised too
    again = "  - {kind: kidnap, at_s: 33, distance_m: 0.6, direction_deg: 60, turn_deg: -20}\n"
    p, out = kidnapped(tmp_path, faults=KIDNAP + again, time_s=60)
    assert "re-localised in the same map" in p.stdout and "map lost" not in p.stdout
    rec = json.loads((out / "run.json").read_text())
    assert rec["faults"]["maps_lost"] == [] and rec["measures"]["maps_lost"] == 0
    r, r2 = rec["faults"]["relocalisations"]
    assert r["accepted"] and 12.0 < r["started_s"] < 17.0 < r["t_s"] < r["started_s"] + 14.0
    assert r2["accepted"] and 33.0 < r2["started_s"] < 45.0
    for x in (r, r2):
        assert x["turned_deg"] >= 355.0
        assert x["error_m"] < 0.1 and x["error_deg"] < 3.0  # judged against the truth
    assert rec["measures"]["relocalised"] == 2 and rec["measures"]["violations"] == 0
    turning = [x for x in frames(out) if r["started_s"] < x["t_s"] < r["t_s"] - 0.5]
    assert turning and all(x["status"] == "scanning" for x in turning)
    assert frames(out)[-1]["extra"]["relocalised"] == "2 of 2"  # the dashboard's Faults panel
    assert moves_within_5_s(out, r["t_s"]) and moves_within_5_s(out, r2["t_s"])


def test_a_kidnap_without_re_localisation_is_declared_a_lost_map_and_the_robot_moves_on(
    tmp_path: Path,
) -> None:
    cfg = tmp_path / "noreloc.yaml"
    cfg.write_text("recovery: {reloc_enabled: false}\n")
    p, out = kidnapped(tmp_path, "--config", str(cfg))
    assert "map lost at" in p.stdout and "a new map was started" in p.stdout
    rec = json.loads((out / "run.json").read_text())
    lost = rec["faults"]["maps_lost"]
    assert len(lost) == 1 and 12.0 < lost[0]["t_s"] < 17.0
    assert "the map is lost" in lost[0]["reason"]
    assert rec["measures"]["maps_lost"] == 1 and rec["faults"]["relocalisations"] == []
    fr = frames(out)
    states = [(x["t_s"], x["safety_state"]["state"]) for x in fr]
    assert any(s == "map_lost" for _, s in states)
    back = [t for t, s in states if t > lost[0]["t_s"] and s not in ("map_lost", "map_suspect")]
    assert back and back[0] - lost[0]["t_s"] <= 5.0
    assert moves_within_5_s(out, lost[0]["t_s"])


@pytest.mark.parametrize(
    ("arg", "message"),
    [
        ("kidnapp", "--faults: unknown preset 'kidnapp' (did you mean 'kidnap'?)"),
        ("missing.yaml", "missing.yaml: cannot read fault file"),
        ("bad.yaml", "bad.yaml: faults[0].bumper: Input should be 'left', 'center' or 'right'"),
        ("late.yaml", "late.yaml: faults[0]: to_frac must be above from_frac"),
    ],
)
def test_a_bad_faults_option_is_one_line_and_exit_2(tmp_path: Path, arg: str, message: str) -> None:
    (tmp_path / "bad.yaml").write_text(
        "version: 1\nfaults:\n  - {kind: stuck_bumper, at_s: 5, bumper: back}\n"
    )
    (tmp_path / "late.yaml").write_text(
        "version: 1\nfaults:\n  - {kind: nan_burst, at_s: 1, from_frac: 0.5, to_frac: 0.2}\n"
    )
    p = run("run", "--seed", "1", "--time", "5", "--faults", arg, "--out", str(tmp_path / "x"),
            cwd=tmp_path)  # fmt: skip
    assert p.returncode == 2
    assert message in p.stderr and len(p.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
