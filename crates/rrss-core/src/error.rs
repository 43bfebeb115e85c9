//! The one error type of the crate, and the names it carries as data.
//!
//! An [`Error`] says what is wrong as data: the parameter ([`Param`],
//! e.g. `l2` or `traverse.a_max`), the leg of a gate move ([`LegId`]),
//! the chain (1 to 4) or the violated limit ([`Limit`]); its `Display`
//! writes the sentence. Callers that translate errors into their own
//! words (a command-line flag, a file's `table.key`, a Python argument)
//! read the data through [`Error::param`], [`Error::leg`],
//! [`Error::chain`] and [`Error::limit`], never the text.

use core::fmt;

/// A leg of the gate move (paper Fig. 5): the lift (A to B), the
/// horizontal traverse (B to C) and the descent (C to D).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LegId {
    /// Leg 1, the lift.
    Lift,
    /// Leg 2, the traverse (which also turns theta).
    Traverse,
    /// Leg 3, the descent.
    Descent,
}

impl LegId {
    /// Every leg, in the order of the move.
    pub const ALL: [LegId; 3] = [LegId::Lift, LegId::Traverse, LegId::Descent];
    /// The legs' names, in the order of [`LegId::ALL`].
    pub const NAMES: [&'static str; 3] = [
        LegId::Lift.name(),
        LegId::Traverse.name(),
        LegId::Descent.name(),
    ];

    /// The leg's name: `"lift"`, `"traverse"` or `"descent"`.
    pub const fn name(self) -> &'static str {
        match self {
            LegId::Lift => "lift",
            LegId::Traverse => "traverse",
            LegId::Descent => "descent",
        }
    }

    /// The leg of a name in [`LegId::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }

    /// Position of the leg in the move: 0 (lift), 1 (traverse), 2 (descent).
    pub const fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for LegId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The name of a checked parameter: a field or argument name of the
/// crate's API (`"l2"`, `"a_max"`, `"dt"`, `"pick"`, ...), qualified by
/// the leg of a gate move it belongs to, if any.
///
/// It displays as `leg.name` (`traverse.a_max`) or `name` (`l2`), and
/// compares equal to that text (`param == "traverse.a_max"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Param {
    /// The leg the parameter belongs to (`None`: not a leg's parameter).
    pub leg: Option<LegId>,
    /// The field or argument name, without the leg.
    pub name: &'static str,
}

impl Param {
    /// A parameter of no leg.
    pub const fn new(name: &'static str) -> Self {
        Param { leg: None, name }
    }

    /// The same parameter, as the one of leg `leg`.
    pub const fn of_leg(self, leg: LegId) -> Self {
        Param {
            leg: Some(leg),
            name: self.name,
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(leg) = self.leg {
            write!(f, "{}.", leg.name())?;
        }
        f.write_str(self.name)
    }
}

/// `param == "traverse.a_max"`: equal to its displayed text.
impl PartialEq<str> for Param {
    fn eq(&self, other: &str) -> bool {
        match self.leg {
            None => self.name == other,
            Some(leg) => other
                .strip_prefix(leg.name())
                .and_then(|rest| rest.strip_prefix('.'))
                .is_some_and(|name| name == self.name),
        }
    }
}

/// `param == "traverse.a_max"`: equal to its displayed text.
impl PartialEq<&str> for Param {
    fn eq(&self, other: &&str) -> bool {
        *self == **other
    }
}

/// Which joint-space limit a plan violates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Limit {
    /// Peak active-arm angular velocity (rad/s).
    ArmVelocity,
    /// Peak active-arm angular acceleration (rad/s^2).
    ArmAcceleration,
    /// Peak active-arm angular jerk (rad/s^3).
    ArmJerk,
    /// Peak motor torque (N m).
    MotorTorque,
    /// RMS motor torque over a cycle (N m).
    MotorRms,
    /// Obstacle clearance height (m).
    Clearance,
    /// The reach window along a belt (m).
    ReachWindow,
}

