"""Keep Python's full garbage collections out of the 10 Hz loop.

CPython's cycle collector scans every tracked object now and then (a "generation 2"
collection). After start-up most of them are the modules, numba's dispatchers, the config and
the world: objects that live for the whole process. Scanning them took 190 ms of CPU on the
project VM (2 cores, 24 GB), inside whichever strategy step it landed (the 175-256 ms step
worsts of issue 11's tenth-session sweep; `benchmarks/step_spikes.py`). `settle()` collects once
and moves every surviving object into the permanent generation (`gc.freeze`), so later
collections scan only what the run itself makes. Call it at an edge (the CLI, the ROS node, the
bench worker) after setting up and before the loop; it changes no result.
"""

from __future__ import annotations

import gc


def settle() -> None:
    """Collect the garbage of the set-up, then freeze what is left out of later scans."""
    gc.collect()
    gc.freeze()
