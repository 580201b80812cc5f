"""`mazebot bound WORLD`: the physical lower bound on the time to map a world.

A thin adapter over `mazebot.eval.explorable`: for the world's start (or `--start`, or a seeded
random start, as `mazebot run` picks it) it prints how many cells are explorable and the times
before which no strategy can have seen 95 %, 99 % and all of them, driving at the contest's
0.25 m/s with a 360° sensor and free rotation — and the same times at the speed the contest
rule allows along the way (0.1 m/s where the robot's edge is within 0.25 m of a surface,
`mazebot.eval.rule_speed`), so that the reader sees how much of a run's time the rule takes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mazebot.errors import ConfigError


def register(app: typer.Typer) -> None:
    @app.command("bound")
    def bound_cmd(
        world: Annotated[Path, typer.Argument(help="world file (.yaml or Gazebo .world)")],
        start: Annotated[
            str | None,
            typer.Option(
                help="start pose 'x,y,yaw_deg'", show_default="the world's, else a seeded one"
            ),
        ] = None,
        seed: Annotated[int, typer.Option(help="seed of the start when the world has none")] = 0,
        speed: Annotated[
            float | None,
            typer.Option(help="top speed, m/s", show_default="contest.max_speed_mps, 0.25"),
        ] = None,
        config: Annotated[
            Path | None,
            typer.Option(
                help="YAML config file (robot.radius_m, contest.max_speed_mps)",
                show_default="built-in settings",
            ),
        ] = None,
    ) -> None:
        """Print the lower bound on t95 / t99 for a world and a start."""
        from mazebot.cli.run import parse_start, resolve_world
        from mazebot.config import load_config
        from mazebot.eval.explorable import PASSAGE_M, lower_bound
        from mazebot.eval.rule_speed import rule_lower_bound
        from mazebot.eval.truth import GroundTruth

        cfg = load_config(config)
        if speed is None:
            speed = cfg.contest.max_speed_mps
        if not speed > 0:
            raise ConfigError(f"--speed: must be a positive speed in m/s, got {speed}")
        w = resolve_world(world, seed, parse_start(start), cfg.robot.radius_m)
        assert w.start is not None
        gt = GroundTruth(w, w.start)
        lb = lower_bound(gt.analysis, speed)
        con = cfg.contest
        near_mps = min(con.near_speed_mps, speed)
        rb = rule_lower_bound(
            gt.analysis, gt.sd, gt.res, cfg.robot.radius_m, con.near_distance_m, near_mps, speed
        )
        s = w.start
        typer.echo(
            f"{w.name}: start ({s.x_m:g}, {s.y_m:g}), {lb.cells} explorable cells "
            f"(0.05 m, seen from poses reachable through passages >= {PASSAGE_M:g} m)\n"
            f"lower bound at {speed:g} m/s: t95 {lb.t95_s:.1f} s, t99 {lb.t99_s:.1f} s, "
            f"all {lb.t100_s:.1f} s\n"
            f"at the rule's speed ({near_mps:g} m/s with the edge within "
            f"{con.near_distance_m:g} m of a surface): t95 {rb.t95_s:.1f} s, "
            f"t99 {rb.t99_s:.1f} s, all {rb.t100_s:.1f} s"
        )
