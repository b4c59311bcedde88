//! `find_path`: one point-to-point query with any planner and enhancement.

use multigoal_core::goals::validate_point;
use multigoal_core::grid::Cell;
use multigoal_core::segment::SegmentPlanners;
use multigoal_core::solution::Timings;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::run;
use crate::grid::PyCollisionModel;
use crate::plan::segment_to_dict;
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
    let parsed = tour_settings(settings)?;
    let goals = [Cell::new(start.0, start.1), Cell::new(goal.0, goal.1)];
    let segment = run(py, move || {
        let settings = parsed?;
        validate_point(&m, "start", goals[0])?;
        validate_point(&m, "goal", goals[1])?;
        let mut timings = Timings::default();
        let mut segment = SegmentPlanners::new(&m).segment(&settings, &goals, 0, 1, &mut timings);
        segment.to_goal = None;
        Ok(segment)
    })?;
    segment_to_dict(py, &segment)
}
