//! `plan_tour`, `plan_fleet`, `order_tour`, `order_matrix`: problems built (and checked) by the
//! core, run under a time limit and Ctrl-C; plans become plain dicts with numpy paths.

use std::borrow::Cow;

use multigoal_core::options::{Enhance, Order, Planner};
use multigoal_core::order::{order_points, order_symmetric_matrix};
use multigoal_core::pipeline::fleet::plan_fleet_tours;
use multigoal_core::pipeline::tour::plan_tour as core_plan_tour;
use multigoal_core::problem::{FleetProblem, RobotGoals, Starts, TourProblem};
use multigoal_core::settings::TourSettings;
use multigoal_core::termination::Termination;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array_to_cells, array_to_points};
use crate::errors::{run, run_stoppable};
use crate::grid::PyCollisionModel;
use crate::plan_dict::plan_with;
use crate::results::robot;
use crate::settings::{fleet_settings, tour_settings};

/// Most cells of a map whose small tours run on the calling thread.
const QUICK_CELLS: usize = 4096;
/// Most goals of such a tour.
const QUICK_GOALS: usize = 16;
/// Most GA work (individuals x generations x goals) of such a tour.
const QUICK_GA_WORK: usize = 20_000_000;

/// Whether a tour is small enough to plan on the calling thread: a few milliseconds at most,
/// so that Ctrl-C is seen as soon as it returns. Handing work to a pool thread and waiting for
/// it costs several microseconds, more than planning a small tour.
fn quick(settings: &TourSettings, cells: usize, goals: usize) -> bool {
    let ga = &settings.ga;
    let generations = if ga.generations == 0 { 600.max(60 * goals) } else { ga.generations };
    let ga_work = ga.population.saturating_mul(generations).saturating_mul(goals);
    cells <= QUICK_CELLS
        && goals <= QUICK_GOALS
        && settings.planner != Planner::Exact
        && settings.fallback != Some(Planner::Exact)
        && settings.enhance != Enhance::Taut
        && (settings.order != Order::Ga || ga_work <= QUICK_GA_WORK)
}

/// Plans a closed single-robot tour through `goals` ((n, 2) int64) with the settings (a
/// `Settings` or an options dict). Without `plan`, a dict of the plan file's keys whose robots
/// are `multigoal.RobotPlan`s; with `plan` = `(map_info, recorded_settings)`, the
/// `multigoal.Plan` itself (its `goals` the `goals` given).
#[pyfunction]
#[pyo3(signature = (model, goals, settings, plan = None))]
pub fn plan_tour<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    goals: PyReadonlyArray2<'py, i64>,
    settings: &Bound<'py, PyAny>,
    plan: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.inner.clone();
    let cells = array_to_cells(&goals);
    let parsed = tour_settings(py, settings)?;
    // the radius a fleet of this robot would have, recorded in the plan's settings
    let radius = fleet_settings(py, settings)?.radius_at(m.clearance());
    let (order, distance) = (parsed.order.name(), parsed.distance.name());
    let tour = if quick(&parsed, m.grid().cell_count(), cells.len()) {
        run(py, move || {
            core_plan_tour(&TourProblem::new(m, cells, parsed)?, &Termination::within_seconds(parsed.time_limit))
        })?
    } else {
        run_stoppable(py, parsed.time_limit, move |stop| core_plan_tour(&TourProblem::new(m, cells, parsed)?, stop))?
    };
    if let Some((info, recorded)) = plan {
        return crate::results::plan(py, &tour, info, recorded, goals.as_any().clone());
    }
    let out = plan_with(py, &tour, robot)?;
    out.set_item("robot_radius", radius)?;
    out.set_item("order", order)?;
    out.set_item("distance", distance)?;
    Ok(out.into_any())
}

/// A closed tour from point 0 over `points` ((n, 2) float64) on straight-line distances,
/// by the settings' `order` (and GA parameters).
#[pyfunction]
pub fn order_tour(
    py: Python<'_>,
    points: PyReadonlyArray2<'_, f64>,
    settings: &Bound<'_, PyAny>,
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
    settings: &Bound<'_, PyAny>,
) -> PyResult<Vec<usize>> {
    let view = distances.as_array();
    let n = view.nrows();
    // borrowed where numpy's buffer is contiguous: the core copies it inside the time budget
    let d: Cow<'_, [f64]> = view.as_slice().map_or_else(|| Cow::Owned(view.iter().copied().collect()), Cow::Borrowed);
    let parsed = tour_settings(py, settings)?;
    run_stoppable(py, parsed.time_limit, move |stop| {
        parsed.validate()?;
        order_symmetric_matrix(d, n, &parsed, stop)
    })
}

/// Plans a fleet through `goals` from `starts` ((m, 2) int64; empty: `robots` default
/// starts) with the settings dict (its `mode`, `objective`, `open`, `robot_radius` keys too).
/// `assigned` (assigned mode): per robot, the indices of its own goals in `goals`.
#[pyfunction]
#[pyo3(signature = (model, goals, starts, robots, settings, assigned = None))]
pub fn plan_fleet<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    goals: PyReadonlyArray2<'_, i64>,
    starts: PyReadonlyArray2<'_, i64>,
    robots: usize,
    settings: &Bound<'py, PyAny>,
    assigned: Option<Vec<Vec<usize>>>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = model.inner.clone();
    let cells = array_to_cells(&goals);
    let given = array_to_cells(&starts);
    let parsed = fleet_settings(py, settings)?;
    let (order, distance) = (parsed.tour.order.name(), parsed.tour.distance.name());
    let (plan, starts, radius) = run_stoppable(py, parsed.tour.time_limit, move |stop| {
        let problem = if let Some(routes) = assigned {
            // the API builds `routes` from the same lists as `goals` and `starts`
            let robots: Vec<RobotGoals> = given
                .iter()
                .zip(&routes)
                .map(|(&start, own)| RobotGoals {
                    start,
                    goals: own.iter().filter_map(|&g| cells.get(g).copied()).collect(),
                })
                .collect();
            FleetProblem::assigned(m, &robots, parsed)?
        } else {
            let starts = if given.is_empty() { Starts::Random(robots) } else { Starts::Given(given) };
            FleetProblem::new(m, cells, starts, parsed)?
        };
        Ok((plan_fleet_tours(&problem, stop)?, problem.starts().to_vec(), problem.radius()))
    })?;
    let out = plan_with(py, &plan, robot)?;
    out.set_item("starts", crate::convert::cells_to_array(py, &starts)?)?;
    out.set_item("robot_radius", radius)?;
    out.set_item("order", order)?;
    out.set_item("distance", distance)?;
    Ok(out)
}
