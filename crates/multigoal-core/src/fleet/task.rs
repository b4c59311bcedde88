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
}
