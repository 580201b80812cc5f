"""Measures: coverage, wall recall/precision, false free, t95, collisions, violations, ATE."""

from mazebot.eval.measures import MapMeasures, coverage, map_measures
from mazebot.eval.truth import GroundTruth

__all__ = ["GroundTruth", "MapMeasures", "coverage", "map_measures"]
