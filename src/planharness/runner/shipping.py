"""Jobs on the wire with their maps sent once: a batch of job arguments is pickled with every
:class:`~planharness.maps.grid.OccupancyGrid` replaced by its digest, and the grids travel
apart, only to a process that does not hold them yet.

A suite's runs share a handful of maps, so without this each run would carry its map again: a
1024 x 1024 map is a megabyte per run over the pipe or the network. With it a worker process
receives each map once (:class:`~planharness.runner.isolation.Slot` remembers what its process
holds) and a dask worker once per cluster (``client.scatter``). The standard library's
``persistent_id`` hook does the replacing, so no job type has to know about it.
"""

from __future__ import annotations

import io
import pickle
from collections.abc import Mapping
from typing import Any

from planharness.maps.grid import OccupancyGrid


class _Pickler(pickle.Pickler):
    def __init__(self, file: io.BytesIO, grids: dict[str, OccupancyGrid]) -> None:
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self.grids = grids
        self.keys: dict[int, str] = {}  # id -> digest: a digest hashes the map, once per batch

    def persistent_id(self, obj: Any) -> str | None:
        if type(obj) is not OccupancyGrid:
            return None
        key = self.keys.get(id(obj))
        if key is None:
            key = self.keys[id(obj)] = obj.digest()
            self.grids.setdefault(key, obj)
        return key


class _Unpickler(pickle.Unpickler):
    def __init__(self, file: io.BytesIO, grids: Mapping[str, OccupancyGrid]) -> None:
        super().__init__(file)
        self.grids = grids

    def persistent_load(self, pid: Any) -> OccupancyGrid:
        try:
            return self.grids[str(pid)]
        except KeyError:
            raise pickle.UnpicklingError(f"map {pid} was not sent to this process") from None


def pack(obj: Any) -> tuple[bytes, dict[str, OccupancyGrid]]:
    """``obj`` pickled without its maps, and the maps it refers to by digest."""
    buf = io.BytesIO()
    grids: dict[str, OccupancyGrid] = {}
    _Pickler(buf, grids).dump(obj)
    return buf.getvalue(), grids


def unpack(data: bytes, grids: Mapping[str, OccupancyGrid]) -> Any:
    """The object :func:`pack` gave ``data`` for, its maps taken from ``grids``."""
    return _Unpickler(io.BytesIO(data), grids).load()
