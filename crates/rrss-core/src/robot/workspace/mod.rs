//! Where the robot can go, how far it can turn there and how well it is
//! conditioned: maps for a designer, on caller buffers (no allocation).
//!
//! * [`grid`]: the plane of a map (horizontal at a height, or a vertical
//!   section), its axes and the platform angle.
//! * [`map`](mod@map): per cell the status of [`Robot::reach`] (the
//!   planner's checks, so that the map and the planner cannot disagree)
//!   and the conditioning (transmission and parallel indices, the
//!   Jacobian's condition number).
//! * [`rotation`]: the range of platform angles reachable at a point
//!   around a reference angle, and its map.
//! * [`cylinder`]: the largest cylinder about the z axis inside the
//!   workspace for a range of platform angles, the rotation range a given
//!   cylinder allows, and its worst conditioning.
//!
//! Every search states its resolution: the maps classify their cells
//! exactly; the rotation ranges and cylinders step out and bisect
//! (stepping out, then bisecting the failing step), and see no feature narrower than their steps.

mod bracket;
pub mod cylinder;
pub mod grid;
pub mod map;
pub mod rotation;

pub use cylinder::{
    best_cylinder, cylinder_conditioning, cylinder_rotation, disc_profile, disc_radius,
    largest_cylinder, Cylinder, CylinderSampling, CylinderSearch, Worst,
};
pub use grid::{Axis, Grid, Plane};
pub use map::{cell, map, reach_map, Cell};
pub use rotation::{rotation_map, rotation_range, RotationRange, RotationSearch};

#[cfg(doc)]
use crate::robot::Robot;

/// Most values of one axis and most cells of a grid: 2^24.
pub const MAX_CELLS: usize = 1 << 24;