impl Limit {
    /// The parameter that sets the limit: `qd_max` and `qdd_max` of
    /// [`ArmLimits`](crate::ArmLimits), `z_min` of
    /// [`Clearance`](crate::Clearance).
    pub const fn param(self) -> Param {
        Param::new(match self {
            Limit::ArmVelocity => "qd_max",
            Limit::ArmAcceleration => "qdd_max",
            Limit::ArmJerk => "qddd_max",
            Limit::MotorTorque => "torque_max",
            Limit::MotorRms => "torque_rms_max",
            Limit::Clearance => "z_min",
            Limit::ReachWindow => "window_end",
        })
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Limit::ArmVelocity => "arm angular velocity limit",
            Limit::ArmAcceleration => "arm angular acceleration limit",
            Limit::ArmJerk => "arm angular jerk limit",
            Limit::MotorTorque => "motor torque limit",
            Limit::MotorRms => "RMS motor torque limit",
            Limit::Clearance => "obstacle clearance",
            Limit::ReachWindow => "belt reach window",
        })
    }
}

/// Everything that can go wrong in `rrss-core`.
///
/// Parameters are named by their field or argument name, qualified by
/// the leg of a gate move when they are a leg's ([`Param`]); chains
/// (arms) are numbered 1 to 4 as in the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Error {
    /// The parameter is NaN or infinite.
    NonFinite {
        /// The parameter.
        param: Param,
    },
    /// The parameter must be > 0.
    NotPositive {
        /// The parameter.
        param: Param,
    },
    /// The parameter must be >= 0.
    Negative {
        /// The parameter.
        param: Param,
    },
    /// The parameter is outside its allowed range, alone (`zeta1` not
    /// obtuse) or against another one (`l2` not longer than `l1`).
    OutOfRange {
        /// The parameter.
        param: Param,
        /// What it must be, completing the sentence that starts with the
        /// parameter's name: `"must be longer than l1"`.
        reason: &'static str,
    },
    /// The distance cannot be covered in the given duration under the
    /// velocity limit (`v_max * duration <= distance`), or a positive
    /// distance was given zero duration.
    ImpossibleDuration {
        /// The duration (`duration`).
        param: Param,
    },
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
    Infeasible {
        /// The limit.
        limit: Limit,
    },
    /// A caller-provided buffer is too small; `needed` entries are required.
    BufferTooSmall {
        /// Entries required.
        needed: usize,
    },
}

impl Error {
    /// `NonFinite` on the parameter `name`.
    pub(crate) const fn non_finite(name: &'static str) -> Self {
        Error::NonFinite {
            param: Param::new(name),
        }
    }

    /// `NotPositive` on the parameter `name`.
    pub(crate) const fn not_positive(name: &'static str) -> Self {
        Error::NotPositive {
            param: Param::new(name),
        }
    }

    /// `Negative` on the parameter `name`.
    pub(crate) const fn negative(name: &'static str) -> Self {
        Error::Negative {
            param: Param::new(name),
        }
    }

    /// `OutOfRange` on the parameter `name`, which `reason`.
    pub(crate) const fn out_of_range(name: &'static str, reason: &'static str) -> Self {
        Error::OutOfRange {
            param: Param::new(name),
            reason,
        }
    }

    /// The parameter the error is about: the one checked, or for
    /// [`Error::Infeasible`] the one that sets the limit
    /// ([`Limit::param`]). `None` for errors of a pose or a chain.
    pub const fn param(&self) -> Option<Param> {
        match *self {
            Error::NonFinite { param }
            | Error::NotPositive { param }
            | Error::Negative { param }
            | Error::OutOfRange { param, .. }
            | Error::ImpossibleDuration { param } => Some(param),
            Error::Infeasible { limit } => Some(limit.param()),
            _ => None,
        }
    }

    /// The leg of a gate move whose parameter is at fault, if any.
    pub const fn leg(&self) -> Option<LegId> {
        match self.param() {
            Some(p) => p.leg,
            None => None,
        }
    }

