//! Planner settings from a Python dict (keys as in the plan file's `settings`).

use multigoal_core::ordering::{Distance, Order};
use multigoal_core::pipeline::{parse_potential, Enhance, Planner, TourSettings};
use multigoal_core::search::exact::ExactSettings;
use multigoal_core::tour::ga::GaSettings;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn get<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str, default: T) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => v.extract::<T>().map_err(Into::into),
        _ => Ok(default),
    }
}

/// Reads the settings; missing keys take the paper's defaults. Errors of unknown names come
/// back as core errors so that they map onto `InvalidParameterError` like every other.
pub fn tour_settings(d: &Bound<'_, PyDict>) -> PyResult<multigoal_core::Result<TourSettings>> {
    let base = TourSettings::default();
    let ga = GaSettings {
        population: get(d, "ga_population", base.ga.population)?,
        generations: get(d, "ga_generations", base.ga.generations)?,
        stall: get(d, "ga_stall", base.ga.stall)?,
        tournament: get(d, "ga_tournament", base.ga.tournament)?,
        elitism: get(d, "ga_elitism", base.ga.elitism)?,
        crossover_rate: get(d, "ga_crossover", base.ga.crossover_rate)?,
        mutation_rate: get(d, "ga_mutation", base.ga.mutation_rate)?,
    };
    let order = get(d, "order", "ga".to_string())?;
    let distance = get(d, "distance", "euclidean".to_string())?;
    let exact_order_limit = get(d, "exact_limit", base.exact_order_limit)?;
    let local_search = multigoal_core::tour::local_search::LocalSearchSettings {
        time_limit_ms: get(d, "best_time_limit_ms", base.local_search.time_limit_ms)?,
        ..base.local_search
    };
    let planner = get(d, "planner", "bnm".to_string())?;
    let enhance = get(d, "enhance", "pem".to_string())?;
    let potential = get(d, "potential", "paper".to_string())?;
    let weight = get(d, "potential_weight", 0.5)?;
    let fallback = get(d, "fallback", "astar".to_string())?;
    let seed = get(d, "seed", 0u64)?;
    let exact = ExactSettings { time_limit_ms: get(d, "exact_time_limit_ms", base.exact.time_limit_ms)?, ..base.exact };
    Ok((|| {
        Ok(TourSettings {
            order: Order::parse(&order)?,
            distance: Distance::parse(&distance)?,
            exact_order_limit,
            local_search,
            planner: Planner::parse(&planner)?,
            enhance: Enhance::parse(&enhance)?,
            potential: parse_potential(&potential, weight)?,
            fallback: if fallback == "none" { None } else { Some(Planner::parse(&fallback)?) },
            ga,
            exact,
            seed,
        })
    })())
}

/// Fleet settings: the tour settings plus `mode`, `objective`, `open`, `robot_radius`.
pub fn fleet_settings(d: &Bound<'_, PyDict>) -> PyResult<multigoal_core::Result<multigoal_core::fleet::FleetSettings>> {
    use multigoal_core::fleet::{prioritized::FleetBudget, FleetMode, FleetSettings};
    use multigoal_core::tour::allocate::Objective;
    let tour = tour_settings(d)?;
    let mode = get(d, "mode", "visit-all".to_string())?;
    let objective = get(d, "objective", "makespan".to_string())?;
    let open = get(d, "open", false)?;
    let radius: f64 = get(d, "robot_radius", 0.5)?;
    Ok((|| {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(multigoal_core::PlanError::InvalidParameter {
                name: "robot_radius",
                message: format!("{radius:?} (must be a positive number of cells)"),
            });
        }
        Ok(FleetSettings {
            mode: FleetMode::parse(&mode)?,
            objective: Objective::parse(&objective)?,
            open,
            radius,
            tour: tour?,
            budget: FleetBudget::default(),
        })
    })())
}
