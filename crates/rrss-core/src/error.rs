//! The one error type of the crate.

use core::fmt;

/// Which joint-space limit a plan violates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// Peak active-arm angular velocity (rad/s).
    ArmVelocity,
    /// Peak active-arm angular acceleration (rad/s^2).
    ArmAcceleration,
    /// Obstacle clearance height (m).
    Clearance,
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Limit::ArmVelocity => "arm angular velocity limit",
            Limit::ArmAcceleration => "arm angular acceleration limit",
            Limit::Clearance => "obstacle clearance",
        })
    }
}

/// Everything that can go wrong in `rrss-core`.
///
/// Parameters are named by their field or argument name; chains (arms)
/// are numbered 1 to 4 as in the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Error {
    /// The parameter is NaN or infinite.
    NonFinite(&'static str),
    /// The parameter must be > 0.
    NotPositive(&'static str),
    /// The parameter must be >= 0.
    Negative(&'static str),
    /// The parameter is outside its allowed range (the reason says which).
    OutOfRange(&'static str, &'static str),
    /// The distance cannot be covered in the given duration under the
    /// velocity limit (`v_max * duration <= distance`), or a positive
    /// distance was given zero duration.
    ImpossibleDuration,
    /// The geometry is not a physical robot (the reason says why).
    Geometry(&'static str),
    /// The pose is out of reach of chain `chain` (negative discriminant).
    Unreachable {
        /// Chain 1..=4.
        chain: u8,
    },
    /// The arm angle of chain `chain` is outside the joint limits.
    JointLimit {
        /// Chain 1..=4.
        chain: u8,
    },
    /// Chain `chain` is too close to a serial singularity (arm and rod
    /// aligned): its transmission index is below the robot's margin.
    SerialSingularity {
        /// Chain 1..=4.
        chain: u8,
    },
    /// The pose is too close to a parallel singularity (the direct
    /// Jacobian `J_x` is near rank-deficient).
    ParallelSingularity,
    /// Forward kinematics did not converge within its iteration cap, or
    /// converged to a pose whose inverse solution is not the given arm
    /// angles (another assembly mode).
    NoConvergence,
    /// A plan violates a limit even at the most conservative choice.
    Infeasible(Limit),
    /// A caller-provided buffer is too small; `needed` entries are required.
    BufferTooSmall {
        /// Entries required.
        needed: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite(p) => write!(f, "{p} must be finite (got NaN or infinity)"),
            Error::NotPositive(p) => write!(f, "{p} must be greater than zero"),
            Error::Negative(p) => write!(f, "{p} must not be negative"),
            Error::OutOfRange(p, why) => write!(f, "{p} is out of range: {why}"),
            Error::ImpossibleDuration => f.write_str(
                "the distance cannot be covered in the given duration (duration too short for the velocity limit)",
            ),
            Error::Geometry(why) => write!(f, "non-physical geometry: {why}"),
            Error::Unreachable { chain } => write!(f, "pose unreachable by chain {chain}"),
            Error::JointLimit { chain } => write!(f, "arm angle of chain {chain} outside the joint limits"),
            Error::SerialSingularity { chain } => write!(
                f,
                "chain {chain} too close to a serial singularity (transmission below margin)"
            ),
            Error::ParallelSingularity => f.write_str("pose too close to a parallel singularity"),
            Error::NoConvergence => f.write_str("forward kinematics did not converge"),
            Error::Infeasible(limit) => write!(f, "{limit} violated for every k_mix of the grid, up to 1"),
            Error::BufferTooSmall { needed } => write!(f, "buffer too small: {needed} entries needed"),
        }
    }
}

impl core::error::Error for Error {}
