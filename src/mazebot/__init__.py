"""mazebot: a TurtleBot 2 that explores an unknown maze and maps it on its own.

The core (world, sim, mapping, slam, explore, safety, eval) is pure Python + numpy: no I/O, no
wall clock, no globals. Adapters (cli, monitor, record, ros) sit at the edge.
"""

__version__ = "0.1.0"
