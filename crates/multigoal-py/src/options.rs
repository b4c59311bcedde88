//! The options table of the core, exported as plain data: Python builds its API defaults and
//! the CLI's choices, defaults and help from it.

use multigoal_core::options::{DefaultValue, Kind, OPTIONS};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Every option as a dict: `name`, `keyword`, `flag`, `kind` (`choice`, `float`, `int`,
/// `bool`), `choices` (list of `(name, doc)`), `min`, `min_exclusive`, `max`, `default`
/// (`None` when unset), `doc`, `group`.
#[pyfunction]
pub fn options(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let out = PyList::empty(py);
    for o in OPTIONS {
        let d = PyDict::new(py);
        d.set_item("name", o.name)?;
        d.set_item("keyword", o.keyword)?;
        d.set_item("flag", o.flag)?;
        d.set_item("doc", o.doc)?;
        d.set_item("group", o.group.name())?;
        let choices: Vec<(&str, &str)> = match o.kind {
            Kind::Choice(c) => c.iter().map(|c| (c.name, c.doc)).collect(),
            _ => Vec::new(),
        };
        d.set_item("choices", choices)?;
        match o.kind {
            Kind::Choice(_) => d.set_item("kind", "choice")?,
            Kind::Float { min, min_exclusive, max } => {
                d.set_item("kind", "float")?;
                d.set_item("min", min)?;
                d.set_item("min_exclusive", min_exclusive)?;
                d.set_item("max", max)?;
            }
            Kind::Int { min, max } => {
                d.set_item("kind", "int")?;
                d.set_item("min", min)?;
                d.set_item("min_exclusive", false)?;
                d.set_item("max", max)?;
            }
            Kind::Bool => d.set_item("kind", "bool")?,
        }
        match o.default {
            DefaultValue::Text(t) => d.set_item("default", t)?,
            DefaultValue::Float(f) => d.set_item("default", f)?,
            DefaultValue::Int(i) => d.set_item("default", i)?,
            DefaultValue::Bool(b) => d.set_item("default", b)?,
            DefaultValue::Unset => d.set_item("default", py.None())?,
        }
        out.append(d)?;
    }
    Ok(out)
}
