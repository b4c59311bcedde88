//! Conversions between core values and Python/numpy values.

use multigoal_core::cell::{Cell, Point};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;

/// Points as a `(k, 2)` float64 array (one array object, owning its data).
pub fn points_to_array<'py>(py: Python<'py>, points: &[Point]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    let array = numpy::ndarray::Array2::from_shape_vec((points.len(), 2), flat)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, array))
}

/// Cells as a `(k, 2)` int64 array.
pub fn cells_to_array<'py>(py: Python<'py>, cells: &[Cell]) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let flat: Vec<i64> = cells.iter().flat_map(|c| [c.x, c.y]).collect();
    PyArray1::from_vec(py, flat).reshape([cells.len(), 2])
}

/// A `(k, 2)` int64 array as cells.
pub fn array_to_cells(array: &PyReadonlyArray2<'_, i64>) -> Vec<Cell> {
    array.as_array().rows().into_iter().map(|r| Cell::new(r[0], r[1])).collect()
}

/// A `(k, 2)` float64 array as points.
pub fn array_to_points(array: &PyReadonlyArray2<'_, f64>) -> Vec<Point> {
    array.as_array().rows().into_iter().map(|r| Point::new(r[0], r[1])).collect()
}
