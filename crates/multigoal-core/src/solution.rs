//! What a planner returns: plans, robots, segments and their statuses.

use crate::cell::{Cell, Point};
use crate::options::Planner;
use crate::termination::Stop;

/// Outcome of one segment (one goal to the next).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentStatus {
    /// Planned by the requested planner.
    Ok,
    /// The requested planner failed and a complete fallback planner found the path.
    Fallback,
    /// No path was found; the segment has no path and the plan is partial.
    Failed,
}

impl SegmentStatus {
    /// Every status.
    pub const ALL: [Self; 3] = [Self::Ok, Self::Fallback, Self::Failed];

    /// The status called `name` in plan files, if any.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The name used in plan files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Fallback => "fallback",
            Self::Failed => "failed",
        }
    }
}

/// Outcome of a whole plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanStatus {
    /// Every segment has a path.
    Ok,
    /// Some segments failed; the others are kept.
    Partial,
    /// No segment has a path.
    Failed,
}

impl PlanStatus {
    /// Every status.
    pub const ALL: [Self; 3] = [Self::Ok, Self::Partial, Self::Failed];

    /// The status called `name` in plan files, if any.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The name used in plan files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Partial => "partial",
            Self::Failed => "failed",
        }
    }

    /// The status of a plan from its segment statuses.
    pub fn from_segments<'a>(segments: impl IntoIterator<Item = &'a Segment>) -> Self {
        let (mut ok, mut failed) = (0usize, 0usize);
        for s in segments {
            if s.status == SegmentStatus::Failed {
                failed += 1;
            } else {
                ok += 1;
            }
        }
        match (ok, failed) {
            (_, 0) => Self::Ok,
            (0, _) => Self::Failed,
            _ => Self::Partial,
        }
    }
}

/// Why a segment has no path, or why its planner was replaced by the fallback.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The planner searched all it could reach: the goal is not reachable from the start.
    NoPath {
        /// The planner that searched.
        planner: Planner,
    },
    /// The Boundary Node Method stopped without reaching the goal.
    BnmStuck {
        /// What stopped it.
        why: String,
    },
    /// A planner's own time limit (`exact_time_limit_ms`) was hit.
    PlannerTimeLimit {
        /// The planner.
        planner: Planner,
        /// Its limit in milliseconds.
        limit_ms: f64,
    },
    /// The run's time limit or a cancel stopped the run before this part was planned.
    Stopped(Stop),
    /// A failure read back from a plan (a file, or Python): its reason code and message.
    Reported {
        /// One of [`Failure::CODES`].
        code: &'static str,
        /// The segment's message.
        message: String,
    },
    /// A fleet robot found no conflict-free path within its search budget.
    FleetBlocked {
        /// The robot.
        robot: usize,
        /// Where and why.
        message: String,
    },
}

impl Failure {
    /// The machine-readable reason used in plan files.
    pub fn code(&self) -> &'static str {
        match self {
            Self::NoPath { .. } => "no_path",
            Self::BnmStuck { .. } => "bnm_stuck",
            Self::PlannerTimeLimit { .. } => "planner_time_limit",
            Self::Stopped(stop) => stop.name(),
            Self::FleetBlocked { .. } => "fleet_blocked",
            Self::Reported { code, .. } => code,
        }
    }

    /// The failure a plan reports by `code` and `message` (`None` for an unknown code).
    pub fn reported(code: &str, message: &str) -> Option<Self> {
        let code = Self::CODES.iter().find(|&&c| c == code)?;
        Some(Self::Reported { code, message: message.to_string() })
    }

    /// Every reason code, for schemas and docs.
    pub const CODES: &'static [&'static str] =
        &["no_path", "bnm_stuck", "planner_time_limit", "time_limit", "cancelled", "fleet_blocked"];
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoPath { planner } => write!(f, "{} found no path", planner.name()),
            Self::BnmStuck { why } => write!(f, "bnm failed: {why}"),
            Self::PlannerTimeLimit { planner, limit_ms } => {
                write!(f, "{} hit its time limit of {limit_ms} ms", planner.name())
            }
            Self::Stopped(Stop::TimeLimit) => write!(f, "not planned: the run's time limit was reached"),
            Self::Stopped(Stop::Cancelled) => write!(f, "not planned: the run was cancelled"),
            Self::FleetBlocked { message, .. } | Self::Reported { message, .. } => write!(f, "{message}"),
        }
    }
}

