//! The one converter of plans between the core and Python, both ways: a `TourPlan` becomes a
//! dict with the plan file's keys (paths as numpy arrays) and such a dict (from the core, or a
//! `Plan` read from a file) becomes a `TourPlan` again. Statuses are the core's enums, parsed
//! strictly; `_core.echo_plan` runs both directions so that a test sees any drift.

use multigoal_core::cell::Point;
use multigoal_core::solution::{Failure, PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use multigoal_core::termination::Stop;
use numpy::{PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{array_to_cells, array_to_points, points_to_array};

/// A plan as a dict with the plan file's keys (numpy paths).
pub fn plan_to_dict<'py>(py: Python<'py>, plan: &TourPlan) -> PyResult<Bound<'py, PyDict>> {
    let out = plan_with(py, plan, |py, r| Ok(robot_to_dict(py, r)?.into_any()))?;
    out.set_item("goals", crate::convert::cells_to_array(py, &plan.goals)?)?;
    Ok(out)
}

/// The plan's keys with each robot as `robot` makes it (a dict, or the API's `RobotPlan`), without
/// `goals` (the caller's own array).
pub fn plan_with<'py>(
    py: Python<'py>,
    plan: &TourPlan,
    robot: impl Fn(Python<'py>, &RobotPlan) -> PyResult<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item(intern!(py, "status"), plan.status.name())?;
    out.set_item(intern!(py, "stopped"), plan.stopped.map(Stop::name))?;
    out.set_item(intern!(py, "unvisited_goals"), plan.unvisited.clone())?;
    out.set_item(intern!(py, "handed_over"), plan.handed_over.clone())?;
    out.set_item(intern!(py, "length"), plan.length)?;
    let robots = PyList::empty(py);
    for r in &plan.robots {
        robots.append(robot(py, r)?)?;
    }
    out.set_item(intern!(py, "robots"), robots)?;
    let t = PyDict::new(py);
    t.set_item(intern!(py, "distances"), plan.timings.distances_ms)?;
    t.set_item(intern!(py, "order"), plan.timings.order_ms)?;
    t.set_item(intern!(py, "paths"), plan.timings.paths_ms)?;
    t.set_item(intern!(py, "enhance"), plan.timings.enhance_ms)?;
    t.set_item(intern!(py, "total"), plan.timings.total_ms)?;
    out.set_item(intern!(py, "timings_ms"), t)?;
    Ok(out)
}

pub fn robot_to_dict<'py>(py: Python<'py>, robot: &RobotPlan) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("id", robot.id)?;
    out.set_item("start", (robot.start.x, robot.start.y))?;
    out.set_item("tour", robot.tour.clone())?;
    out.set_item("length", robot.length)?;
    out.set_item("reordered", robot.reordered)?;
    let segments = PyList::empty(py);
    for s in &robot.segments {
        segments.append(segment_to_dict(py, s)?)?;
    }
    out.set_item("segments", segments)?;
    match &robot.trajectory {
        Some(t) => {
            let flat: Vec<f64> = t.iter().flat_map(|(time, p)| [*time, p.x, p.y]).collect();
            out.set_item("trajectory", numpy::PyArray1::from_vec(py, flat).reshape([t.len(), 3])?)?;
        }
        None => out.set_item("trajectory", py.None())?,
    }
    Ok(out)
}

/// A segment as a dict with numpy paths.
pub fn segment_to_dict<'py>(py: Python<'py>, s: &Segment) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("from", (s.from.x, s.from.y))?;
    out.set_item("to", (s.to.x, s.to.y))?;
    out.set_item("to_goal", s.to_goal)?;
    out.set_item("planner", &s.planner)?;
    out.set_item("status", s.status.name())?;
    out.set_item("message", &s.message)?;
    out.set_item("reason", s.failure.as_ref().map(Failure::code))?;
    match &s.initial_path {
        Some(p) => out.set_item("initial_path", points_to_array(py, p)?)?,
        None => out.set_item("initial_path", py.None())?,
    }
    out.set_item("path", points_to_array(py, &s.path)?)?;
    out.set_item("length", s.length)?;
    out.set_item("optimal_length", s.optimal_length)?;
    Ok(out)
}

fn item<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) => v.extract::<T>().map_err(Into::into),
        None => Err(pyo3::exceptions::PyKeyError::new_err(key.to_string())),
    }
}

