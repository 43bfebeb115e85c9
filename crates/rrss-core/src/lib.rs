//! # rrss-core
//!
//! Trajectory planning for high-speed 4-DOF parallel pick-and-place
//! robots of the 4-RR(SS)2 type (three translations and one rotation
//! about z), after Lai, Wang et al., "Trajectory planning of 4-RR(S)2
//! parallel robot based on 345-corrected trapezoidal motion law" (2024).
//!
//! * [`law`] and [`profile`]: point-to-point motion laws in closed form
//!   (3-4-5, 4-5-6-7, cycloidal, modified sine, modified trapezoid,
//!   constant acceleration, the paper's 345-corrected trapezoid).
//! * [`geometry`], [`kinematics`], [`forward`]: the robot model (inverse
//!   and forward position kinematics, Jacobian, arm velocity and
//!   acceleration).
//! * [`gate`], [`kmix`], [`scaling`]: the gate (up/over/down) move with
//!   interpolation superposition and the choice of the overlap `k_mix`.
//! * [`setpoint`]: the fixed-period setpoint stream for the drives.
//! * [`block`]: many poses or setpoints at once (analysis, tables), bit
//!   for bit the values of the one-at-a-time functions.
//!
//! The crate is `no_std` without the `std` feature, allocates nothing,
//! never panics on bad input (every fallible call returns [`Error`]), and
//! is generic over `f32` and `f64`. Units are SI: m, rad, s.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]
// `!(x > 0)` is used on purpose throughout: unlike `x <= 0` it is also
// true for NaN, so one comparison rejects both.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("rrss-core needs the `std` feature or, on a microcontroller, the `libm` feature");

mod elementary;
pub mod error;
pub mod law;
mod maximize;
pub mod profile;
pub mod real;

pub use error::{Error, Limit};
pub use law::{Coefficients, Law};
pub use profile::{MotionState, Profile};
pub use real::Real;
pub mod forward;
pub mod geometry;
pub mod kinematics;
pub use forward::ForwardOptions;
pub use geometry::{Branch, Geometry, Robot, RobotLimits};
pub use kinematics::{Conditioning, JointState};
pub mod gate;
pub use gate::{CartesianState, GateLegs, GateMove, GatePlan, GateSpec, Leg, LegSpec};
pub mod arm_peaks;
pub use arm_peaks::{arm_peaks, ArmLimits, ArmPeaks};
pub mod kmix;
pub use kmix::{Clearance, Constraints, KMix, Selection, SweepRow};
pub mod block;
pub mod scaling;
pub mod setpoint;
pub use scaling::{fastest, Fastest};
pub use setpoint::{Cycle, Setpoint, Setpoints, Trajectory};
