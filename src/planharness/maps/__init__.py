"""Occupancy grids, their loaders, the exact collision rule and clearance queries."""

from planharness.maps.builtin import builtin_map_names, builtin_map_path
from planharness.maps.clearance import clearance, disc_clearance, distance_field
from planharness.maps.collision import path_free, segments_free
from planharness.maps.grid import OccupancyGrid
from planharness.maps.inflate import inflate
from planharness.maps.loaders import MapLoader, ScenProblem, load_map, read_scen

__all__ = [
    "MapLoader",
    "OccupancyGrid",
    "ScenProblem",
    "builtin_map_names",
    "builtin_map_path",
    "clearance",
    "disc_clearance",
    "distance_field",
    "inflate",
    "load_map",
    "path_free",
    "read_scen",
    "segments_free",
]