fn point(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Point> {
    let (x, y): (f64, f64) = item(d, key)?;
    Ok(Point::new(x, y))
}

fn segment_from_dict(d: &Bound<'_, PyDict>) -> PyResult<Segment> {
    let name: String = item(d, "status")?;
    // a status the core does not know is an error of the caller, never read as "failed"
    let status = SegmentStatus::parse(&name)
        .ok_or_else(|| PyValueError::new_err(format!("unknown segment status {name:?} (ok, fallback, failed)")))?;
    let message = item::<Option<String>>(d, "message")?.unwrap_or_default();
    let failure = match d.get_item("reason")? {
        Some(v) => match v.extract::<Option<String>>()? {
            Some(code) => Some(Failure::reported(&code, &message).ok_or_else(|| {
                PyValueError::new_err(format!("unknown reason {code:?} ({})", Failure::CODES.join(", ")))
            })?),
            None => None,
        },
        None => None,
    };
    let path: PyReadonlyArray2<'_, f64> = item(d, "path")?;
    let initial = match d.get_item("initial_path")? {
        Some(v) if !v.is_none() => Some(array_to_points(&v.extract::<PyReadonlyArray2<'_, f64>>()?)),
        _ => None,
    };
    let optimal_length = match d.get_item("optimal_length")? {
        Some(v) => v.extract::<Option<f64>>()?,
        None => None,
    };
    Ok(Segment {
        from: point(d, "from")?,
        to: point(d, "to")?,
        to_goal: item(d, "to_goal")?,
        planner: item(d, "planner")?,
        status,
        message,
        failure,
        initial_path: initial,
        path: array_to_points(&path),
        length: item(d, "length")?,
        optimal_length,
    })
}

fn robot_from_dict(d: &Bound<'_, PyDict>) -> PyResult<RobotPlan> {
    let list: Bound<'_, PyList> = item(d, "segments")?;
    let segments = list.iter().map(|s| segment_from_dict(s.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    Ok(RobotPlan {
        id: item(d, "id")?,
        start: point(d, "start")?,
        tour: item(d, "tour")?,
        segments,
        length: item(d, "length")?,
        trajectory: trajectory_from_dict(d)?,
        reordered: match d.get_item("reordered")? {
            Some(v) if !v.is_none() => v.extract()?,
            _ => false,
        },
    })
}

fn trajectory_from_dict(d: &Bound<'_, PyDict>) -> PyResult<Option<Vec<(f64, Point)>>> {
    match d.get_item("trajectory")? {
        Some(v) if !v.is_none() => {
            let a: PyReadonlyArray2<'_, f64> = v.extract()?;
            Ok(Some(a.as_array().rows().into_iter().map(|r| (r[0], Point::new(r[1], r[2]))).collect()))
        }
        _ => Ok(None),
    }
}

/// A plan from a dict with the plan file's keys (`goals` (n, 2) int64, `robots`, `length`;
/// `status` and `stopped` when present). A segment's reason comes back as
/// [`Failure::Reported`] with its code and message.
///
/// # Errors
/// `KeyError` for a missing key, `ValueError` for an unknown status, stop or reason.
pub fn plan_from_dict(plan: &Bound<'_, PyDict>) -> PyResult<TourPlan> {
    let goals: PyReadonlyArray2<'_, i64> = item(plan, "goals")?;
    let robots: Bound<'_, PyList> = item(plan, "robots")?;
    let robots = robots.iter().map(|r| robot_from_dict(r.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    let status = match plan.get_item("status")? {
        Some(v) => {
            let name: String = v.extract()?;
            PlanStatus::parse(&name)
                .ok_or_else(|| PyValueError::new_err(format!("unknown plan status {name:?} (ok, partial, failed)")))?
        }
        None => PlanStatus::from_segments(robots.iter().flat_map(|r| &r.segments)),
    };
    let stopped = match plan.get_item("stopped")? {
        Some(v) if !v.is_none() => {
            let name: String = v.extract()?;
            Some(
                [Stop::TimeLimit, Stop::Cancelled]
                    .into_iter()
                    .find(|s| s.name() == name)
                    .ok_or_else(|| PyValueError::new_err(format!("unknown stop {name:?} (time_limit, cancelled)")))?,
            )
        }
        _ => None,
    };
    Ok(TourPlan {
        status,
        goals: array_to_cells(&goals),
        robots,
        length: item(plan, "length")?,
        timings: Timings::default(),
        stopped,
        unvisited: optional_list(plan, "unvisited_goals")?,
        handed_over: optional_list(plan, "handed_over")?,
    })
}

/// A list of indices that a plan may leave out (empty then).
fn optional_list(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vec<usize>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => v.extract(),
        _ => Ok(Vec::new()),
    }
}

/// Converts a plan dict to the core's plan and back: both converters in one call, so that a
/// test can see a field one of them drops.
#[pyfunction]
pub fn echo_plan<'py>(py: Python<'py>, plan: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    plan_to_dict(py, &plan_from_dict(plan)?)
}
