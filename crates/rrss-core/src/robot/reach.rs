//! The one definition of "reachable": which check a pose fails, if any.
//!
//! A pose is reachable when the robot can stand there under its
//! [`RobotLimits`](super::RobotLimits): every chain closes (eq. 4 has a
//! real root), every chain's transmission index is at least
//! `min_transmission`, every arm angle lies in `[alpha_min, alpha_max]`,
//! and the normalized determinant of `J_x` is at least `min_parallel`.
//! These are the checks of [`Robot::joint_state`] (and so of
//! [`Robot::inverse_checked`], of every k_mix rule's samples of a path,
//! of the arm peaks and the torques): [`Robot::reach`] runs exactly that
//! code at rest and reports, instead of an error, the first check that
//! fails, in the same order. The workspace maps
//! ([`super::workspace`]) classify their cells with it, so a map, the
//! checked inverse kinematics and the planner cannot disagree.
//!
//! [`Robot::inverse`] is the exception on purpose: the hot path of the
//! setpoint stream, it leaves out the parallel-singularity margin (the
//! planner has already checked the path), so it returns angles for some
//! poses that [`Robot::reach`] reports as
//! [`Reach::ParallelSingularity`].

use super::Robot;
use crate::real::Real;
use crate::Error;
use nalgebra::Vector4;

/// Whether a pose is reachable, and if not, the first check it fails
/// (chains numbered 1 to 4 as in the paper).
///
/// The checks run in this order: out of reach or too close to a serial
/// singularity (chain by chain), the joint limits (chain by chain), the
/// parallel-singularity margin. Named by [`Reach::name`] (`"ok"`,
/// `"unreachable"`, ...; [`Reach::NAMES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Reach {
    /// Every check passes.
    #[default]
    Ok,
    /// Chain `chain` cannot close (eq. 4 has no real root).
    Unreachable {
        /// Chain 1..=4.
        chain: u8,
    },
    /// Chain `chain` closes with a transmission index below
    /// `min_transmission` (arm and rod nearly aligned).
    SerialSingularity {
        /// Chain 1..=4.
        chain: u8,
    },
    /// The arm angle of chain `chain` lies outside `[alpha_min, alpha_max]`.
    JointLimit {
        /// Chain 1..=4.
        chain: u8,
    },
    /// The normalized determinant of `J_x` is below `min_parallel`.
    ParallelSingularity,
}

impl Reach {
    /// The names of the statuses, in the order of the checks: `"ok"`,
    /// `"unreachable"`, `"serial-singularity"`, `"joint-limit"`,
    /// `"parallel-singularity"`.
    pub const NAMES: [&'static str; 5] = [
        "ok",
        "unreachable",
        "serial-singularity",
        "joint-limit",
        "parallel-singularity",
    ];

    /// Whether every check passes.
    pub const fn is_ok(self) -> bool {
        matches!(self, Reach::Ok)
    }

    /// The status's name, one of [`Reach::NAMES`].
    pub const fn name(self) -> &'static str {
        Self::NAMES[self.code() as usize]
    }

    /// The status as a small number: its index in [`Reach::NAMES`] (0 for
    /// reachable), for arrays and files.
    pub const fn code(self) -> u8 {
        match self {
            Reach::Ok => 0,
            Reach::Unreachable { .. } => 1,
            Reach::SerialSingularity { .. } => 2,
            Reach::JointLimit { .. } => 3,
            Reach::ParallelSingularity => 4,
        }
    }

    /// The failing chain (1..=4), for the checks of one chain.
    pub const fn chain(self) -> Option<u8> {
        match self {
            Reach::Unreachable { chain }
            | Reach::SerialSingularity { chain }
            | Reach::JointLimit { chain } => Some(chain),
            Reach::Ok | Reach::ParallelSingularity => None,
        }
    }

    /// The error the planner reports for this status (`None` when
    /// reachable).
    pub const fn error(self) -> Option<Error> {
        match self {
            Reach::Ok => None,
            Reach::Unreachable { chain } => Some(Error::Unreachable { chain }),
            Reach::SerialSingularity { chain } => Some(Error::SerialSingularity { chain }),
            Reach::JointLimit { chain } => Some(Error::JointLimit { chain }),
            Reach::ParallelSingularity => Some(Error::ParallelSingularity),
        }
    }

    /// The status of the outcome of a check: `Ok(())` is reachable, the
    /// errors of a pose are their statuses, any other error (a
    /// non-finite pose) is passed on.
    pub const fn of(outcome: Result<(), Error>) -> Result<Reach, Error> {
        match outcome {
            Ok(()) => Ok(Reach::Ok),
            Err(Error::Unreachable { chain }) => Ok(Reach::Unreachable { chain }),
            Err(Error::SerialSingularity { chain }) => Ok(Reach::SerialSingularity { chain }),
            Err(Error::JointLimit { chain }) => Ok(Reach::JointLimit { chain }),
            Err(Error::ParallelSingularity) => Ok(Reach::ParallelSingularity),
            Err(e) => Err(e),
        }
    }
}

