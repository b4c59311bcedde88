//! Goal validation and random goals.

use multigoal_core::problem::goals::{random_goals as core_random_goals, validate_goals as core_validate_goals};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{array_to_cells, cells_to_array};
use crate::errors::run;
use crate::grid::PyCollisionModel;

/// Raises `InvalidGoalError` for the first unusable goal of a `(n, 2)` int64 array.
#[pyfunction]
#[pyo3(signature = (model, goals, min_goals = 2))]
pub fn validate_goals(
    py: Python<'_>,
    model: &PyCollisionModel,
    goals: PyReadonlyArray2<'_, i64>,
    min_goals: usize,
) -> PyResult<()> {
    let m = model.inner.clone();
    let cells = array_to_cells(&goals);
    run(py, move || core_validate_goals(&m, &cells, min_goals))
}

/// `count` distinct, mutually reachable random free goals, seeded.
#[pyfunction]
pub fn random_goals<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    count: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let m = model.inner.clone();
    let cells = run(py, move || core_random_goals(&m, count, seed))?;
    cells_to_array(py, &cells)
}
