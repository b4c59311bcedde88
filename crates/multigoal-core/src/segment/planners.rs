//! The segment planners behind one interface, with their reusable search state.

use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;
use crate::options::Planner;
use crate::segment::astar::AStar;
use crate::segment::bnm::{Bnm, BnmStatus};
use crate::segment::exact::{exact_path_with, ExactStatus};
use crate::segment::jps::Jps;
use crate::segment::tangent::{convex_corners, Corner};
use crate::segment::theta::theta_star_until;
use crate::segment::SearchStatus;
use crate::settings::TourSettings;
use crate::solution::Failure;
use crate::termination::Termination;

/// A path from one planner run: its points and, for the exact planner, the exact length of
/// the curve the points approximate from outside.
#[derive(Debug, Clone, PartialEq)]
pub struct RawPath {
    /// The points, start to goal.
    pub points: Vec<Point>,
    /// The exact length, when the points draw arcs (exact planner, taut enhancement).
    pub exact_length: Option<f64>,
}

/// A planner's answer: the path, or why there is none.
pub type Raw = std::result::Result<RawPath, Failure>;

/// The reusable search state of the planners over one model: buffers sized to its grid and the
/// tables they fill as they search (JPS jumps, convex corners). Kept between queries by
/// [`crate::pipeline::tour::PlannerPool`], so a query pays only for what it touches.
#[derive(Default)]
pub struct PlannerState {
    astar: Option<AStar>,
    jps: Option<Jps>,
    bnm: Option<Bnm>,
    corners: Option<Vec<Corner>>,
}

/// The planners of one tour, with their reusable search state.
pub struct SegmentPlanners<'m> {
    model: &'m CollisionModel,
    astar: Option<AStar>,
    jps: Option<Jps>,
    bnm: Option<Bnm>,
    corners: Option<Vec<Corner>>,
}

fn cells_to_raw(cells: &[Cell]) -> RawPath {
    RawPath { points: cells.iter().map(|c| c.centre()).collect(), exact_length: None }
}

/// The answer of a grid or any-angle search.
fn searched(status: SearchStatus, planner: Planner, path: impl FnOnce() -> RawPath) -> Raw {
    match status {
        SearchStatus::Found => Ok(path()),
        SearchStatus::NoPath => Err(Failure::NoPath { planner }),
        SearchStatus::Stopped(why) => Err(Failure::Stopped(why)),
    }
}

impl<'m> SegmentPlanners<'m> {
    /// Planners over `model`; their state is allocated on first use.
    pub fn new(model: &'m CollisionModel) -> Self {
        Self::with_state(model, PlannerState::default())
    }

    /// Planners over `model` that go on with `state`, which must come from planners over the
    /// same model ([`SegmentPlanners::into_state`]).
    pub fn with_state(model: &'m CollisionModel, state: PlannerState) -> Self {
        let PlannerState { astar, jps, bnm, corners } = state;
        Self { model, astar, jps, bnm, corners }
    }

    /// The search state, to go on with over the same model.
    pub fn into_state(self) -> PlannerState {
        PlannerState { astar: self.astar, jps: self.jps, bnm: self.bnm, corners: self.corners }
    }

    /// The collision model the planners search.
    pub fn model(&self) -> &'m CollisionModel {
        self.model
    }

    /// Runs one planner from `a` to `b`, polling `stop` as it searches.
    ///
    /// # Errors
    /// Why the planner found no path (a status for the segment, not a failure of the call):
    /// [`Failure::Stopped`] when `stop` ended the run first.
    pub fn run(&mut self, planner: Planner, settings: &TourSettings, a: Cell, b: Cell, stop: &Termination) -> Raw {
        if let Some(why) = stop.reason() {
            return Err(Failure::Stopped(why));
        }
        let cells = self.model.grid().cell_count();
        match planner {
            Planner::AStar => {
                let found = self.astar.get_or_insert_with(|| AStar::new(cells)).find_path(self.model, a, b, stop);
                searched(found.status, planner, || cells_to_raw(&found.cells))
            }
            Planner::Jps => {
                let found = self.jps.get_or_insert_with(|| Jps::new(self.model)).find_path(self.model, a, b, stop);
                searched(found.status, planner, || cells_to_raw(&found.cells))
            }
            Planner::Bnm => {
                let bnm = self.bnm.get_or_insert_with(|| Bnm::new(cells));
                let found = bnm.find_path(self.model, a, b, settings.potential, stop);
                match found.status {
                    BnmStatus::Reached => Ok(cells_to_raw(&found.cells)),
                    BnmStatus::Failed(why) => Err(Failure::BnmStuck { why }),
                    BnmStatus::Stopped(why) => Err(Failure::Stopped(why)),
                }
            }
            Planner::Theta => {
                let found = theta_star_until(self.model, a, b, stop);
                searched(found.status, planner, || RawPath { points: found.points, exact_length: None })
            }
            Planner::Exact => {
                let corners = self.corners.get_or_insert_with(|| convex_corners(self.model.grid()));
                let found = exact_path_with(self.model, corners, a, b, &settings.exact, stop);
                match found.status {
                    ExactStatus::Found => Ok(RawPath { points: found.points, exact_length: Some(found.length) }),
                    ExactStatus::NoPath => Err(Failure::NoPath { planner }),
                    ExactStatus::Timeout => {
                        Err(Failure::PlannerTimeLimit { planner, limit_ms: settings.exact.time_limit_ms })
                    }
                    ExactStatus::Stopped(why) => Err(Failure::Stopped(why)),
                }
            }
        }
    }
}
