//! `Grid` and `CollisionModel`: the map and the clearance model, mirrored from the core.

use std::sync::Arc;

use multigoal_core::cell::Point;
use multigoal_core::map::collision::CollisionModel;
use multigoal_core::map::components::{components, NOT_FREE};
use multigoal_core::map::grid::{OccupancyGrid, DEFAULT_MAX_CELLS};
use multigoal_core::pipeline::tour::PlannerPool;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::run;

/// A static occupancy grid (row-major, `True` = blocked).
#[pyclass(name = "Grid", module = "multigoal._core", frozen)]
pub struct PyGrid {
    pub inner: Arc<OccupancyGrid>,
}

#[pymethods]
impl PyGrid {
    #[new]
    #[pyo3(signature = (blocked, max_cells = DEFAULT_MAX_CELLS))]
    fn new(py: Python<'_>, blocked: PyReadonlyArray2<'_, bool>, max_cells: usize) -> PyResult<Self> {
        let view = blocked.as_array();
        let (height, width) = view.dim();
        let cells: Vec<bool> = view.iter().copied().collect();
        let grid = run(py, move || OccupancyGrid::new(width, height, cells, max_cells))?;
        Ok(Self { inner: Arc::new(grid) })
    }

    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }

    #[getter]
    fn height(&self) -> usize {
        self.inner.height()
    }

    #[getter]
    fn blocked_count(&self) -> usize {
        self.inner.blocked_count()
    }
}

/// A grid with a clearance: free cells and free unit moves precomputed.
#[pyclass(name = "CollisionModel", module = "multigoal._core", frozen)]
pub struct PyCollisionModel {
    pub inner: Arc<CollisionModel>,
    /// Search state kept between point queries over this model (`find_path`).
    pub planners: Arc<PlannerPool>,
}

#[pymethods]
impl PyCollisionModel {
    #[new]
    fn new(py: Python<'_>, grid: &PyGrid, clearance: f64) -> PyResult<Self> {
        let g = grid.inner.clone();
        let model = Arc::new(run(py, move || CollisionModel::new(g, clearance))?);
        Ok(Self { planners: Arc::new(PlannerPool::new(model.clone())), inner: model })
    }

    #[getter]
    fn clearance(&self) -> f64 {
        self.inner.clearance()
    }

    /// Whether the straight segment a-b keeps the clearance (exact geometry).
    fn segment_free(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        self.inner.is_free_segment(Point::new(a.0, a.1), Point::new(b.0, b.1))
    }

    /// Whether the point keeps the clearance.
    fn point_free(&self, p: (f64, f64)) -> bool {
        self.inner.is_free_point(Point::new(p.0, p.1))
    }

    /// `(height, width)` bool array: cell centres that are free points.
    fn free_cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<bool>>> {
        let g = self.inner.grid();
        let flags: Vec<bool> = (0..g.cell_count()).map(|i| self.inner.is_free_cell(g.cell(i))).collect();
        PyArray1::from_vec(py, flags).reshape([g.height(), g.width()])
    }

    /// Component label per cell (`-1` where not free) and the size of each component.
    fn components<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyArray2<i64>>, Vec<usize>)> {
        let model = self.inner.clone();
        let (labels, sizes) = run(py, move || {
            let (labels, sizes) = components(&model);
            Ok((
                labels.iter().map(|&l| if l == NOT_FREE { -1 } else { i64::from(l) }).collect::<Vec<i64>>(),
                sizes.clone(),
            ))
        })?;
        let g = self.inner.grid();
        Ok((PyArray1::from_vec(py, labels).reshape([g.height(), g.width()])?, sizes))
    }
}
