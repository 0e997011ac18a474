"""Geometry: vehicle footprints, paths through a network and where two paths cross.

Pure (math only): lane shapes and links come in through :class:`LaneSource`, so it is tested
without SUMO.
"""

from gt_plugin.geometry.footprint import (QCAR2_BODY, Body, footprint_to_polyline_m,
                                         footprint_within_m, footprints_overlap, pose)
from gt_plugin.geometry.paths import (Conflict, ConflictCache, LaneSource, Path, PathError,
                                      build_path, centre_s, find_conflict, lane_path)

__all__ = ["Body", "QCAR2_BODY", "pose", "footprints_overlap", "footprint_to_polyline_m",
           "footprint_within_m",
           "LaneSource", "Path", "Conflict", "ConflictCache", "PathError", "build_path", "lane_path", "find_conflict", "centre_s"]
