//! The multi-goal pipeline: validate, order the goals, plan each segment, enhance, assemble.

use std::time::Instant;

use crate::bnm::{Bnm, BnmStatus};
use crate::collision::CollisionModel;
use crate::error::{PlanError, Result};
use crate::goals::validate_goals;
use crate::grid::{polyline_length, Cell, Point};
use crate::pem::enhance;
use crate::potential::PotentialKind;
use crate::search::astar::AStar;
use crate::search::SearchStatus;
use crate::solution::{PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use crate::tour::ga::{ga_tour, GaSettings};
use crate::tour::nearest::nearest_neighbour;

fn unknown(name: &'static str, value: &str, choices: &[&str]) -> PlanError {
    PlanError::InvalidParameter { name, message: format!("unknown value {value:?} (choose from {})", choices.join(", ")) }
}

/// How the visiting order of the goals is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// The order in which the goals were given.
    Given,
    /// Nearest neighbour on straight-line distances, from goal 0.
    Nearest,
    /// The paper's genetic algorithm on straight-line distances.
    Ga,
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
            _ => Err(unknown("order", name, &["ga", "nearest", "given"])),
        }
    }
}

/// Which point-to-point planner connects consecutive goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// A* on the 8-connected grid (optimal on that graph).
    AStar,
    /// The paper's Boundary Node Method.
    Bnm,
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
            _ => Err(unknown("planner", name, &["bnm", "astar"])),
        }
    }

    /// The user-facing name.
    pub fn name(self) -> &'static str {
        match self {
            Self::AStar => "astar",
            Self::Bnm => "bnm",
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
            _ => Err(unknown("enhance", name, &["pem", "none"])),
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
        return Err(PlanError::InvalidParameter { name: "potential_weight", message: format!("{weight} (must be finite and >= 0)") });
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
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for TourSettings {
    /// The paper's pipeline: GA ordering, BNM, PEM, A* fallback.
    fn default() -> Self {
        Self {
            order: Order::Ga,
            planner: Planner::Bnm,
            enhance: Enhance::Pem,
            potential: PotentialKind::DEFAULT,
            fallback: Some(Planner::AStar),
            ga: GaSettings::default(),
            seed: 0,
        }
    }
}

/// The order of the goals under the settings (a closed tour from goal 0).
///
/// # Errors
/// Invalid GA settings.
pub fn order_goals(goals: &[Cell], settings: &TourSettings) -> Result<Vec<usize>> {
    let points: Vec<Point> = goals.iter().map(|g| g.centre()).collect();
    order_points(&points, settings)
}

/// The order of arbitrary points on straight-line distances (a closed tour from point 0).
///
/// # Errors
/// Invalid GA settings.
pub fn order_points(points: &[Point], settings: &TourSettings) -> Result<Vec<usize>> {
    let dist = |a: usize, b: usize| points[a].distance(points[b]);
    Ok(match settings.order {
        Order::Given => (0..points.len()).collect(),
        Order::Nearest => nearest_neighbour(points.len(), dist),
        Order::Ga => ga_tour(points.len(), &dist, &settings.ga, settings.seed)?,
    })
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
    let t_order = Instant::now();
    let order = order_goals(goals, settings)?;
    let mut timings = Timings { order_ms: ms(t_order), ..Timings::default() };
    let mut planners = SegmentPlanners::new(model);
    let mut segments = Vec::with_capacity(order.len());
    for (k, &from) in order.iter().enumerate() {
        let to = order[(k + 1) % order.len()];
        segments.push(planners.segment(settings, goals, from, to, &mut timings));
    }
    let length = segments.iter().map(|s| s.length).sum();
    let status = PlanStatus::from_segments(&segments);
    let robot = RobotPlan { id: 0, start: goals[order[0]].centre(), tour: order, segments, length };
    timings.total_ms = ms(t0);
    Ok(TourPlan { status, goals: goals.to_vec(), robots: vec![robot], length, timings })
}

/// The planners of one tour, with their reusable search state.
pub struct SegmentPlanners<'m> {
    model: &'m CollisionModel,
    astar: Option<AStar>,
    bnm: Option<Bnm>,
}

/// A raw path from one planner run: the cells, or why there is none.
type Raw = std::result::Result<Vec<Cell>, String>;

impl<'m> SegmentPlanners<'m> {
    /// Planners over `model`; their state is allocated on first use.
    pub fn new(model: &'m CollisionModel) -> Self {
        Self { model, astar: None, bnm: None }
    }

    /// Runs one planner from `a` to `b`.
    ///
    /// # Errors
    /// Why the planner found no path (a status for the segment, not a failure of the call).
    pub fn run(&mut self, planner: Planner, potential: PotentialKind, a: Cell, b: Cell) -> Raw {
        let cells = self.model.grid().cell_count();
        match planner {
            Planner::AStar => {
                let found = self.astar.get_or_insert_with(|| AStar::new(cells)).find_path(self.model, a, b);
                if found.status == SearchStatus::Found { Ok(found.cells) } else { Err("astar found no path".to_string()) }
            }
            Planner::Bnm => {
                let found = self.bnm.get_or_insert_with(|| Bnm::new(cells)).find_path(self.model, a, b, potential);
                match found.status {
                    BnmStatus::Reached => Ok(found.cells),
                    BnmStatus::Failed(why) => Err(format!("bnm failed: {why}")),
                }
            }
        }
    }

    /// Plans and enhances the segment from goal `from` to goal `to`.
    pub fn segment(&mut self, settings: &TourSettings, goals: &[Cell], from: usize, to: usize, timings: &mut Timings) -> Segment {
        let (a, b) = (goals[from], goals[to]);
        let t = Instant::now();
        let mut planner = settings.planner;
        let mut status = SegmentStatus::Ok;
        let mut message = String::new();
        let mut raw = self.run(planner, settings.potential, a, b);
        if let (Err(why), Some(fallback)) = (&raw, settings.fallback.filter(|&f| f != planner)) {
            message = format!("{why}; re-planned by {}", fallback.name());
            planner = fallback;
            status = SegmentStatus::Fallback;
            raw = self.run(fallback, settings.potential, a, b);
        }
        timings.paths_ms += ms(t);
        let mut segment = Segment {
            from: a.centre(),
            to: b.centre(),
            to_goal: Some(to),
            planner: planner.name().to_string(),
            status,
            message,
            initial_path: None,
            path: Vec::new(),
            length: 0.0,
        };
        match raw {
            Ok(cells) => {
                let t = Instant::now();
                let initial: Vec<Point> = cells.iter().map(|c| c.centre()).collect();
                segment.path = match settings.enhance {
                    Enhance::Pem => enhance(self.model, &initial),
                    Enhance::None => initial.clone(),
                };
                if settings.enhance != Enhance::None || planner == Planner::Bnm {
                    segment.initial_path = Some(initial);
                }
                segment.length = polyline_length(&segment.path);
                timings.enhance_ms += ms(t);
            }
            Err(why) => {
                segment.status = SegmentStatus::Failed;
                segment.message = format!("{}{why} (from goal {from} at ({}, {}) to goal {to} at ({}, {}))",
                    if segment.message.is_empty() { String::new() } else { format!("{}; ", segment.message) }, a.x, a.y, b.x, b.y);
            }
        }
        segment
    }
}

/// Milliseconds since `t`.
pub fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
