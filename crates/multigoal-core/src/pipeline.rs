//! The multi-goal pipeline: validate, order the goals, plan each segment, enhance, assemble.

use std::time::Instant;

use crate::collision::CollisionModel;
use crate::error::{PlanError, Result};
use crate::goals::validate_goals;
use crate::grid::{total, Cell};
use crate::ordering::{distance_matrix, order_matrix, Distance, Order};
use crate::potential::PotentialKind;
use crate::search::exact::ExactSettings;
use crate::segment::SegmentPlanners;
use crate::solution::{PlanStatus, RobotPlan, Timings, TourPlan};
use crate::tour::ga::GaSettings;
use crate::tour::held_karp::DEFAULT_EXACT_LIMIT;
use crate::tour::local_search::LocalSearchSettings;

fn unknown(name: &'static str, value: &str, choices: &[&str]) -> PlanError {
    PlanError::InvalidParameter {
        name,
        message: format!("unknown value {value:?} (choose from {})", choices.join(", ")),
    }
}

/// Which point-to-point planner connects consecutive goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// A* on the 8-connected grid (optimal on that graph).
    AStar,
    /// The paper's Boundary Node Method.
    Bnm,
    /// Theta*: any-angle A* over free cell centres.
    Theta,
    /// The exact Euclidean shortest path at the clearance (tangent visibility graph).
    Exact,
}

impl Planner {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "astar" => Ok(Self::AStar),
            "bnm" => Ok(Self::Bnm),
            "theta" => Ok(Self::Theta),
            "exact" => Ok(Self::Exact),
            _ => Err(unknown("planner", name, &["bnm", "astar", "theta", "exact"])),
        }
    }

    /// The user-facing name.
    pub fn name(self) -> &'static str {
        match self {
            Self::AStar => "astar",
            Self::Bnm => "bnm",
            Self::Theta => "theta",
            Self::Exact => "exact",
        }
    }
}

/// How planned paths are shortened afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Enhance {
    /// Keep the planner's path.
    None,
    /// The paper's Path Enhancement Method (greedy line-of-sight shortcutting).
    Pem,
    /// The shortest path through the corridor of the initial path (string pulling), bending
    /// at obstacle corners at the clearance.
    Taut,
}

impl Enhance {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "none" => Ok(Self::None),
            "pem" => Ok(Self::Pem),
            "taut" => Ok(Self::Taut),
            _ => Err(unknown("enhance", name, &["pem", "none", "taut"])),
        }
    }
}

/// Parses a potential name (`paper`, `literal`, `euclidean`) with the paper weight.
///
/// # Errors
/// [`PlanError::InvalidParameter`] for an unknown name or a weight that is negative or not
/// finite.
pub fn parse_potential(name: &str, weight: f64) -> Result<PotentialKind> {
    if !weight.is_finite() || weight < 0.0 {
        return Err(PlanError::InvalidParameter {
            name: "potential_weight",
            message: format!("{weight} (must be finite and >= 0)"),
        });
    }
    match name {
        "paper" => Ok(PotentialKind::Paper { weight }),
        "literal" => Ok(PotentialKind::Literal),
        "euclidean" => Ok(PotentialKind::Euclidean),
        _ => Err(unknown("potential", name, &["paper", "euclidean", "literal"])),
    }
}

/// Settings of a single-robot tour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TourSettings {
    /// Goal ordering.
    pub order: Order,
    /// Distances the ordering works on.
    pub distance: Distance,
    /// Segment planner.
    pub planner: Planner,
    /// Path enhancement.
    pub enhance: Enhance,
    /// Potential of the BNM.
    pub potential: PotentialKind,
    /// Planner that re-plans a failed segment (`None`: the segment stays failed).
    pub fallback: Option<Planner>,
    /// Genetic algorithm parameters (for [`Order::Ga`]).
    pub ga: GaSettings,
    /// Settings of the exact planner (and of taut enhancement).
    pub exact: ExactSettings,
    /// Largest number of goals `exact` ordering accepts.
    pub exact_order_limit: usize,
    /// Budget of the `best` ordering (its seed is replaced by `seed`).
    pub local_search: LocalSearchSettings,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for TourSettings {
    /// The paper's pipeline: GA ordering, BNM, PEM, A* fallback.
    fn default() -> Self {
        Self {
            order: Order::Ga,
            distance: Distance::Euclidean,
            planner: Planner::Bnm,
            enhance: Enhance::Pem,
            potential: PotentialKind::DEFAULT,
            fallback: Some(Planner::AStar),
            ga: GaSettings::default(),
            exact: ExactSettings::default(),
            exact_order_limit: DEFAULT_EXACT_LIMIT,
            local_search: LocalSearchSettings::default(),
            seed: 0,
        }
    }
}

/// Plans a closed tour for one robot that starts at the first goal of the tour, visits every
/// goal once and returns. A segment that cannot be planned is kept with status `failed`; the
/// others stay.
///
/// # Errors
/// Invalid goals (see [`validate_goals`]) or settings.
pub fn plan_tour(model: &CollisionModel, goals: &[Cell], settings: &TourSettings) -> Result<TourPlan> {
    let t0 = Instant::now();
    settings.ga.validate()?;
    validate_goals(model, goals, 2)?;
    let t_distances = Instant::now();
    let d = distance_matrix(model, goals, settings.distance);
    let distances_ms = ms(t_distances);
    let t_order = Instant::now();
    let order = order_matrix(&d, goals.len(), settings)?;
    let mut timings = Timings { distances_ms, order_ms: ms(t_order), ..Timings::default() };
    let mut planners = SegmentPlanners::new(model);
    let mut segments = Vec::with_capacity(order.len());
    for (k, &from) in order.iter().enumerate() {
        let to = order[(k + 1) % order.len()];
        segments.push(planners.segment(settings, goals, from, to, &mut timings));
    }
    let length = total(segments.iter().map(|s| s.length));
    let status = PlanStatus::from_segments(&segments);
    let robot = RobotPlan { id: 0, start: goals[order[0]].centre(), tour: order, segments, length, trajectory: None };
    timings.total_ms = ms(t0);
    Ok(TourPlan { status, goals: goals.to_vec(), robots: vec![robot], length, timings })
}

/// Milliseconds since `t`.
pub fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
