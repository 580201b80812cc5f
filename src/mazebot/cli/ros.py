"""`mazebot ros explore` and `mazebot ros sim`: the ROS 1 nodes (see mazebot.ros)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mazebot.config import load_config


def register(app: typer.Typer) -> None:
    ros_app = typer.Typer(help="ROS 1 nodes: the explorer on a TurtleBot 2, the simulator as one.")
    app.add_typer(ros_app, name="ros")

    @ros_app.command("explore")
    def explore(
        strategy: Annotated[
            str | None, typer.Option(help="frontier | grid | wall | wander")
        ] = None,
        mapper: Annotated[str | None, typer.Option(help="slam | odom")] = None,
        seed: Annotated[
            int, typer.Option(help="seed of the strategy's and mapper's randomness")
        ] = 0,
        config: Annotated[Path | None, typer.Option(help="YAML config file")] = None,
    ) -> None:
        """Explore with a real (or Gazebo, or `mazebot ros sim`) TurtleBot 2."""
        from mazebot.cli.run import check_names
        from mazebot.ros.explorer_node import run_explorer

        strategy, mapper = check_names(strategy, mapper)
        if mapper == "truth":
            from mazebot.errors import ConfigError

            raise ConfigError("--mapper: 'truth' exists only in simulation; use slam or odom")
        run_explorer(load_config(config), strategy, mapper, seed)

    @ros_app.command("sim")
    def sim(
        world: Annotated[Path | None, typer.Option(help="world file (.yaml or .world)")] = None,
        seed: Annotated[int, typer.Option(help="maze, start and noise seed")] = 0,
        config: Annotated[Path | None, typer.Option(help="YAML config file")] = None,
    ) -> None:
        """Publish a simulated TurtleBot 2 (odom, scan, bumper) driven by cmd_vel."""
        from mazebot.cli.run import resolve_world
        from mazebot.ros.sim_node import run_sim

        cfg = load_config(config)
        run_sim(resolve_world(world, seed, radius_m=cfg.robot.radius_m), cfg, seed)
