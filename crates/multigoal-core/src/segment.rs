//! One segment of a tour: run the chosen planner (and the fallback), then the enhancement.

use std::time::Instant;

use crate::bnm::{Bnm, BnmStatus};
use crate::collision::CollisionModel;
use crate::grid::{polyline_length, Cell, Point};
use crate::pem::enhance;
use crate::pipeline::{ms, Enhance, Planner, TourSettings};
use crate::potential::PotentialKind;
use crate::search::astar::AStar;
use crate::search::exact::{exact_path_with, ExactStatus};
use crate::search::tangent::{convex_corners, Corner};
use crate::search::theta::theta_star;
use crate::search::SearchStatus;
use crate::solution::{Segment, SegmentStatus, Timings};
use crate::taut::taut_path;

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
pub type Raw = std::result::Result<RawPath, String>;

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

    /// Runs one planner from `a` to `b`.
    ///
    /// # Errors
    /// Why the planner found no path (a status for the segment, not a failure of the call).
    pub fn run(&mut self, planner: Planner, settings: &TourSettings, a: Cell, b: Cell) -> Raw {
        let cells = self.model.grid().cell_count();
        match planner {
            Planner::AStar => {
                let found = self.astar.get_or_insert_with(|| AStar::new(cells)).find_path(self.model, a, b);
                if found.status == SearchStatus::Found {
                    Ok(cells_to_raw(&found.cells))
                } else {
                    Err("astar found no path".to_string())
                }
            }
            Planner::Bnm => self.bnm(settings.potential, a, b),
            Planner::Theta => {
                let found = theta_star(self.model, a, b);
                if found.status == SearchStatus::Found {
                    Ok(RawPath { points: found.points, exact_length: None })
                } else {
                    Err("theta found no path".to_string())
                }
            }
            Planner::Exact => {
                let corners = self.corners.get_or_insert_with(|| convex_corners(self.model.grid()));
                let found = exact_path_with(self.model, corners, a, b, &settings.exact);
                match found.status {
                    ExactStatus::Found => Ok(RawPath { points: found.points, exact_length: Some(found.length) }),
                    ExactStatus::NoPath => Err("exact found no path".to_string()),
                    ExactStatus::Timeout => {
                        Err(format!("exact hit its time limit of {} ms", settings.exact.time_limit_ms))
                    }
                }
            }
        }
    }

    fn bnm(&mut self, potential: PotentialKind, a: Cell, b: Cell) -> Raw {
        let cells = self.model.grid().cell_count();
        let found = self.bnm.get_or_insert_with(|| Bnm::new(cells)).find_path(self.model, a, b, potential);
        match found.status {
            BnmStatus::Reached => Ok(cells_to_raw(&found.cells)),
            BnmStatus::Failed(why) => Err(format!("bnm failed: {why}")),
        }
    }

    /// Plans and enhances the segment from goal `from` to goal `to`.
    pub fn segment(
        &mut self,
        settings: &TourSettings,
        goals: &[Cell],
        from: usize,
        to: usize,
        timings: &mut Timings,
    ) -> Segment {
        let (a, b) = (goals[from], goals[to]);
        let t = Instant::now();
        let mut planner = settings.planner;
        let mut status = SegmentStatus::Ok;
        let mut message = String::new();
        let mut raw = self.run(planner, settings, a, b);
        if let (Err(why), Some(fallback)) = (&raw, settings.fallback.filter(|&f| f != planner)) {
            message = format!("{why}; re-planned by {}", fallback.name());
            planner = fallback;
            status = SegmentStatus::Fallback;
            raw = self.run(fallback, settings, a, b);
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
            optimal_length: None,
        };
        match raw {
            Ok(path) => {
                let t = Instant::now();
                self.enhance_into(&mut segment, settings, planner, path);
                timings.enhance_ms += ms(t);
            }
            Err(why) => {
                segment.status = SegmentStatus::Failed;
                let earlier = if segment.message.is_empty() { String::new() } else { format!("{}; ", segment.message) };
                segment.message = format!(
                    "{earlier}{why} (from goal {from} at ({}, {}) to goal {to} at ({}, {}))",
                    a.x, a.y, b.x, b.y
                );
            }
        }
        segment
    }

    fn enhance_into(&self, segment: &mut Segment, settings: &TourSettings, planner: Planner, raw: RawPath) {
        let (path, exact) = match settings.enhance {
            Enhance::None => (raw.points.clone(), raw.exact_length),
            Enhance::Pem => (enhance(self.model, &raw.points), None),
            Enhance::Taut => match taut_path(self.model, &raw.points, &settings.exact) {
                Some(t) => (t.points, Some(t.length)),
                None => (raw.points.clone(), raw.exact_length),
            },
        };
        let pem_of_exact = settings.enhance == Enhance::Pem && raw.exact_length.is_some();
        if settings.enhance != Enhance::None || planner == Planner::Bnm {
            segment.initial_path = Some(raw.points);
        }
        segment.length = polyline_length(&path);
        // PEM never makes a path longer; on an exact path it keeps the same curve points
        segment.optimal_length = if pem_of_exact { None } else { exact };
        segment.path = path;
    }
}
