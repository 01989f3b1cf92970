"""Array type of the plugin: the rollouts and critics work in float32, the rest in float64."""

from __future__ import annotations

from typing import Any

from numpy.typing import NDArray

#: Any-dtype array (float32 rollouts and scores, float64 elsewhere).
Array = NDArray[Any]
