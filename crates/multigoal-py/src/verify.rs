//! `check_plan`: the independent checker, over a plan given as plain dicts.

use multigoal_core::cell::Point;
use multigoal_core::solution::{PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use multigoal_core::verify::fleet::{check_fleet as core_check_fleet, FleetTrajectory, TimedPoint};
use multigoal_core::verify::plan::check_plan as core_check_plan;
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
        "failed" => SegmentStatus::Failed,
        // a status the core does not know is an error of the caller, never read as "failed"
        other => {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "unknown segment status {other:?} (ok, fallback, failed)"
            )));
        }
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
        optimal_length: item::<Option<f64>>(d, "optimal_length").unwrap_or(None),
        failure: None,
    })
}

fn robot(d: &Bound<'_, PyDict>) -> PyResult<RobotPlan> {
    let list: Bound<'_, PyList> = item(d, "segments")?;
    let segments = list.iter().map(|s| segment(s.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    Ok(RobotPlan {
        id: item(d, "id")?,
        start: point(d, "start")?,
        tour: item(d, "tour")?,
        segments,
        length: item(d, "length")?,
        trajectory: None,
    })
}

/// Checks a plan (dict with `goals` (n, 2) int64, `robots`, `length`) against the grid at the
/// clearance. Returns `{"valid": bool, "problems": [dict], "pieces_checked": int}`.
#[pyfunction]
#[pyo3(signature = (grid, clearance, plan, visit_all, closed = true))]
pub fn check_plan<'py>(
    py: Python<'py>,
    grid: &PyGrid,
    clearance: f64,
    plan: &Bound<'py, PyDict>,
    visit_all: bool,
    closed: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let goals: PyReadonlyArray2<'_, i64> = item(plan, "goals")?;
    let robots: Bound<'_, PyList> = item(plan, "robots")?;
    let robots = robots.iter().map(|r| robot(r.cast::<PyDict>()?)).collect::<PyResult<Vec<_>>>()?;
    let tour = TourPlan {
        stopped: None,
        status: PlanStatus::Ok,
        goals: array_to_cells(&goals),
        robots,
        length: item(plan, "length")?,
        timings: Timings::default(),
    };
    let g = grid.inner.clone();
    let report = run(py, move || Ok(core_check_plan(&g, clearance, &tour, visit_all, closed)))?;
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

/// Checks timed trajectories (list of (k, 3) float64 arrays of t, x, y, one per robot) for
/// continuous-time separation `2 radius`, obstacle clearance, speed and goal visits (a list of
/// (robot, x, y)). Returns `{"valid", "problems": [dict], "conflicts": [dict], "pairs_checked"}`.
#[pyfunction]
#[pyo3(signature = (grid, clearance, radius, trajectories, visits, v_max = 1.0))]
pub fn check_fleet<'py>(
    py: Python<'py>,
    grid: &PyGrid,
    clearance: f64,
    radius: f64,
    trajectories: Vec<PyReadonlyArray2<'py, f64>>,
    visits: Vec<(usize, f64, f64)>,
    v_max: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let trajs: Vec<FleetTrajectory> = trajectories
        .iter()
        .enumerate()
        .map(|(robot, a)| FleetTrajectory {
            robot,
            points: a.as_array().rows().into_iter().map(|r| TimedPoint::new(r[0], r[1], r[2])).collect(),
        })
        .collect();
    let visits: Vec<(usize, Point)> = visits.into_iter().map(|(r, x, y)| (r, Point::new(x, y))).collect();
    let g = grid.inner.clone();
    let report = run(py, move || Ok(core_check_fleet(&g, clearance, radius, v_max, &trajs, &visits)))?;
    let out = PyDict::new(py);
    out.set_item("valid", report.is_valid())?;
    out.set_item("pairs_checked", report.pairs_checked)?;
    let problems = PyList::empty(py);
    for p in &report.problems {
        let d = PyDict::new(py);
        d.set_item("robot", p.robot)?;
        d.set_item("segment", py.None())?;
        d.set_item("kind", p.kind)?;
        d.set_item("message", &p.message)?;
        problems.append(d)?;
    }
    out.set_item("problems", problems)?;
    let conflicts = PyList::empty(py);
    for c in &report.conflicts {
        let d = PyDict::new(py);
        d.set_item("a", c.a)?;
        d.set_item("b", c.b)?;
        d.set_item("t", c.t)?;
        d.set_item("distance", c.distance)?;
        d.set_item("at_a", (c.at_a.x, c.at_a.y))?;
        d.set_item("at_b", (c.at_b.x, c.at_b.y))?;
        conflicts.append(d)?;
    }
    out.set_item("conflicts", conflicts)?;
    Ok(out)
}