/// The path of one robot from one point to the next goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Where the segment starts.
    pub from: Point,
    /// Where it ends.
    pub to: Point,
    /// Index of the goal reached at its end, if it ends at a goal.
    pub to_goal: Option<usize>,
    /// Name of the planner that produced `path`.
    pub planner: String,
    /// Outcome.
    pub status: SegmentStatus,
    /// Why the segment is not `ok` (empty when it is).
    pub message: String,
    /// The typed reason: why it failed, or (status `fallback`) why the planner was replaced.
    pub failure: Option<Failure>,
    /// The path before enhancement, when there is one.
    pub initial_path: Option<Vec<Point>>,
    /// The final path, `from` to `to` (empty if failed).
    pub path: Vec<Point>,
    /// Length of `path` in cells (0 if failed).
    pub length: f64,
    /// The exact length of the curve `path` draws, when its arcs are drawn as polylines that
    /// stay outside them (exact planner, taut enhancement); `length` is then slightly larger.
    pub optimal_length: Option<f64>,
}

/// The plan of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotPlan {
    /// Robot number, 0-based.
    pub id: usize,
    /// Start (and, for closed tours, end) position.
    pub start: Point,
    /// Goal indices in visiting order.
    pub tour: Vec<usize>,
    /// Consecutive segments.
    pub segments: Vec<Segment>,
    /// Sum of segment lengths.
    pub length: f64,
    /// Timed positions `(t, point)`, piecewise linear, parked after the last (fleets).
    pub trajectory: Option<Vec<(f64, Point)>>,
    /// Fleets: the robot's tour was reversed (visit-all) to remove a conflict that waiting could
    /// not; `tour` is the order it runs.
    pub reordered: bool,
}

/// Milliseconds since `t`.
pub fn elapsed_ms(t: std::time::Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Time spent per stage, in milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Distances between goals (the geodesic fields, when asked for).
    pub distances_ms: f64,
    /// Goal ordering.
    pub order_ms: f64,
    /// Segment planning.
    pub paths_ms: f64,
    /// Path enhancement.
    pub enhance_ms: f64,
    /// Everything, including set-up and validation.
    pub total_ms: f64,
}

/// Why a run stopped early, read from its segments: the stop of the first segment that failed
/// because of it (a stage cut short by its share of the time, with all segments planned, is
/// not a stop of the run).
pub fn stop_of<'a>(segments: impl IntoIterator<Item = &'a Segment>) -> Option<Stop> {
    segments.into_iter().find_map(|s| match s.failure {
        Some(Failure::Stopped(stop)) if s.status == SegmentStatus::Failed => Some(stop),
        _ => None,
    })
}

/// The goals that no planned segment reaches (fleets in split and assigned mode: nobody visits
/// them; a single tour: the segment into them failed).
pub fn unvisited_goals(n: usize, robots: &[RobotPlan]) -> Vec<usize> {
    let mut seen = vec![false; n];
    for s in robots.iter().flat_map(|r| &r.segments) {
        if let (Some(g), true) = (s.to_goal, s.status != SegmentStatus::Failed) {
            seen[g] = true;
        }
    }
    (0..n).filter(|&g| !seen[g]).collect()
}

/// A complete multi-goal plan.
#[derive(Debug, Clone, PartialEq)]
pub struct TourPlan {
    /// Overall outcome.
    pub status: PlanStatus,
    /// The goals, as given.
    pub goals: Vec<Cell>,
    /// One entry per robot.
    pub robots: Vec<RobotPlan>,
    /// Sum of robot lengths.
    pub length: f64,
    /// Time per stage.
    pub timings: Timings,
    /// Why the run stopped early, if it did (the plan is then partial or failed).
    pub stopped: Option<Stop>,
    /// Goals no robot visits (indices into `goals`); empty when every goal is visited.
    pub unvisited: Vec<usize>,
    /// Fleets in split mode: robots that could not be planned with their goals, which were
    /// handed to the other robots (these robots stay at their starts).
    pub handed_over: Vec<usize>,
}
