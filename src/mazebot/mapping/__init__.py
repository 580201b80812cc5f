"""Mapping: occupancy grids and the mappers (odom, truth; SLAM lives in mazebot.slam)."""
