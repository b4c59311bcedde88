//! Stage 6, timing: several robots planned together in space-time, never closer than twice
//! their radius ([`crate::pipeline::fleet`] orders or allocates the goals and calls this stage).
//!
//! Motion model: robots are disks of radius `r` (their centres keep `max(clearance, r)` from
//! obstacles: the collision model of a fleet problem is built at that clearance) moving along their polylines at speed at most 1
//! cell per time unit (a straight cell move takes 1, a diagonal sqrt 2), or waiting; a robot
//! that has finished stays parked at its last position. Two modes:
//!
//! * `visit-all` (the paper): every robot visits every goal once, in its own tour from its
//!   start (the tour's order and distances as for one robot), and returns. Each leg first
//!   follows the robot's segment path (the BNM path by default), waiting or backing up when
//!   another robot is in the way; when that does not resolve it, the leg is re-planned in
//!   space-time on the whole grid (yielding, side-stepping).
//! * `split`: the goals are allocated among the robots (min-makespan or min-sum), each robot's
//!   tour from its start and back (or open, ending at its last goal), planned in space-time.
//!
//! Prioritised planning first ([`prioritized`]); its search budgets derive from the map and
//! the leg and grow while the run has time ([`crate::settings::FleetBudget`]). Robots it
//! cannot separate go to joint searches ([`joint`] for pairs, [`group`] for up to four robots,
//! complete for the group), which may also run closed tours the other way round
//! ([`task::Schedule::reordered`]).
//! With `--fleet-method reactive` the robots are not planned in space-time but step together
//! with their BNM and turn aside from each other, as in the paper's Section 5.2 (see
//! [`reactive`]); the schedules have the same format.
//!
//! Then PEM that keeps every arrival time (see [`enhance`]). Every plan is meant to pass the
//! independent checker `verify::fleet`; robots that cannot be planned stay at their starts and
//! are reported.

pub mod enhance;
pub mod group;
pub mod joint;
pub mod prioritized;
pub mod reactive;
pub mod reservations;
pub mod spacetime;
pub mod task;