    /// The chain (1..=4) that fails, for the errors of one chain.
    pub const fn chain(&self) -> Option<u8> {
        match *self {
            Error::Unreachable { chain }
            | Error::JointLimit { chain }
            | Error::SerialSingularity { chain } => Some(chain),
            _ => None,
        }
    }

    /// The limit a plan violates, for [`Error::Infeasible`].
    pub const fn limit(&self) -> Option<Limit> {
        match *self {
            Error::Infeasible { limit } => Some(limit),
            _ => None,
        }
    }

    /// The same error with its parameter as the one of leg `leg` (errors
    /// without a parameter, and [`Error::Infeasible`], unchanged).
    pub const fn of_leg(self, leg: LegId) -> Self {
        match self {
            Error::NonFinite { param } => Error::NonFinite {
                param: param.of_leg(leg),
            },
            Error::NotPositive { param } => Error::NotPositive {
                param: param.of_leg(leg),
            },
            Error::Negative { param } => Error::Negative {
                param: param.of_leg(leg),
            },
            Error::OutOfRange { param, reason } => Error::OutOfRange {
                param: param.of_leg(leg),
                reason,
            },
            Error::ImpossibleDuration { param } => Error::ImpossibleDuration {
                param: param.of_leg(leg),
            },
            other => other,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { param } => write!(f, "{param} must be finite (got NaN or infinity)"),
            Error::NotPositive { param } => write!(f, "{param} must be greater than zero"),
            Error::Negative { param } => write!(f, "{param} must not be negative"),
            Error::OutOfRange { param, reason } => write!(f, "{param} {reason}"),
            Error::ImpossibleDuration { param } => write!(
                f,
                "{param} too short: the distance cannot be covered in the given duration under the velocity limit"
            ),
            Error::Unreachable { chain } => write!(f, "pose unreachable by chain {chain}"),
            Error::JointLimit { chain } => write!(f, "arm angle of chain {chain} outside the joint limits"),
            Error::SerialSingularity { chain } => write!(
                f,
                "chain {chain} too close to a serial singularity (transmission below margin)"
            ),
            Error::ParallelSingularity => f.write_str("pose too close to a parallel singularity"),
            Error::NoConvergence => f.write_str("forward kinematics did not converge"),
            Error::Infeasible { limit } => write!(f, "{limit} ({}) violated", limit.param()),
            Error::BufferTooSmall { needed } => write!(f, "buffer too small: {needed} entries needed"),
        }
    }
}

impl core::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leg_names_round_trip() {
        for (leg, name) in LegId::ALL.into_iter().zip(LegId::NAMES) {
            assert_eq!(leg.name(), name);
            assert_eq!(LegId::from_name(name), Some(leg));
            assert_eq!(LegId::ALL[leg.index()], leg);
        }
        assert_eq!(LegId::NAMES, ["lift", "traverse", "descent"]);
        assert_eq!(LegId::from_name("Lift"), None);
    }

    #[test]
    fn params_compare_with_their_text() {
        let p = Param::new("a_max").of_leg(LegId::Traverse);
        assert!(p == "traverse.a_max");
        assert!(p != "a_max" && p != "lift.a_max" && p != "traverse.a_ma" && p != "traversea_max");
        assert!(Param::new("l2") == "l2" && Param::new("l2") != "traverse.l2");
        let e = Error::not_positive("a_max").of_leg(LegId::Traverse);
        assert_eq!(e.param(), Some(p));
        assert_eq!(e.leg(), Some(LegId::Traverse));
        assert_eq!(e.chain(), None);
        let no_param = Error::Unreachable { chain: 3 };
        assert_eq!((no_param.param(), no_param.chain()), (None, Some(3)));
        assert_eq!(no_param.of_leg(LegId::Lift), no_param);
        let inf = Error::Infeasible {
            limit: Limit::ArmAcceleration,
        };
        assert_eq!(inf.param(), Some(Param::new("qdd_max")));
        assert_eq!(inf.limit(), Some(Limit::ArmAcceleration));
        assert_eq!(inf.of_leg(LegId::Lift), inf);
    }
}
