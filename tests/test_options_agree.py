"""One source of truth for options: the core's table, the Python API's type hints and defaults,
and the exported choice tuples agree (the CLI's agreement is tested with the CLI)."""

from __future__ import annotations

import inspect
import typing

import pytest

import multigoal
from multigoal import _core, options
from multigoal.options import LITERALS, OPTIONS


def test_the_table_is_the_cores() -> None:
    assert [o.name for o in OPTIONS] == [o["name"] for o in _core.options()]
    for o in OPTIONS:
        assert o.doc and o.group in ("order", "segment", "fleet", "run")
        if o.kind == "choice" and o.default is not None:  # unset: a rule the doc states
            assert o.default == o.names[0], o.name


@pytest.mark.parametrize("name", sorted(LITERALS))
def test_literal_hints_list_the_cores_choices(name: str) -> None:
    assert typing.get_args(LITERALS[name]) == options.choices(name)


@pytest.mark.parametrize("function", [multigoal.plan, multigoal.order_goals])
def test_api_defaults_are_the_tables(function) -> None:
    params = inspect.signature(function).parameters
    checked = 0
    for o in OPTIONS:
        # an unset default is a rule of the core (the doc says which); the API passes None then
        rule = o.default is None and function is not multigoal.plan
        if o.keyword in params and not o.name.startswith("ga_") and not rule:
            assert params[o.keyword].default == o.default, (function.__name__, o.keyword)
            checked += 1
    assert checked >= 3


def test_plan_takes_every_option_of_the_table() -> None:
    params = inspect.signature(multigoal.plan).parameters
    missing = [o.keyword for o in OPTIONS if not o.name.startswith("ga_") and o.keyword not in params]
    assert not missing, f"options of the core the API does not take: {missing}"
    assert set(multigoal.GA_DEFAULTS) == {o.keyword for o in OPTIONS if o.name.startswith("ga_")}


def test_exported_tuples_are_the_tables() -> None:
    for exported, name in [(multigoal.ORDERS, "order"), (multigoal.PLANNERS, "planner"),
                           (multigoal.ENHANCERS, "enhance"), (multigoal.FALLBACKS, "fallback")]:
        assert exported == options.choices(name)


def test_the_core_refuses_what_the_table_refuses() -> None:
    grid = multigoal.OccupancyGrid.from_array([[0] * 6] * 6)
    for keyword, value in [("order", "fastest"), ("seed", -1), ("exact_limit", 26), ("clearance", True),
                           ("time_limit", 0.0), ("robot_radius", 0.0)]:
        with pytest.raises(multigoal.InvalidParameterError) as exc:
            multigoal.plan(grid, [(1, 1), (4, 4)], **{keyword: value})
        assert exc.value.name == keyword and exc.value.value == value
