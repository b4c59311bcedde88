//! Goal ordering in the pipeline: which distances, which method.

use crate::collision::CollisionModel;
use crate::error::{PlanError, Result};
use crate::grid::{Cell, Point};
use crate::pipeline::TourSettings;
use crate::search::geodesic::geodesic_matrix;
use crate::tour::ga::ga_tour;
use crate::tour::held_karp::held_karp;
use crate::tour::local_search::{improve_tour, LocalSearchSettings};
use crate::tour::nearest::nearest_neighbour;

fn unknown(name: &'static str, value: &str, choices: &[&str]) -> PlanError {
    PlanError::InvalidParameter {
        name,
        message: format!("unknown value {value:?} (choose from {})", choices.join(", ")),
    }
}

/// How the visiting order of the goals is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// The order in which the goals were given.
    Given,
    /// Nearest neighbour from goal 0.
    Nearest,
    /// The paper's genetic algorithm.
    Ga,
    /// Held-Karp: optimal, for small goal sets.
    Exact,
    /// Greedy construction, 2-opt, Or-opt and kicks: the strongest heuristic.
    Best,
}

impl Order {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "given" => Ok(Self::Given),
            "nearest" => Ok(Self::Nearest),
            "ga" => Ok(Self::Ga),
            "exact" => Ok(Self::Exact),
            "best" => Ok(Self::Best),
            _ => Err(unknown("order", name, &["ga", "nearest", "given", "exact", "best"])),
        }
    }
}

/// Which distances between goals the ordering minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distance {
    /// Straight lines, obstacles ignored (the paper).
    Euclidean,
    /// Shortest 8-connected path lengths at the clearance.
    Geodesic,
}

impl Distance {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "euclidean" => Ok(Self::Euclidean),
            "geodesic" => Ok(Self::Geodesic),
            _ => Err(unknown("distance", name, &["euclidean", "geodesic"])),
        }
    }
}

/// Row-major n x n straight-line distances between points.
pub fn euclidean_matrix(points: &[Point]) -> Vec<f64> {
    let n = points.len();
    (0..n * n).map(|k| points[k / n].distance(points[k % n])).collect()
}

/// The distance matrix of the goals under `distance`.
pub fn distance_matrix(model: &CollisionModel, goals: &[Cell], distance: Distance) -> Vec<f64> {
    match distance {
        Distance::Euclidean => euclidean_matrix(&goals.iter().map(|g| g.centre()).collect::<Vec<_>>()),
        Distance::Geodesic => geodesic_matrix(model, goals),
    }
}

/// The closed tour from goal 0 over a row-major n x n distance matrix.
///
/// # Errors
/// Invalid settings, or more goals than `exact` accepts.
pub fn order_matrix(d: &[f64], n: usize, settings: &TourSettings) -> Result<Vec<usize>> {
    let dist = |a: usize, b: usize| d[a * n + b];
    match settings.order {
        Order::Given => Ok((0..n).collect()),
        Order::Nearest => Ok(nearest_neighbour(n, dist)),
        Order::Ga => ga_tour(n, &dist, &settings.ga, settings.seed),
        Order::Exact => held_karp(d, n, settings.exact_order_limit),
        Order::Best => {
            let ls = LocalSearchSettings { seed: settings.seed, ..settings.local_search };
            improve_tour(d, n, &ls)
        }
    }
}

/// The closed tour from point 0 over arbitrary points on straight-line distances.
///
/// # Errors
/// As [`order_matrix`].
pub fn order_points(points: &[Point], settings: &TourSettings) -> Result<Vec<usize>> {
    crate::goals::check_goal_count(points.len())?;
    order_matrix(&euclidean_matrix(points), points.len(), settings)
}
