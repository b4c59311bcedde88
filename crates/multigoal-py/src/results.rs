//! Results built as the API's own objects (`PathResult`, `Segment`, `RobotPlan`), field by
//! field, without a dict in between and without running their Python `__init__`: the values
//! are the ones the readers of the dicts of `plan_dict` give (a test compares the two).

use multigoal_core::solution::{Failure, RobotPlan, Segment, SegmentStatus};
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
    /// `SegmentStatus` members: ok, fallback, failed.
    statuses: [Py<PyAny>; 3],
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES.get_or_try_init(py, || {
        let object = py.import("builtins")?.getattr("object")?;
        let plan = py.import("multigoal.plan")?;
        let status = plan.getattr("SegmentStatus")?;
        let member = |name: &str| status.getattr(name).map(Bound::unbind);
        Ok::<_, PyErr>(Classes {
            new: object.getattr("__new__")?.unbind(),
            set: object.getattr("__setattr__")?.unbind(),
            path_result: py.import("multigoal.api")?.getattr("PathResult")?.cast_into()?.unbind(),
            segment: plan.getattr("Segment")?.cast_into()?.unbind(),
            robot: plan.getattr("RobotPlan")?.cast_into()?.unbind(),
            statuses: [member("OK")?, member("FALLBACK")?, member("FAILED")?],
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
    let d = PyDict::new(py);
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
    let d = PyDict::new(py);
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
    let d = PyDict::new(py);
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
