//! The segment planners behind one interface, with their reusable search state.

use crate::cell::{Cell, Point};
use crate::map::collision::CollisionModel;
use crate::options::Planner;
use crate::segment::astar::AStar;
use crate::segment::bnm::{Bnm, BnmStatus};
use crate::segment::exact::{exact_path_with, ExactStatus};
use crate::segment::tangent::{convex_corners, Corner};
use crate::segment::theta::theta_star;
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

/// The planners of one tour, with their reusable search state.
pub struct SegmentPlanners<'m> {
    model: &'m CollisionModel,
    astar: Option<AStar>,
    bnm: Option<Bnm>,
    corners: Option<Vec<Corner>>,
}

fn cells_to_raw(cells: &[Cell]) -> RawPath {
    RawPath { points: cells.iter().map(|c| c.centre()).collect(), exact_length: None }
}

impl<'m> SegmentPlanners<'m> {
    /// Planners over `model`; their state is allocated on first use.
    pub fn new(model: &'m CollisionModel) -> Self {
        Self { model, astar: None, bnm: None, corners: None }
    }

    /// The collision model the planners search.
    pub fn model(&self) -> &'m CollisionModel {
        self.model
    }

    /// Runs one planner from `a` to `b`.
    ///
    /// # Errors
    /// Why the planner found no path (a status for the segment, not a failure of the call).
    pub fn run(&mut self, planner: Planner, settings: &TourSettings, a: Cell, b: Cell, stop: &Termination) -> Raw {
        if let Some(why) = stop.reason() {
            return Err(Failure::Stopped(why));
        }
        let cells = self.model.grid().cell_count();
        match planner {
            Planner::AStar => {
                let found = self.astar.get_or_insert_with(|| AStar::new(cells)).find_path(self.model, a, b);
                if found.status == SearchStatus::Found {
                    Ok(cells_to_raw(&found.cells))
                } else {
                    Err(Failure::NoPath { planner })
                }
            }
            Planner::Bnm => {
                let found =
                    self.bnm.get_or_insert_with(|| Bnm::new(cells)).find_path(self.model, a, b, settings.potential);
                match found.status {
                    BnmStatus::Reached => Ok(cells_to_raw(&found.cells)),
                    BnmStatus::Failed(why) => Err(Failure::BnmStuck { why }),
                }
            }
            Planner::Theta => {
                let found = theta_star(self.model, a, b);
                if found.status == SearchStatus::Found {
                    Ok(RawPath { points: found.points, exact_length: None })
                } else {
                    Err(Failure::NoPath { planner })
                }
            }
            Planner::Exact => {
                let corners = self.corners.get_or_insert_with(|| convex_corners(self.model.grid()));
                let found = exact_path_with(self.model, corners, a, b, &settings.exact);
                match found.status {
                    ExactStatus::Found => Ok(RawPath { points: found.points, exact_length: Some(found.length) }),
                    ExactStatus::NoPath => Err(Failure::NoPath { planner }),
                    ExactStatus::Timeout => {
                        Err(Failure::PlannerTimeLimit { planner, limit_ms: settings.exact.time_limit_ms })
                    }
                }
            }
        }
    }
}
