//! The 4-RR(SS)2 robot (paper section 2): its dimensions and limits
//! ([`geometry`]), the inverse position kinematics ([`inverse`]), the
//! Jacobian and the arm velocity and acceleration maps ([`jacobian`]),
//! the arms' jerk ([`jerk`]),
//! the forward kinematics ([`forward`]), the inverse dynamics
//! ([`dynamics`], with its parameters in [`bodies`] and the gears and
//! encoders in [`drive`]) and many poses at once ([`block`]); where the
//! robot can go: which check a pose fails ([`reach`]), maps of the
//! workspace, its rotation range and conditioning, the largest inscribed
//! cylinder ([`workspace`]), and the search of dimensions that enlarge
//! them ([`synthesis`]).
//!
//! This side knows nothing of motion laws or plans: it maps poses and
//! their derivatives to arm angles and theirs.

pub mod block;
pub mod bodies;
pub mod drive;
pub mod dynamics;
pub mod forward;
pub mod geometry;
pub mod inverse;
pub mod jacobian;
pub mod jerk;
pub mod reach;
pub mod synthesis;
pub mod workspace;

pub use bodies::{Bodies, Dynamics, Motor};
pub use drive::Drive;
pub use dynamics::{ArmMotion, PathPoint, Torques};
pub use forward::ForwardOptions;
pub use geometry::{Branch, Geometry, Robot, RobotLimits};
pub use jacobian::{Conditioning, JointState};
pub use reach::Reach;
