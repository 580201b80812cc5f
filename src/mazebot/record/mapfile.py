"""ROS map_server files: `map.pgm` + `map.yaml`, written atomically, and read back.

Cell values follow nav_msgs/OccupancyGrid (−1 unknown, 0 free, 100 occupied) and the PGM uses
map_saver's shades (254 free, 0 occupied, 205 unknown; trinary mode). The image's first row is
the grid's highest row, as map_server expects; `origin` is the lower-left corner of the map in
the map frame (the robot's start pose).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from mazebot.atomic import atomic_write_bytes, atomic_write_text
from mazebot.errors import RunError
from mazebot.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid

FREE_SHADE, OCC_SHADE, UNKNOWN_SHADE = 254, 0, 205


def grid_to_pgm(grid: OccupancyGrid) -> bytes:
    img = np.full(grid.data.shape, UNKNOWN_SHADE, dtype=np.uint8)
    img[grid.data == FREE] = FREE_SHADE
    img[grid.data == OCCUPIED] = OCC_SHADE
    img = img[::-1]
    header = f"P5\n# mazebot map, {grid.resolution_m:.3f} m/cell\n{grid.width} {grid.height}\n255\n"
    return header.encode("ascii") + img.tobytes()


def write_map(grid: OccupancyGrid, directory: str | Path, stem: str = "map") -> tuple[Path, Path]:
    """Write `<stem>.pgm` and `<stem>.yaml` into `directory`; returns both paths."""
    d = Path(directory)
    pgm, yml = d / f"{stem}.pgm", d / f"{stem}.yaml"
    atomic_write_bytes(pgm, grid_to_pgm(grid))
    meta = {
        "image": pgm.name,
        "mode": "trinary",
        "resolution": float(grid.resolution_m),
        "origin": [float(grid.origin_x_m), float(grid.origin_y_m), 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    atomic_write_text(yml, yaml.safe_dump(meta, sort_keys=False))
    return pgm, yml


def read_map(yaml_path: str | Path) -> OccupancyGrid:
    """Read a map_server pair back into an OccupancyGrid."""
    yp = Path(yaml_path)
    try:
        meta = yaml.safe_load(yp.read_text())
        raw = (yp.parent / meta["image"]).read_bytes()
    except (OSError, KeyError, TypeError, yaml.YAMLError) as err:
        raise RunError(f"{yp}: not a readable map_server map ({err}); pass a map.yaml") from None
    parts = raw.split(maxsplit=4) if not raw.startswith(b"P5\n#") else None
    if parts is None:  # skip one comment line
        lines = raw.split(b"\n", 2)
        parts = [lines[0], *lines[2].split(maxsplit=3)]
    magic, w, h, _maxval, pix = parts
    if magic != b"P5":
        raise RunError(f"{yp}: image is not a binary PGM (P5); re-save the map")
    img = np.frombuffer(pix, dtype=np.uint8)[: int(w) * int(h)].reshape(int(h), int(w))[::-1]
    p = img.astype(np.float64) / 255.0
    occ = 1.0 - p if not meta.get("negate", 0) else p
    data = np.full(img.shape, UNKNOWN, dtype=np.int8)
    data[occ > meta["occupied_thresh"]] = OCCUPIED
    data[occ < meta["free_thresh"]] = FREE
    ox, oy = meta["origin"][:2]
    return OccupancyGrid(float(meta["resolution"]), float(ox), float(oy), data)
