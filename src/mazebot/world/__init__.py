"""Worlds: the contest maze model, world files, Gazebo SDF import, random mazes, rasters."""

from mazebot.world.model import (
    ROBOT_RADIUS_M,
    Box,
    Cylinder,
    Obstacle,
    World,
    distance_to_obstacles,
)

__all__ = ["ROBOT_RADIUS_M", "Box", "Cylinder", "Obstacle", "World", "distance_to_obstacles"]
