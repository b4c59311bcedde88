//! Python bindings of multigoal: the native module `multigoal._core`. Thin by design: convert,
//! release the GIL, call the core, convert back. Users import from `multigoal`, not from here.

// PyO3 hands extracted arguments (numpy views) to functions by value.
#![allow(clippy::needless_pass_by_value)]

mod convert;
mod errors;
mod execution;
mod goals;
mod grid;
mod options;
mod plan;
mod plan_dict;
mod results;
mod search;
mod settings;
mod verify;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::install_quiet_panic_hook();
    m.add_class::<grid::PyGrid>()?;
    m.add_class::<grid::PyCollisionModel>()?;
    m.add_class::<settings::PySettings>()?;
    m.add_function(wrap_pyfunction!(search::find_path, m)?)?;
    m.add_function(wrap_pyfunction!(search::find_paths, m)?)?;
    m.add_function(wrap_pyfunction!(goals::random_goals, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_tour, m)?)?;
    m.add_function(wrap_pyfunction!(plan::order_tour, m)?)?;
    m.add_function(wrap_pyfunction!(plan::order_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(verify::check_plan, m)?)?;
    m.add_function(wrap_pyfunction!(verify::check_fleet, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan_fleet, m)?)?;
    m.add_function(wrap_pyfunction!(plan_dict::echo_plan, m)?)?;
    m.add_function(wrap_pyfunction!(options::options, m)?)?;
    m.add_function(wrap_pyfunction!(settings::check_options, m)?)?;
    m.add_function(wrap_pyfunction!(execution::execute, m)?)?;
    m.add_function(wrap_pyfunction!(execution::fleet_dependencies, m)?)?;
    m.add("EPUCK", execution::epuck(m.py())?)?;
    m.add("CONTROLLERS", multigoal_core::execution::Controller::NAMES.to_vec())?;
    m.add("REASONS", multigoal_core::solution::Failure::CODES.to_vec())?;
    m.add("DEFAULT_MAX_CELLS", multigoal_core::map::grid::DEFAULT_MAX_CELLS)?;
    Ok(())
}
