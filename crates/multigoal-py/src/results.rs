//! Results built as the API's own objects (`PathResult`, `Segment`, `RobotPlan`), field by
//! field, without a dict in between and without running their Python `__init__`: the values
//! are the ones the readers of the dicts of `plan_dict` give (a test compares the two).

use multigoal_core::solution::{Failure, PlanStatus, RobotPlan, Segment, SegmentStatus, TourPlan};
use multigoal_core::termination::Stop;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString, PyType};
use pyo3::{intern, Py};

use crate::convert::points_to_array;

/// The classes and enum members the results are made of, looked up once.
struct Classes {
    new: Py<PyAny>,
    set: Py<PyAny>,
    path_result: Py<PyType>,
    segment: Py<PyType>,
    robot: Py<PyType>,
    plan: Py<PyType>,
    /// `SegmentStatus` members: ok, fallback, failed.
    statuses: [Py<PyAny>; 3],
    /// `PlanStatus` members: ok, partial, failed.
    plan_statuses: [Py<PyAny>; 3],
    /// `Stop` members: time_limit, cancelled.
    stops: [Py<PyAny>; 2],
    /// Per class, a dict of its fields (all `None`): each instance's dict starts as a copy,
    /// sized for all of them at once.
    fields: [Py<PyDict>; 4],
}

const PATH_RESULT: usize = 0;
const SEGMENT: usize = 1;
const ROBOT: usize = 2;
const PLAN: usize = 3;

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES.get_or_try_init(py, || {
        let object = py.import("builtins")?.getattr("object")?;
        let plan = py.import("multigoal.plan")?;
        let status = plan.getattr("SegmentStatus")?;
        let member = |name: &str| status.getattr(name).map(Bound::unbind);
        let plan_status = plan.getattr("PlanStatus")?;
        let plan_member = |name: &str| plan_status.getattr(name).map(Bound::unbind);
        let stop = plan.getattr("Stop")?;
        let stop_member = |name: &str| stop.getattr(name).map(Bound::unbind);
        let dataclasses = py.import("dataclasses")?;
        let path_result = py.import("multigoal.api")?.getattr("PathResult")?;
        let fields_of = |class: &Bound<'_, PyAny>| -> PyResult<Py<PyDict>> {
            let d = PyDict::new(py);
            for f in dataclasses.call_method1("fields", (class,))?.try_iter()? {
                d.set_item(f?.getattr("name")?, py.None())?;
            }
            Ok(d.unbind())
        };
        let fields = [
            fields_of(&path_result)?,
            fields_of(&plan.getattr("Segment")?)?,
            fields_of(&plan.getattr("RobotPlan")?)?,
            fields_of(&plan.getattr("Plan")?)?,
        ];
        Ok::<_, PyErr>(Classes {
            fields,
            new: object.getattr("__new__")?.unbind(),
            set: object.getattr("__setattr__")?.unbind(),
            path_result: path_result.cast_into()?.unbind(),
            segment: plan.getattr("Segment")?.cast_into()?.unbind(),
            robot: plan.getattr("RobotPlan")?.cast_into()?.unbind(),
            plan: plan.getattr("Plan")?.cast_into()?.unbind(),
            statuses: [member("OK")?, member("FALLBACK")?, member("FAILED")?],
            plan_statuses: [plan_member("OK")?, plan_member("PARTIAL")?, plan_member("FAILED")?],
            stops: [stop_member("TIME_LIMIT")?, stop_member("CANCELLED")?],
        })
    })
}

impl Classes {
    /// An instance of `class` whose attributes are `fields` (its `__init__` is not run;
    /// `object.__setattr__` also fills frozen dataclasses).
    fn instance<'py>(
        &self,
        py: Python<'py>,
        class: &Py<PyType>,
        fields: Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let object = self.new.bind(py).call1((class.bind(py),))?;
        self.set.bind(py).call1((&object, intern!(py, "__dict__"), fields))?;
        Ok(object)
    }

    /// The planner's name (one string object per name, not one per segment).
    fn planner<'py>(py: Python<'py>, name: &str) -> Bound<'py, PyString> {
        match name {
            "astar" => intern!(py, "astar").clone(),
            "bnm" => intern!(py, "bnm").clone(),
            "theta" => intern!(py, "theta").clone(),
            "exact" => intern!(py, "exact").clone(),
            other => PyString::new(py, other),
        }
    }

    fn message<'py>(py: Python<'py>, text: &str) -> Bound<'py, PyString> {
        if text.is_empty() {
            intern!(py, "").clone()
        } else {
            PyString::new(py, text)
        }
    }

    /// A fresh dict of the fields of class `k` (`PATH_RESULT`, ...), each `None`.
    fn fields<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyDict>> {
        self.fields[k].bind(py).copy()
    }

    fn status(&self, py: Python<'_>, status: SegmentStatus) -> Py<PyAny> {
        let k = match status {
            SegmentStatus::Ok => 0,
            SegmentStatus::Fallback => 1,
            SegmentStatus::Failed => 2,
        };
        self.statuses[k].clone_ref(py)
    }
}

/// A `(k, 2)` float64 array of the points (an empty path is `(0, 2)`).
fn path_array<'py>(py: Python<'py>, points: &[multigoal_core::cell::Point]) -> PyResult<Bound<'py, PyAny>> {
    Ok(points_to_array(py, points)?.into_any())
}

fn initial<'py>(py: Python<'py>, s: &Segment) -> PyResult<Bound<'py, PyAny>> {
    match &s.initial_path {
        Some(p) => path_array(py, p),
        None => Ok(py.None().into_bound(py)),
    }
}

