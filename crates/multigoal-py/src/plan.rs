//! `plan_tour`, `plan_fleet`, `order_tour`, `order_matrix`: problems built (and checked) by the
//! core, run under a time limit and Ctrl-C; plans become plain dicts with numpy paths.

use multigoal_core::order::{order_matrix as core_order_matrix, order_points};
use multigoal_core::pipeline::fleet::plan_fleet_tours;
use multigoal_core::pipeline::tour::plan_tour as core_plan_tour;
use multigoal_core::problem::{FleetProblem, Starts, TourProblem};
use multigoal_core::solution::{RobotPlan, Segment, TourPlan};
use numpy::{PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{array_to_cells, array_to_points, points_to_array};
use crate::errors::run_stoppable;
use crate::grid::PyCollisionModel;
use crate::settings::{fleet_settings, tour_settings};

/// Plans a closed single-robot tour through `goals` ((n, 2) int64) with the settings dict.
#[pyfunction]
pub fn plan_tour<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    goals: PyReadonlyArray2<'_, i64>,
    settings: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = model.inner.clone();
    let cells = array_to_cells(&goals);
    let parsed = tour_settings(py, settings)?;
    let plan =
        run_stoppable(py, parsed.time_limit, move |stop| core_plan_tour(&TourProblem::new(m, cells, parsed)?, stop))?;
    plan_to_dict(py, &plan)
}

/// A closed tour from point 0 over `points` ((n, 2) float64) on straight-line distances,
/// by the settings' `order` (and GA parameters).
#[pyfunction]
pub fn order_tour(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    settings: &Bound<'_, PyDict>,
) -> PyResult<Vec<usize>> {
    let pts = array_to_points(&points);
    let parsed = tour_settings(py, settings)?;
    run_stoppable(py, parsed.time_limit, move |stop| {
        parsed.validate()?;
        order_points(&pts, &parsed, stop)
    })
}

/// A closed tour from node 0 over a symmetric (n, n) float64 distance matrix.
#[pyfunction]
pub fn order_matrix(
    py: Python<'_>,
    distances: PyReadonlyArray2<'_, f64>,
    settings: &Bound<'_, PyDict>,
) -> PyResult<Vec<usize>> {
    let view = distances.as_array();
    let n = view.nrows();
    let d: Vec<f64> = view.iter().copied().collect();
    let parsed = tour_settings(py, settings)?;
    run_stoppable(py, parsed.time_limit, move |stop| {
        parsed.validate()?;
        core_order_matrix(&d, n, &parsed, stop)
    })
}

/// Plans a fleet through `goals` from `starts` ((m, 2) int64; empty: `robots` default
/// starts) with the settings dict (its `mode`, `objective`, `open`, `robot_radius` keys too).
#[pyfunction]
pub fn plan_fleet<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    goals: PyReadonlyArray2<'_, i64>,
    starts: PyReadonlyArray2<'_, i64>,
    robots: usize,
    settings: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = model.inner.clone();
    let cells = array_to_cells(&goals);
    let given = array_to_cells(&starts);
    let parsed = fleet_settings(py, settings)?;
    let (plan, starts, radius) = run_stoppable(py, parsed.tour.time_limit, move |stop| {
        let starts = if given.is_empty() { Starts::Random(robots) } else { Starts::Given(given) };
        let problem = FleetProblem::new(m, cells, starts, parsed)?;
        Ok((plan_fleet_tours(&problem, stop)?, problem.starts().to_vec(), problem.radius()))
    })?;
    let out = plan_to_dict(py, &plan)?;
    out.set_item("starts", crate::convert::cells_to_array(py, &starts)?)?;
    out.set_item("robot_radius", radius)?;
    Ok(out)
}

fn plan_to_dict<'py>(py: Python<'py>, plan: &TourPlan) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("status", plan.status.name())?;
    out.set_item("stopped", plan.stopped.map(multigoal_core::termination::Stop::name))?;
    out.set_item("length", plan.length)?;
    let robots = PyList::empty(py);
    for r in &plan.robots {
        robots.append(robot_to_dict(py, r)?)?;
    }
    out.set_item("robots", robots)?;
    let t = PyDict::new(py);
    t.set_item("distances", plan.timings.distances_ms)?;
    t.set_item("order", plan.timings.order_ms)?;
    t.set_item("paths", plan.timings.paths_ms)?;
    t.set_item("enhance", plan.timings.enhance_ms)?;
    t.set_item("total", plan.timings.total_ms)?;
    out.set_item("timings_ms", t)?;
    Ok(out)
}

fn robot_to_dict<'py>(py: Python<'py>, robot: &RobotPlan) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("id", robot.id)?;
    out.set_item("start", (robot.start.x, robot.start.y))?;
    out.set_item("tour", robot.tour.clone())?;
    out.set_item("length", robot.length)?;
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
    out.set_item("reason", s.failure.as_ref().map(multigoal_core::solution::Failure::code))?;
    match &s.initial_path {
        Some(p) => out.set_item("initial_path", points_to_array(py, p)?)?,
        None => out.set_item("initial_path", py.None())?,
    }
    out.set_item("path", points_to_array(py, &s.path)?)?;
    out.set_item("length", s.length)?;
    out.set_item("optimal_length", s.optimal_length)?;
    Ok(out)
}
