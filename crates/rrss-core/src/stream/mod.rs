//! What the drives receive (paper section 5): any [`Trajectory`] in
//! Cartesian space sampled at a fixed period into arm setpoints
//! ([`setpoints`]), and whole pick-and-place cycles ([`cycle`]).

pub mod cycle;
pub mod setpoints;
pub mod trajectory;

pub use cycle::Cycle;
pub use setpoints::{Setpoint, Setpoints};
pub use trajectory::Trajectory;
