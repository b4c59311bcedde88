"""Every planning option, as the core defines it (name, choices or range, default, doc line).

The table comes from the core (``multigoal._core.options()``): the API's defaults and the
command line's choices, defaults and help are built from it, so an option is defined in one
place. The ``Literal`` aliases below are the static spelling of the same choices for type
checkers; a test asserts that they equal the core's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from . import _core

__all__ = ["OPTIONS", "Option", "choices", "default", "option", "Order", "Distance", "Planner", "Enhance",
           "Potential", "Fallback", "Mode", "Objective", "FleetMethod", "GoalsFrame", "REASONS"]

Order = Literal["ga", "nearest", "given", "exact", "best"]
Distance = Literal["euclidean", "geodesic"]
Planner = Literal["bnm", "astar", "jps", "theta", "exact"]
Enhance = Literal["pem", "taut", "none"]
Potential = Literal["paper", "euclidean", "literal"]
Fallback = Literal["astar", "jps", "theta", "none"]
Mode = Literal["visit-all", "split", "assigned"]
FleetMethod = Literal["planned", "reactive"]
Objective = Literal["makespan", "sum"]
#: How goals, starts and tasks are given (not an option of the core: the Python layer maps
#: metres to cells, :mod:`multigoal.world`).
GoalsFrame = Literal["cells", "world"]

#: The ``Literal`` alias of each choice option (checked against the core by the tests).
LITERALS: dict[str, Any] = {"order": Order, "distance": Distance, "planner": Planner, "enhance": Enhance,
                            "potential": Potential, "fallback": Fallback, "mode": Mode, "objective": Objective,
                            "fleet_method": FleetMethod}


@dataclass(frozen=True)
class Option:
    """One option of the core's table."""

    #: name in settings and plan files
    name: str
    #: keyword of the Python API (GA options: keys of the ``ga`` dict)
    keyword: str
    #: command-line flag, empty when the CLI has none
    flag: str
    #: ``choice``, ``float``, ``int`` or ``bool``
    kind: str
    #: ``(name, doc)`` of each choice, the default first
    choices: tuple[tuple[str, str], ...]
    #: the default (``None``: unset, the doc says what happens)
    default: Any
    #: one line for docs and ``--help``
    doc: str
    #: ``order``, ``segment``, ``fleet`` or ``run``
    group: str
    minimum: float | None = None
    min_exclusive: bool = False
    maximum: float | None = None

    @property
    def names(self) -> tuple[str, ...]:
        """The choice names, the default first."""
        return tuple(name for name, _ in self.choices)


def _load() -> tuple[Option, ...]:
    return tuple(Option(name=o["name"], keyword=o["keyword"], flag=o["flag"], kind=o["kind"],
                        choices=tuple(tuple(c) for c in o["choices"]), default=o["default"], doc=o["doc"],
                        group=o["group"], minimum=o.get("min"), min_exclusive=o.get("min_exclusive", False),
                        maximum=o.get("max"))
                 for o in _core.options())


#: Every option, in the order of the CLI help.
OPTIONS: tuple[Option, ...] = _load()
_BY_NAME = {o.name: o for o in OPTIONS}

#: Why a segment failed or fell back (the ``reason`` of a segment in a plan).
REASONS: tuple[str, ...] = tuple(_core.REASONS)


def option(name: str) -> Option:
    """The option called ``name`` (as in settings and plan files)."""
    return _BY_NAME[name]


def choices(name: str) -> tuple[str, ...]:
    """The choices of a choice option, the default first."""
    return option(name).names


def default(name: str) -> Any:
    """The default of an option (``None`` when unset)."""
    return option(name).default
