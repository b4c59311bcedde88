//! `find_path` and `find_paths`: point-to-point queries with any planner and enhancement.

use multigoal_core::cell::Cell;
use multigoal_core::pipeline::batch::find_paths as core_find_paths;
use multigoal_core::problem::{PointQueries, PointQuery};
use multigoal_core::termination::Termination;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::errors::{query_error, run, run_stoppable};
use crate::grid::PyCollisionModel;
use crate::results::path_result;
use crate::settings::tour_settings;

/// The path from `start` to `goal` as a `multigoal.PathResult` (`status` ok, fallback or
/// failed). `settings` is a `Settings` or an options dict.
#[pyfunction]
pub fn find_path<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    start: (i64, i64),
    goal: (i64, i64),
    settings: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let (m, pool) = (model.inner.clone(), model.planners.clone());
    let parsed = tour_settings(py, settings)?;
    let (a, b) = (Cell::new(start.0, start.1), Cell::new(goal.0, goal.1));
    let segment = run(py, move || {
        let stop = Termination::within_seconds(parsed.time_limit);
        Ok(pool.find_path(&PointQuery::new(m, a, b, parsed)?, &stop))
    })?;
    path_result(py, &segment)
}

/// The path of every pair of `pairs` ((n, 4) int64 rows `x0, y0, x1, y1`), planned in parallel
/// without the GIL, as a list of `multigoal.PathResult` in the order of the rows. A pair with
/// an invalid start or goal raises the error `find_path` raises, naming the pair's index.
#[pyfunction]
pub fn find_paths<'py>(
    py: Python<'py>,
    model: &PyCollisionModel,
    pairs: PyReadonlyArray2<'py, i64>,
    settings: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let m = model.inner.clone();
    let parsed = tour_settings(py, settings)?;
    let view = pairs.as_array();
    if view.ncols() != 4 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "pairs must have 4 columns (x0, y0, x1, y1), got {}",
            view.ncols()
        )));
    }
    let cells: Vec<(Cell, Cell)> =
        view.rows().into_iter().map(|r| (Cell::new(r[0], r[1]), Cell::new(r[2], r[3]))).collect();
    let queries = py.detach(move || PointQueries::new(m, cells, parsed)).map_err(|e| query_error(py, &e))?;
    let segments = run_stoppable(py, parsed.time_limit, move |stop| Ok(core_find_paths(&queries, stop)))?;
    let out = PyList::empty(py);
    for s in &segments {
        out.append(path_result(py, s)?)?;
    }
    Ok(out)
}
