//! Stage 5, enhancement: shortening a planned path without leaving free space.

pub mod pem;
pub mod taut;
