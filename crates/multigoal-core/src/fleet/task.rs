//! What a robot of a fleet must do, and what its timing became.

use super::reservations::Waypoint;
use crate::cell::Cell;
use crate::solution::Failure;

/// What one robot must do: visit `targets` in order from `start` (the last target is where it
/// parks), optionally along guide paths (one per leg).
#[derive(Debug, Clone)]
pub struct RobotTask {
    /// Start cell.
    pub start: Cell,
    /// Cells to reach in order.
    pub targets: Vec<Cell>,
    /// Per leg, a path to follow first (waiting and backing up as needed), if any.
    pub guides: Vec<Option<Vec<Cell>>>,
}

impl RobotTask {
    /// Whether the tour returns to its start over at least two other targets: only such a
    /// tour can be run the other way round and stay the same tour.
    pub fn reversible(&self) -> bool {
        self.targets.len() >= 3 && self.targets.last() == Some(&self.start)
    }

    /// The same closed tour run the other way round: the targets before the return in reverse
    /// order, each guide reversed (the guide of the leg `a -> b` reversed is one for `b -> a`).
    /// A task that is not [`RobotTask::reversible`] stays as it is.
    #[must_use]
    pub fn reversed(&self) -> Self {
        if !self.reversible() {
            return self.clone();
        }
        let n = self.targets.len();
        let mut targets: Vec<Cell> = self.targets[..n - 1].iter().rev().copied().collect();
        targets.push(self.start);
        let mut guides: Vec<Option<Vec<Cell>>> = self
            .guides
            .iter()
            .rev()
            .map(|g| {
                g.as_ref().map(|g| {
                    let mut g = g.clone();
                    g.reverse();
                    g
                })
            })
            .collect();
        guides.resize(n, None);
        Self { start: self.start, targets, guides }
    }
}

/// The timed legs of one robot, or why it could not be planned.
#[derive(Debug, Clone)]
pub struct Schedule {
    /// Timed waypoints per leg (the first point of leg k+1 is the last of leg k).
    pub legs: Vec<Vec<Waypoint>>,
    /// Per leg: whether its guide path was followed (false: planned on the whole grid).
    pub guided: Vec<bool>,
    /// Why the robot stays at its start, if it could not be planned:
    /// [`Failure::FleetBlocked`], or [`Failure::Stopped`] when the run stopped first.
    pub failure: Option<Failure>,
    /// Whether the robot runs its tour the other way round ([`RobotTask::reversed`]): its
    /// legs are those of the reversed task (the planner reverses a closed tour when a conflict
    /// cannot be removed by waiting, such as robots going round a ring in opposite directions).
    pub reordered: bool,
}
