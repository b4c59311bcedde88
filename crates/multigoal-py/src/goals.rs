//! Random goals (goals given by the caller are checked by the problem types of the core).

use multigoal_core::problem::goals::random_goals as core_random_goals;
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::cells_to_array;
use crate::errors::run;
use crate::grid::PyCollisionModel;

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
