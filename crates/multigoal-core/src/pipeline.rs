//! The multi-goal pipeline: validate, order the goals, plan each segment, enhance, assemble.

use std::time::Instant;

use crate::collision::CollisionModel;
use crate::error::{PlanError, Result};
use crate::goals::validate_goals;
use crate::grid::{polyline_length, Cell};
use crate::search::astar::AStar;
use crate::search::SearchStatus;
use crate::solution::{PlanStatus, RobotPlan, Segment, SegmentStatus, Timings, TourPlan};
use crate::tour::nearest::nearest_neighbour;

/// How the visiting order of the goals is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// The order in which the goals were given.
    Given,
    /// Nearest neighbour on straight-line distances, from goal 0.
    Nearest,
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
            _ => Err(unknown("order", name, &["given", "nearest"])),
        }
    }
}

/// Which point-to-point planner connects consecutive goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// A* on the 8-connected grid (optimal on that graph).
    AStar,
}

impl Planner {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "astar" => Ok(Self::AStar),
            _ => Err(unknown("planner", name, &["astar"])),
        }
    }

    /// The user-facing name.
    pub fn name(self) -> &'static str {
        match self {
            Self::AStar => "astar",
        }
    }
}

/// How planned paths are shortened afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Enhance {
    /// Keep the planner's path.
    None,
}

impl Enhance {
    /// Parses a user-facing name.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "none" => Ok(Self::None),
            _ => Err(unknown("enhance", name, &["none"])),
        }
    }
}

fn unknown(name: &'static str, value: &str, choices: &[&str]) -> PlanError {
    PlanError::InvalidParameter { name, message: format!("unknown value {value:?} (choose from {})", choices.join(", ")) }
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
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for TourSettings {
    fn default() -> Self {
        Self { order: Order::Nearest, planner: Planner::AStar, enhance: Enhance::None, seed: 0 }
    }
}

/// Plans a closed tour for one robot that starts at the first goal of the tour, visits every
/// goal once and returns. A segment that cannot be planned is kept with status `failed`; the
/// others stay.
///
/// # Errors
/// Invalid goals (see [`validate_goals`]).
pub fn plan_tour(model: &CollisionModel, goals: &[Cell], settings: &TourSettings) -> Result<TourPlan> {
    let t0 = Instant::now();
    validate_goals(model, goals, 2)?;
    let t_order = Instant::now();
    let order = match settings.order {
        Order::Given => (0..goals.len()).collect(),
        Order::Nearest => nearest_neighbour(goals.len(), |a, b| goals[a].centre().distance(goals[b].centre())),
    };
    let order_ms = ms(t_order);
    let t_paths = Instant::now();
    let mut search = AStar::new(model.grid().cell_count());
    let mut segments = Vec::with_capacity(order.len());
    for (k, &from) in order.iter().enumerate() {
        let to = order[(k + 1) % order.len()];
        segments.push(plan_segment(model, &mut search, settings.planner, goals, from, to));
    }
    let paths_ms = ms(t_paths);
    let length = segments.iter().map(|s| s.length).sum();
    let status = PlanStatus::from_segments(&segments);
    let robot = RobotPlan { id: 0, start: goals[order[0]].centre(), tour: order, segments, length };
    let timings = Timings { order_ms, paths_ms, enhance_ms: 0.0, total_ms: ms(t0) };
    Ok(TourPlan { status, goals: goals.to_vec(), robots: vec![robot], length, timings })
}

fn plan_segment(model: &CollisionModel, search: &mut AStar, planner: Planner, goals: &[Cell], from: usize, to: usize) -> Segment {
    let (a, b) = (goals[from], goals[to]);
    let found = match planner {
        Planner::AStar => search.find_path(model, a, b),
    };
    let mut segment = Segment {
        from: a.centre(),
        to: b.centre(),
        to_goal: Some(to),
        planner: planner.name().to_string(),
        status: SegmentStatus::Ok,
        message: String::new(),
        initial_path: None,
        path: Vec::new(),
        length: 0.0,
    };
    if found.status == SearchStatus::Found {
        segment.path = found.cells.iter().map(|c| c.centre()).collect();
        segment.length = polyline_length(&segment.path);
    } else {
        segment.status = SegmentStatus::Failed;
        segment.message = format!("{} found no path from goal {from} ({}, {}) to goal {to} ({}, {})", planner.name(), a.x, a.y, b.x, b.y);
    }
    segment
}

/// Milliseconds since `t`.
pub fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