/// A point query's segment as `multigoal.PathResult` (its `length` is NaN when it failed).
pub fn path_result<'py>(py: Python<'py>, s: &Segment) -> PyResult<Bound<'py, PyAny>> {
    let c = classes(py)?;
    let d = c.fields(py, PATH_RESULT)?;
    d.set_item(intern!(py, "status"), c.status(py, s.status))?;
    d.set_item(intern!(py, "path"), path_array(py, &s.path)?)?;
    let failed = s.status == SegmentStatus::Failed;
    d.set_item(intern!(py, "length"), if failed { f64::NAN } else { s.length })?;
    d.set_item(intern!(py, "planner"), Classes::planner(py, &s.planner))?;
    d.set_item(intern!(py, "message"), Classes::message(py, &s.message))?;
    d.set_item(intern!(py, "initial_path"), initial(py, s)?)?;
    d.set_item(intern!(py, "optimal_length"), s.optimal_length)?;
    d.set_item(intern!(py, "reason"), s.failure.as_ref().map(Failure::code))?;
    c.instance(py, &c.path_result, d)
}

/// A tour's segment as `multigoal.Segment`.
fn segment<'py>(py: Python<'py>, c: &Classes, s: &Segment) -> PyResult<Bound<'py, PyAny>> {
    let d = c.fields(py, SEGMENT)?;
    d.set_item(intern!(py, "from_"), (s.from.x, s.from.y))?;
    d.set_item(intern!(py, "to"), (s.to.x, s.to.y))?;
    d.set_item(intern!(py, "to_goal"), s.to_goal)?;
    d.set_item(intern!(py, "planner"), Classes::planner(py, &s.planner))?;
    d.set_item(intern!(py, "status"), c.status(py, s.status))?;
    d.set_item(intern!(py, "path"), path_array(py, &s.path)?)?;
    d.set_item(intern!(py, "length"), s.length)?;
    d.set_item(intern!(py, "message"), Classes::message(py, &s.message))?;
    d.set_item(intern!(py, "initial_path"), initial(py, s)?)?;
    d.set_item(intern!(py, "optimal_length"), s.optimal_length)?;
    d.set_item(intern!(py, "reason"), s.failure.as_ref().map(Failure::code))?;
    c.instance(py, &c.segment, d)
}

/// A robot's plan as `multigoal.RobotPlan`, its segments as `multigoal.Segment`.
pub fn robot<'py>(py: Python<'py>, r: &RobotPlan) -> PyResult<Bound<'py, PyAny>> {
    let c = classes(py)?;
    let segments = PyList::empty(py);
    for s in &r.segments {
        segments.append(segment(py, c, s)?)?;
    }
    let d = c.fields(py, ROBOT)?;
    d.set_item(intern!(py, "id"), r.id)?;
    d.set_item(intern!(py, "start"), (r.start.x, r.start.y))?;
    d.set_item(intern!(py, "tour"), r.tour.clone())?;
    d.set_item(intern!(py, "length"), r.length)?;
    d.set_item(intern!(py, "segments"), segments)?;
    match &r.trajectory {
        Some(t) => {
            let flat: Vec<f64> = t.iter().flat_map(|(time, p)| [*time, p.x, p.y]).collect();
            d.set_item(intern!(py, "trajectory"), numpy::PyArray1::from_vec(py, flat).reshape([t.len(), 3])?)?;
        }
        None => d.set_item(intern!(py, "trajectory"), py.None())?,
    }
    d.set_item(intern!(py, "reordered"), r.reordered)?;
    d.set_item(intern!(py, "headings"), py.None())?;
    d.set_item(intern!(py, "dependencies"), py.None())?;
    c.instance(py, &c.robot, d)
}

/// A single robot's tour as `multigoal.Plan`, with the caller's `map` (`MapInfo`), `settings`
/// (the recorded settings dict) and `goals` (the array the tour was planned through).
pub fn plan<'py>(
    py: Python<'py>,
    tour: &TourPlan,
    map: Bound<'py, PyAny>,
    settings: Bound<'py, PyAny>,
    goals: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let c = classes(py)?;
    let robots = PyList::empty(py);
    for r in &tour.robots {
        robots.append(robot(py, r)?)?;
    }
    let d = c.fields(py, PLAN)?;
    d.set_item(intern!(py, "map"), map)?;
    d.set_item(intern!(py, "settings"), settings)?;
    d.set_item(intern!(py, "goals"), goals)?;
    let status = match tour.status {
        PlanStatus::Ok => 0,
        PlanStatus::Partial => 1,
        PlanStatus::Failed => 2,
    };
    d.set_item(intern!(py, "status"), c.plan_statuses[status].bind(py))?;
    d.set_item(intern!(py, "length"), tour.length)?;
    d.set_item(intern!(py, "robots"), robots)?;
    let t = PyDict::new(py);
    t.set_item(intern!(py, "distances"), tour.timings.distances_ms)?;
    t.set_item(intern!(py, "order"), tour.timings.order_ms)?;
    t.set_item(intern!(py, "paths"), tour.timings.paths_ms)?;
    t.set_item(intern!(py, "enhance"), tour.timings.enhance_ms)?;
    t.set_item(intern!(py, "total"), tour.timings.total_ms)?;
    d.set_item(intern!(py, "timings_ms"), t)?;
    let stopped = tour.stopped.map(|s| match s {
        Stop::TimeLimit => c.stops[0].bind(py),
        Stop::Cancelled => c.stops[1].bind(py),
    });
    d.set_item(intern!(py, "stopped"), stopped)?;
    d.set_item(intern!(py, "unvisited_goals"), tour.unvisited.clone())?;
    d.set_item(intern!(py, "handed_over"), tour.handed_over.clone())?;
    d.set_item(intern!(py, "execution"), py.None())?;
    c.instance(py, &c.plan, d)
}
