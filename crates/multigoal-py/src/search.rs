//! `find_path`: one point-to-point query with any planner and enhancement.

use multigoal_core::cell::Cell;
use multigoal_core::pipeline::tour::find_path as core_find_path;
use multigoal_core::problem::PointQuery;
use multigoal_core::termination::Termination;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::run;
use crate::grid::PyCollisionModel;
use crate::plan_dict::segment_to_dict;
use crate::settings::tour_settings;

/// The path from `start` to `goal` as a segment dict (`status` ok, fallback or failed;
/// `path`, `initial_path`, `length`, `message`, `planner`).
#[pyfunction]
pub fn find_path<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    start: (i64, i64),
    goal: (i64, i64),
    settings: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = model.inner.clone();
    let parsed = tour_settings(py, settings)?;
    let (a, b) = (Cell::new(start.0, start.1), Cell::new(goal.0, goal.1));
    let segment = run(py, move || {
        let stop = Termination::within_seconds(parsed.time_limit);
        Ok(core_find_path(&PointQuery::new(m, a, b, parsed)?, &stop))
    })?;
    segment_to_dict(py, &segment)
}
