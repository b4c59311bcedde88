//! `check_plan`, `check_fleet`: the independent checkers.

use multigoal_core::cell::Point;
use multigoal_core::verify::fleet::{check_fleet as core_check_fleet, FleetTrajectory, TimedPoint};
use multigoal_core::verify::plan::check_plan as core_check_plan;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::run;
use crate::grid::PyGrid;
use crate::plan_dict::plan_from_dict;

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
    let tour = plan_from_dict(plan)?;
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
