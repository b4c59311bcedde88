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

/// Settings parsed once from an options dict and kept: the API converts the options of a call
/// once and passes this object to every later call with the same options.
#[pyclass(name = "Settings", module = "multigoal._core", frozen)]
pub struct PySettings {
    tour: TourSettings,
    fleet: FleetSettings,
}

#[pymethods]
impl PySettings {
    /// The tour and fleet settings of the dict (missing keys take the table's defaults).
    #[new]
    fn new(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let given = pairs(d)?;
        let tour = TourSettings::from_options(&given).map_err(|e| error(py, d, &e))?;
        let fleet = FleetSettings::from_options(&given).map_err(|e| error(py, d, &e))?;
        Ok(Self { tour, fleet })
    }

    /// The goal ordering of a single robot's tour.
    #[getter]
    fn order(&self) -> &'static str {
        self.tour.order.name()
    }

    /// The distance the ordering of a single robot's tour minimises.
    #[getter]
    fn distance(&self) -> &'static str {
        self.tour.distance.name()
    }

    /// The robot radius a fleet of these settings has at `clearance`.
    fn robot_radius(&self, clearance: f64) -> f64 {
        self.fleet.radius_at(clearance)
    }
}

/// Tour settings from a [`PySettings`] or an options dict (missing keys take the defaults of
/// the options table).
pub fn tour_settings(py: Python<'_>, s: &Bound<'_, PyAny>) -> PyResult<TourSettings> {
    if let Ok(parsed) = s.cast::<PySettings>() {
        return Ok(parsed.get().tour);
    }
    let d = s.cast::<PyDict>()?;
    TourSettings::from_options(&pairs(d)?).map_err(|e| error(py, d, &e))
}

/// Fleet settings: the tour settings plus `mode`, `objective`, `open`, `robot_radius`.
pub fn fleet_settings(py: Python<'_>, s: &Bound<'_, PyAny>) -> PyResult<FleetSettings> {
    if let Ok(parsed) = s.cast::<PySettings>() {
        return Ok(parsed.get().fleet);
    }
    let d = s.cast::<PyDict>()?;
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
