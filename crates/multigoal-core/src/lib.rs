//! # multigoal-core
//!
//! Multi-goal path planning on 2D occupancy grids: find a short collision-free closed tour
//! through a set of goal cells.
//!
//! * [`grid`]: the occupancy grid and the coordinate convention (x = column, y = row).
//! * [`geometry`], [`collision`]: the exact collision model with a clearance.
//! * [`search`]: A*, Dijkstra distance fields, connected components.
//! * [`goals`]: goal validation and seeded random goals.
//! * [`tour`]: goal ordering.
//! * [`pipeline`]: the multi-goal planner; [`solution`]: what it returns.
//! * [`verify`]: the independent plan checker.
#![deny(missing_docs)]

pub mod bnm;
pub mod collision;
pub mod error;
pub mod fleet;
pub mod geometry;
pub mod goals;
pub mod grid;
pub mod ordering;
pub mod pem;
pub mod pipeline;
pub mod potential;
pub mod search;
pub mod segment;
pub mod solution;
pub mod taut;
pub mod tour;
pub mod verify;
pub mod verify_fleet;

pub use error::{PlanError, PointProblem, Result};
pub use grid::{Cell, OccupancyGrid, Point};
