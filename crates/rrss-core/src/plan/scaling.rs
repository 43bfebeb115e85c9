//! The fastest feasible acceleration of a gate move for given arm limits.
//!
//! Multiplying every acceleration limit by `lambda` (same laws, same
//! k_mix, no velocity limits) replays the same path with time scaled by
//! `1/sqrt(lambda)`: Cartesian velocities scale by `sqrt(lambda)` and
//! accelerations by `lambda`. In eq. 5-6, `alpha' = J x'` scales by
//! `sqrt(lambda)` and `alpha'' = J x'' + f(x')`, with `f` quadratic in
//! `x'`, by `lambda`. So from one reference plan with peaks `P_qd`,
//! `P_qdd`, the largest scale is
//! `lambda = min(qdd_max / P_qdd, (qd_max / P_qd)^2)`, in closed form.

use super::arm_peaks::{arm_peaks, ArmLimits, ArmPeaks};
use super::gate::{GateLegs, GateMove, GatePlan, GateSpec};
use crate::error::{LegId, Limit};
use crate::real::Real;
use crate::robot::Robot;
use crate::Error;

/// The result of [`fastest`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fastest<T> {
    /// Factor applied to every acceleration limit of the spec.
    pub scale: T,
    /// The scaled spec.
    pub spec: GateSpec<T>,
    /// The plan at the scaled spec and the same k_mix.
    pub plan: GatePlan<T>,
    /// Its arm peaks (one of them at its limit).
    pub peaks: ArmPeaks<T>,
    /// The limit that binds.
    pub binding: Limit,
}

/// Largest common scale of the acceleration limits of `spec` for which
/// the move at `k_mix` keeps `limits`, with the plan it gives.
///
/// Legs must not have velocity limits (a cruise does not scale).
pub fn fastest<T: Real>(
    robot: &Robot<T>,
    gate: &GateMove<T>,
    spec: &GateSpec<T>,
    k_mix: T,
    limits: &ArmLimits<T>,
) -> Result<Fastest<T>, Error> {
    limits.validate()?;
    const NO_CRUISE: &str =
        "is not allowed: the fastest-feasible scaling needs legs without velocity limits";
    if let Some(leg) = LegId::ALL
        .into_iter()
        .find(|&l| spec.leg(l).v_max.is_some())
    {
        return Err(Error::out_of_range("v_max", NO_CRUISE).of_leg(leg));
    }
    if spec.rotation_v_max.is_some() {
        return Err(Error::out_of_range("rotation_v_max", NO_CRUISE));
    }
    let reference = GatePlan::new(GateLegs::plan(gate, spec)?, k_mix)?;
    let p = arm_peaks(robot, &reference)?;
    let by_acc = if p.qdd > T::zero() {
        limits.qdd_max / p.qdd
    } else {
        T::max_value().unwrap_or(T::one())
    };
    let ratio = if p.qd > T::zero() {
        limits.qd_max / p.qd
    } else {
        T::max_value().unwrap_or(T::one())
    };
    let by_vel = ratio * ratio;
    let (scale, binding) = if by_acc <= by_vel {
        (by_acc, Limit::ArmAcceleration)
    } else {
        (by_vel, Limit::ArmVelocity)
    };
    if !scale.is_finite() || !(scale > T::zero()) {
        return Err(Error::out_of_range(
            "a_max",
            "cannot be scaled: the move does not load the arms (no finite scale)",
        ));
    }
    let spec = spec.scaled(scale);
    let plan = GatePlan::new(GateLegs::plan(gate, &spec)?, k_mix)?;
    let peaks = arm_peaks(robot, &plan)?;
    Ok(Fastest {
        scale,
        spec,
        plan,
        peaks,
        binding,
    })
}
