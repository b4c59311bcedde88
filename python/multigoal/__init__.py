"""multigoal: shortest collision-free multi-goal tours on 2D occupancy grids.

Coordinates everywhere: cell ``(x, y)`` is column ``x``, row ``y``, 0-based, row 0 on top;
distances in cells. See docs/concepts/coordinates.md for the collision model.
"""

from . import data, options
from .api import (DISTANCES, ENHANCERS, FALLBACKS, GA_DEFAULTS, MODES, OBJECTIVES, ORDERS, PLANNERS, POTENTIALS,
                  PathResult, find_path, find_paths, order_goals, plan, random_goals, solve_tsp)
from .check import CheckProblem, CheckReport, check, check_fleet
from .compare import CompareRow, compare
from .exceptions import (ExecutionError, GoalFormatError, GoalLimitError, InternalError, InvalidGoalError,
                         InvalidParameterError, InvalidPointError, LimitExceededError, MapFileNotFoundError,
                         MapFormatError, MapLimitError, MapSizeError, MultigoalError, NonFiniteCoordinateError,
                         PlanFormatError, PlanLimitError)
from .grid import DEFAULT_MAX_CELLS, OccupancyGrid
from .plan import MapInfo, Plan, PlanStatus, RobotPlan, Segment, SegmentStatus, Stop

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_MAX_CELLS", "DISTANCES", "ENHANCERS", "FALLBACKS", "GA_DEFAULTS", "MODES", "OBJECTIVES", "ORDERS",
    "PLANNERS", "POTENTIALS",
    "CheckProblem", "CheckReport", "CompareRow", "ExecutionError", "GoalFormatError", "GoalLimitError", "InternalError",
    "InvalidGoalError", "InvalidParameterError", "InvalidPointError", "LimitExceededError", "MapFileNotFoundError",
    "MapFormatError", "MapLimitError", "MapSizeError", "MapInfo", "MultigoalError", "NonFiniteCoordinateError",
    "OccupancyGrid", "PathResult", "Plan", "PlanFormatError", "PlanLimitError", "PlanStatus", "RobotPlan", "Segment",
    "SegmentStatus", "Stop",
    "check", "check_fleet", "compare", "data", "find_path", "find_paths", "options", "order_goals", "plan",
    "random_goals", "solve_tsp",
]
