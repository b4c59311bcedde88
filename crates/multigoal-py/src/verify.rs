//! `check_plan`: the independent checker, over a plan given as plain dicts.

use multigoal_core::grid::Point;
use multigoal_core::solution::{PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use multigoal_core::verify::check_plan as core_check_plan;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{array_to_cells, array_to_points};
use crate::errors::run;
use crate::grid::PyGrid;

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

fn segment(d: &Bound<'_, PyDict>) -> PyResult<Segment> {
    let status = match item::<String>(d, "status")?.as_str() {
        "ok" => SegmentStatus::Ok,
        "fallback" => SegmentStatus::Fallback,
        _ => SegmentStatus::Failed,
    };
    let path: PyReadonlyArray2<'_, f64> = item(d, "path")?;
    let initial = match d.get_item("initial_path")? {
        Some(v) if !v.is_none() => Some(array_to_points(&v.extract::<PyReadonlyArray2<'_, f64>>()?)),
        _ => None,
    };
    Ok(Segment {
        from: point(d, "from")?,
        to: point(d, "to")?,
        to_goal: item(d, "to_goal")?,
        planner: item(d, "planner")?,
        status,
        message: item::<Option<String>>(d, "message")?.unwrap_or_default(),
        initial_path: initial,
        path: array_to_points(&path),
        length: item(d, "length")?,
        optimal_length: None,
    })
}

fn robot(d: &Bound<'_, PyDict>) -> PyResult<RobotPlan> {
    let list: Bound<'_, PyList> = item(d, "segments")?;
    let segments = list.iter().map(|s| segment(s.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    Ok(RobotPlan { id: item(d, "id")?, start: point(d, "start")?, tour: item(d, "tour")?, segments, length: item(d, "length")? })
}

/// Checks a plan (dict with `goals` (n, 2) int64, `robots`, `length`) against the grid at the
/// clearance. Returns `{"valid": bool, "problems": [dict], "pieces_checked": int}`.
#[pyfunction]
pub fn check_plan<'py>(py: Python<'py>, grid: &PyGrid, clearance: f64, plan: &Bound<'py, PyDict>, visit_all: bool) -> PyResult<Bound<'py, PyDict>> {
    let goals: PyReadonlyArray2<'_, i64> = item(plan, "goals")?;
    let robots: Bound<'_, PyList> = item(plan, "robots")?;
    let robots = robots.iter().map(|r| robot(r.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    let tour = TourPlan { status: PlanStatus::Ok, goals: array_to_cells(&goals), robots, length: item(plan, "length")?, timings: Timings::default() };
    let g = grid.inner.clone();
    let report = run(py, move || Ok(core_check_plan(&g, clearance, &tour, visit_all)))?;
    let out = PyDict::new(py);
    out.set_item("valid", report.is_valid())?;
    out.set_item("pieces_checked", report.pieces_checked)?;
    let problems = PyList::empty(py);
    for p in &report.problems {
        let d = PyDict::new(py);
        d.set_item("robot", p.robot)?;
        d.set_item("segment", p.segment)?;
        d.set_item("kind", p.kind)?;
        d.set_item("message", &p.message)?;
        problems.append(d)?;
    }
    out.set_item("problems", problems)?;
    Ok(out)
}
