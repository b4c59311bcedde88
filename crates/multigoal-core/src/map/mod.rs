//! Stage 1, the map: the occupancy grid, the exact collision model at a clearance, and what
//! follows from the map alone (connected regions, distance fields).

pub mod collision;
pub mod components;
pub mod distance_field;
pub mod geometry;
pub mod grid;
