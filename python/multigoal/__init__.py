"""multigoal: shortest collision-free multi-goal tours on 2D occupancy grids."""
from .exceptions import *  # noqa: F403
from .grid import DEFAULT_MAX_CELLS, OccupancyGrid

__version__ = "0.1.0"
