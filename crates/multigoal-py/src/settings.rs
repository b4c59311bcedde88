//! Options from a Python dict (keys as in the options table, `multigoal_core::options`): each
//! value is converted to a core value and checked by the core, which owns every range.

use multigoal_core::options::Value;
use multigoal_core::settings::{FleetSettings, TourSettings};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use crate::errors::to_pyerr;

/// A Python value as a core option value; `None` for Python's `None` (the default applies).
fn value(v: &Bound<'_, PyAny>) -> Option<Value> {
    if v.is_none() {
        return None;
    }
    if v.is_instance_of::<PyBool>() || v.get_type().name().is_ok_and(|n| n == "bool" || n == "bool_") {
        return Some(Value::Bool(v.is_truthy().unwrap_or(false)));
    }
    if v.is_instance_of::<PyString>() {
        return Some(Value::Text(v.extract::<String>().unwrap_or_default()));
    }
    if v.is_instance_of::<PyInt>() || v.hasattr("__index__").unwrap_or(false) && !v.is_instance_of::<PyFloat>() {
        return Some(match v.extract::<i128>() {
            Ok(i) => Value::Int(i),
            Err(_) => Value::Float(if v.gt(0).unwrap_or(false) { f64::INFINITY } else { f64::NEG_INFINITY }),
        });
    }
    match v.extract::<f64>() {
        Ok(f) => Some(Value::Float(f)),
        Err(_) => Some(Value::Text(format!("<{}>", v.get_type().name().map(|n| n.to_string()).unwrap_or_default()))),
    }
}

fn pairs(d: &Bound<'_, PyDict>) -> PyResult<Vec<(String, Value)>> {
    let mut out = Vec::with_capacity(d.len());
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        if let Some(v) = value(&v) {
            out.push((key, v));
        }
    }
    Ok(out)
}

/// The core error as the Python exception, with the offending value attached as `value`.
fn error(py: Python<'_>, d: &Bound<'_, PyDict>, err: &multigoal_core::PlanError) -> PyErr {
    let e = to_pyerr(py, err);
    if let multigoal_core::PlanError::InvalidParameter { name, .. } = err {
        if let Ok(Some(v)) = d.get_item(*name) {
            let _ = e.value(py).setattr("value", v);
        }
    }
    e
}

/// Tour settings from the dict; missing keys take the defaults of the options table.
pub fn tour_settings(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<TourSettings> {
    TourSettings::from_options(&pairs(d)?).map_err(|e| error(py, d, &e))
}

/// Fleet settings: the tour settings plus `mode`, `objective`, `open`, `robot_radius`.
pub fn fleet_settings(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<FleetSettings> {
    FleetSettings::from_options(&pairs(d)?).map_err(|e| error(py, d, &e))
}

/// Checks every option of the dict against the core's table and returns them with their values
/// normalised (`int`, `float`, `str`, `bool`); `None` values are dropped (the default applies).
#[pyfunction]
pub fn check_options<'py>(py: Python<'py>, d: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, v) in pairs(d)? {
        let Some(spec) = multigoal_core::options::option(&name) else {
            let err = multigoal_core::PlanError::InvalidParameter {
                name: "options",
                message: format!("unknown option {:?}", name.chars().take(40).collect::<String>()),
            };
            return Err(to_pyerr(py, &err));
        };
        match spec.check(&v).map_err(|e| error(py, d, &e))? {
            Value::Text(t) => out.set_item(&name, t)?,
            Value::Float(f) => out.set_item(&name, f)?,
            Value::Int(i) => out.set_item(&name, i)?,
            Value::Bool(b) => out.set_item(&name, b)?,
        }
    }
    Ok(out)
}
