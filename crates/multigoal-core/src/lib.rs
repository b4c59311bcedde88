//! # multigoal-core
//!
//! Multi-goal path planning on 2D occupancy grids: find a short collision-free closed tour
//! through a set of goal cells, for one robot or a fleet.
//!
//! The modules follow the stages of a plan, each depending only on the ones before it and on
//! the shared leaf modules:
//!
//! 1. [`map`]: the occupancy grid, the exact collision model at a clearance, connected regions
//!    and distance fields.
//! 2. [`problem`]: goals, starts and options checked once against the map.
//! 3. [`order`]: goal ordering (GA, Held-Karp, local search) and fleet allocation.
//! 4. [`segment`]: the planners between two goals (A*, jump point search, the BNM, Theta*, the
//!    exact planner).
//! 5. [`enhance`]: path shortening (PEM, taut).
//! 6. [`fleet`]: timing of several robots in space-time, conflict-free.
//! 7. [`verify`]: the independent checkers of plans and fleets.
//! 8. [`execution`]: running a plan on differential-drive robots (a robot model, controllers,
//!    the action dependency graph that keeps a delayed fleet safe).
//!
//! [`pipeline`] is the orchestrator, the only module that knows every stage. Shared leaf
//! modules: [`cell`] (coordinates), [`error`], [`options`] (every option, defined once),
//! [`settings`] (their parsed values), [`termination`] (deadline and cancel flag), [`queue`]
//! (the search queue keys) and [`solution`] (what a plan is).
#![deny(missing_docs)]

pub mod cell;
pub mod enhance;
pub mod error;
pub mod execution;
pub mod fleet;
pub mod map;
pub mod options;
pub mod order;
pub mod pipeline;
pub mod problem;
pub mod queue;
pub mod segment;
pub mod settings;
pub mod solution;
pub mod termination;
pub mod verify;

pub use cell::{Cell, Point};
pub use error::{PlanError, PointProblem, Result};
pub use map::grid::OccupancyGrid;
