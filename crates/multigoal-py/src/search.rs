//! `find_path`: one point-to-point query.

use multigoal_core::goals::validate_point;
use multigoal_core::grid::Cell;
use multigoal_core::pipeline::Planner;
use multigoal_core::search::astar::astar;
use multigoal_core::search::SearchStatus;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::points_to_array;
use crate::errors::run;
use crate::grid::PyCollisionModel;

/// Shortest path from `start` to `goal`; returns a dict with `status` (`ok` or `no_path`),
/// `path` ((k, 2) float64), `length` and `expanded`.
#[pyfunction]
#[pyo3(signature = (model, start, goal, planner = "astar"))]
pub fn find_path<'py>(py: Python<'py>, model: &PyCollisionModel, start: (i64, i64), goal: (i64, i64), planner: &str) -> PyResult<Bound<'py, PyDict>> {
    let m = model.inner.clone();
    let planner = planner.to_string();
    let (a, b) = (Cell::new(start.0, start.1), Cell::new(goal.0, goal.1));
    let found = run(py, move || {
        match Planner::parse(&planner)? {
            Planner::AStar => {}
        }
        validate_point(&m, "start", a)?;
        validate_point(&m, "goal", b)?;
        Ok(astar(&m, a, b))
    })?;
    let out = PyDict::new(py);
    let ok = found.status == SearchStatus::Found;
    out.set_item("status", if ok { "ok" } else { "no_path" })?;
    let points: Vec<_> = found.cells.iter().map(|c| c.centre()).collect();
    out.set_item("path", points_to_array(py, &points)?)?;
    out.set_item("length", if ok { found.length } else { f64::NAN })?;
    out.set_item("expanded", found.expanded)?;
    Ok(out)
}