impl core::fmt::Display for Reach {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.error() {
            None => f.write_str("reachable"),
            Some(e) => e.fmt(f),
        }
    }
}

impl<T: Real> Robot<T> {
    /// Whether pose `x = (x, y, z, theta)` (m, rad) is reachable, or the
    /// first check it fails: the checks of [`Robot::joint_state`] (and of
    /// the planner), run on the pose at rest (module docs).
    ///
    /// Fails only on a non-finite pose ([`Error::NonFinite`] of `pose`).
    ///
    /// ```
    /// use rrss_core::{robot::Reach, Robot};
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// assert_eq!(robot.reach(&Vector4::new(0.0, 0.0, -0.45, 0.0)), Ok(Reach::Ok));
    /// assert_eq!(
    ///     robot.reach(&Vector4::new(2.0, 0.0, -0.45, 0.0)),
    ///     Ok(Reach::Unreachable { chain: 1 })
    /// );
    /// ```
    pub fn reach(&self, x: &Vector4<T>) -> Result<Reach, Error> {
        let rest = Vector4::zeros();
        Reach::of(self.with_joint_level(x, &rest, &rest, |_| Ok(())))
    }

    /// [`Robot::reach`] of every pose: `status[k]` of `poses[k]`.
    ///
    /// Fails on the first non-finite pose, with its index (`status` then
    /// holds the statuses before it), or with [`Error::BufferTooSmall`]
    /// at index `status.len()` when `status` is shorter than `poses`.
    pub fn reach_many(
        &self,
        poses: &[Vector4<T>],
        status: &mut [Reach],
    ) -> Result<(), (usize, Error)> {
        if status.len() < poses.len() {
            let needed = poses.len();
            return Err((status.len(), Error::BufferTooSmall { needed }));
        }
        for (k, (x, s)) in poses.iter().zip(status.iter_mut()).enumerate() {
            *s = self.reach(x).map_err(|e| (k, e))?;
        }
        Ok(())
    }

    /// The inverse kinematics with every check, pose by pose, without
    /// stopping at a failing pose: `q[k]` holds the arm angles of
    /// `poses[k]` (rad) where `status[k]` is [`Reach::Ok`], and NaN where
    /// it names the failing check; the angles are those of
    /// [`Robot::inverse`] (and of [`Robot::inverse_checked`]).
    ///
    /// Fails like [`Robot::reach_many`] (a non-finite pose, or `q` or
    /// `status` shorter than `poses`).
    pub fn inverse_many_checked(
        &self,
        poses: &[Vector4<T>],
        q: &mut [Vector4<T>],
        status: &mut [Reach],
    ) -> Result<(), (usize, Error)> {
        let shortest = q.len().min(status.len());
        if shortest < poses.len() {
            let needed = poses.len();
            return Err((shortest, Error::BufferTooSmall { needed }));
        }
        let rest = Vector4::zeros();
        for (k, x) in poses.iter().enumerate() {
            (status[k], q[k]) =
                match self.with_joint_level(x, &rest, &rest, |l| Ok(l.terms.state.q)) {
                    Ok(q) => (Reach::Ok, q),
                    Err(e) => (
                        Reach::of(Err(e)).map_err(|e| (k, e))?,
                        Vector4::repeat(crate::real::nan::<T>()),
                    ),
                };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Reach;
    use crate::Error;

    #[test]
    fn statuses_round_trip_through_errors_and_names() {
        let all = [
            Reach::Ok,
            Reach::Unreachable { chain: 2 },
            Reach::SerialSingularity { chain: 3 },
            Reach::JointLimit { chain: 4 },
            Reach::ParallelSingularity,
        ];
        for (i, r) in all.into_iter().enumerate() {
            assert_eq!(r.code() as usize, i);
            assert_eq!(r.name(), Reach::NAMES[i]);
            let back = Reach::of(r.error().map_or(Ok(()), Err));
            assert_eq!(back, Ok(r));
            assert_eq!(r.chain(), r.error().and_then(|e| e.chain()));
        }
        let bad = Error::non_finite("pose");
        assert_eq!(Reach::of(Err(bad)), Err(bad));
    }
}
