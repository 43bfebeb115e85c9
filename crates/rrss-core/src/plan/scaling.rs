//! The fastest feasible acceleration of a gate move for given arm and
//! motor limits.
//!
//! Multiplying every acceleration limit by `lambda` (same laws, same
//! k_mix, no velocity limits) replays the same path with time scaled by
//! `1/sqrt(lambda)`: Cartesian velocities scale by `sqrt(lambda)`,
//! accelerations by `lambda` and jerks by `lambda^(3/2)`. In eq. 5-6,
//! `alpha' = J x'` scales by `sqrt(lambda)`, `alpha'' = J x'' + f(x')`,
//! with `f` quadratic in `x'`, by `lambda`, and the arm jerk by
//! `lambda^(3/2)`. So from one reference plan with peaks `P_qd`, `P_qdd`,
//! `P_qddd`, the kinematic limits allow
//! `lambda = min(qdd_max / P_qdd, (qd_max / P_qd)^2, (qddd_max / P_qddd)^(2/3))`
//! in closed form.
//!
//! ## The motor torque
//! Torque is not a scaled copy: at a point of the path, with
//! `mu = sqrt(lambda)`, the motor torque of a chain is
//! `tau(mu) = mu^2 A + mu V + C + B`: the inertial and velocity-product
//! terms `A` (`lambda` times the reference's), the viscous friction `V`
//! (speed, `mu`), the Coulomb friction `C` (its sign does not change) and
//! the weight `B` (the torque at rest at that pose). From the reference's
//! samples (the sampling of [`mod@super::arm_peaks`]) the first `mu` at which
//! some sample reaches `+-torque_max` is the root of a quadratic; the
//! plan at that scale is then scanned in full and, if the torque peaks
//! above the limit between the samples, the scale is shrunk by bisection
//! to 0.1 %. Where the weight and friction alone exceed the limit no
//! scale helps: that is an error naming `torque_max`.

use super::arm_peaks::{arm_peaks, motion_at, peaks_of, ArmLimits, ArmPeaks};
use super::gate::{GateLegs, GateMove, GatePlan, GateSpec};
use super::sampling::for_each_sample;
use crate::error::{LegId, Limit};
use crate::real::{c, Real};
use crate::robot::Robot;
use crate::Error;
use nalgebra::Vector4;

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
/// the move at `k_mix` keeps `limits` (arm velocity, acceleration and, if
/// set, jerk and motor torque), with the plan it gives and the limit that
/// binds (module docs).
///
/// Legs must not have velocity limits (a cruise does not scale).
pub fn fastest<T: Real>(
    robot: &Robot<T>,
    gate: &GateMove<T>,
    spec: &GateSpec<T>,
    k_mix: T,
    limits: &ArmLimits<T>,
) -> Result<Fastest<T>, Error> {
    let mut found = fastest_within(robot, gate, spec, k_mix, limits)?;
    found.peaks = arm_peaks(robot, &found.plan)?;
    Ok(found)
}

/// [`fastest`] with the peaks of what `limits` bound alone (the others
/// `None`): the same scale, spec, plan and binding limit, and the same
/// values of the peaks it has, bit for bit (a scan follows each quantity
/// on its own), at a fraction of the cost (the unlimited jerk and torque
/// cost a second evaluation per sample and their own refining, about ten
/// times the velocity and acceleration). For a search that compares
/// many candidates by their time ([`super::search::fastest_move`]).
pub(crate) fn fastest_within<T: Real>(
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
    // The reference's peaks of what is limited only (the jerk and the
    // torque cost a second evaluation per sample and their own refining;
    // the torque's scale comes from the samples themselves): the same
    // |qd| and |qdd| peaks, bit for bit, at about half the cost.
    let p = peaks_of(robot, &reference, limits.wants())?;
    // The kinematic limits in closed form (module docs).
    let huge = T::max_value().unwrap_or(T::one());
    let ratio = |limit: T, peak: T| if peak > T::zero() { limit / peak } else { huge };
    let by_vel = ratio(limits.qd_max, p.qd);
    let mut candidates = [
        (ratio(limits.qdd_max, p.qdd), Limit::ArmAcceleration),
        (by_vel * by_vel, Limit::ArmVelocity),
        (huge, Limit::ArmJerk),
        (huge, Limit::MotorTorque),
    ];
    if let Some(j) = limits.qddd_max {
        let jerk = p.qddd.map_or(T::zero(), |j| j.value);
        candidates[2].0 = ratio(j, jerk).powf(c(2.0 / 3.0));
    }
    if let Some(tau) = limits.torque_max {
        candidates[3].0 = torque_scale(robot, &reference, tau)?;
    }
    let (mut scale, mut binding) =
        candidates
            .into_iter()
            .fold(candidates[0], |best, c| if c.0 < best.0 { c } else { best });
    // The closed forms round: a hair less, so that the binding peak is at
    // its limit from below (a peak 2e-15 above a limit is over it).
    scale *= T::one() - T::default_epsilon() * c(64.0);
    if !scale.is_finite() || !(scale > T::zero()) || scale >= huge {
        return Err(Error::out_of_range(
            "a_max",
            "cannot be scaled: the move does not load the arms (no finite scale)",
        ));
    }
    let at = |scale: T| -> Result<Scaled<T>, Error> {
        let spec = spec.scaled(scale);
        let plan = GatePlan::new(GateLegs::plan(gate, &spec)?, k_mix)?;
        Ok((spec, plan, peaks_of(robot, &plan, limits.wants())?))
    };
    let (mut spec, mut plan, mut peaks) = at(scale)?;
    // The scaled plan's own scan may find a kinematic peak above its limit
    // where the reference's was below it (in f32 the refined arm jerk of
    // the standard move moved by 3 % with the plan's times): shrink by
    // the peak's power of the scale (qd ~ s^1/2, qdd ~ s, qddd ~ s^3/2)
    // until the plan's own peaks keep every limit.
    let shortfall = |p: &ArmPeaks<T>| {
        let jerk = match (limits.qddd_max, p.qddd) {
            (Some(j), Some(pj)) if pj.value > j => ratio(j, pj.value).powf(c(2.0 / 3.0)),
            _ => T::one(),
        };
        [
            (
                ratio(limits.qdd_max, p.qdd).min(T::one()),
                Limit::ArmAcceleration,
            ),
            (
                ratio(limits.qd_max, p.qd).min(T::one()).powi(2),
                Limit::ArmVelocity,
            ),
            (jerk, Limit::ArmJerk),
        ]
        .into_iter()
        .fold((T::one(), Limit::ArmAcceleration), |best, c| {
            if c.0 < best.0 {
                c
            } else {
                best
            }
        })
    };
    for _ in 0..SHRINKS {
        let (f, limit) = shortfall(&peaks);
        if !(f < T::one()) {
            break;
        }
        scale *= f * (T::one() - T::default_epsilon() * c(64.0));
        binding = limit;
        (spec, plan, peaks) = at(scale)?;
    }
    if let Some(limit) = limits.exceeded(&peaks).find(|&l| l != Limit::MotorTorque) {
        return Err(Error::Infeasible { limit });
    }
    let torque = |p: &ArmPeaks<T>| p.torque.map_or(T::zero(), |t| t.value);
    if let Some(tau) = limits.torque_max {
        // The torque may peak between the reference's samples: shrink by
        // 1 % until it keeps the limit, then bisect to 0.1 %.
        if torque(&peaks) > tau {
            let (mut lo, mut hi) = (scale, scale);
            for _ in 0..40 {
                lo *= c(0.99);
                (spec, plan, peaks) = at(lo)?;
                if torque(&peaks) <= tau {
                    break;
                }
                hi = lo;
            }
            if torque(&peaks) > tau {
                return Err(Error::Infeasible {
                    limit: Limit::MotorTorque,
                });
            }
            while hi > lo * c(1.001) {
                let mid = (lo * hi).sqrt();
                let (s, pl, pk) = at(mid)?;
                if torque(&pk) <= tau {
                    (lo, spec, plan, peaks) = (mid, s, pl, pk);
                } else {
                    hi = mid;
                }
            }
            scale = lo;
            binding = Limit::MotorTorque;
        }
    }
    Ok(Fastest {
        scale,
        spec,
        plan,
        peaks,
        binding,
    })
}

/// Most times [`fastest`] shrinks its closed-form scale for a peak of
/// the scaled plan above its limit.
const SHRINKS: usize = 8;

/// A spec scaled, its plan and the plan's peaks.
type Scaled<T> = (GateSpec<T>, GatePlan<T>, ArmPeaks<T>);

/// The largest scale of the reference plan's accelerations at which no
/// sample's motor torque reaches `limit` (N m): the smallest first
/// crossing over the samples and chains (module docs).
fn torque_scale<T: Real>(robot: &Robot<T>, reference: &GatePlan<T>, limit: T) -> Result<T, Error> {
    let motor = robot.dynamics().motor;
    let zero = Vector4::zeros();
    let mut mu = T::max_value().unwrap_or(T::one());
    let mut held = true;
    for_each_sample(reference, |t, _, _| -> Result<(), Error> {
        let m = motion_at(robot, reference, t)?;
        let rest = robot
            .inverse_dynamics(&reference.pose(t), &zero, &zero)?
            .motor;
        for i in 0..4 {
            let speed = m.torques.motor_speed[i];
            let viscous = motor.viscous * speed;
            let coulomb = if speed > T::zero() {
                motor.coulomb
            } else if speed < T::zero() {
                -motor.coulomb
            } else {
                T::zero()
            };
            let steady = rest[i] + coulomb;
            held &= steady.abs() <= limit;
            let inertial = m.torques.motor[i] - viscous - steady;
            for target in [limit, -limit] {
                if let Some(root) = first_root(inertial, viscous, steady - target) {
                    mu = mu.min(root);
                }
            }
        }
        Ok(())
    })?;
    if !held {
        return Err(Error::out_of_range(
            "torque_max",
            "is below the torque that holds the robot against gravity and friction on this path",
        ));
    }
    Ok(mu * mu)
}

/// The smallest positive root of `a x^2 + b x + c0`, if any.
fn first_root<T: Real>(a: T, b: T, c0: T) -> Option<T> {
    let zero = T::zero();
    let roots = if a == zero {
        [(b != zero).then(|| -c0 / b), None]
    } else {
        let disc = b * b - c::<T>(4.0) * a * c0;
        if disc < zero {
            [None, None]
        } else {
            // The stable pair: q = -(b + sign(b) sqrt(disc)) / 2, roots
            // q / a and c0 / q.
            let r = disc.sqrt();
            let q = -(b + if b < zero { -r } else { r }) * c(0.5);
            [Some(q / a), (q != zero).then(|| c0 / q)]
        }
    };
    roots
        .into_iter()
        .flatten()
        .filter(|&x| x > zero && x.is_finite())
        .reduce(|m, x| m.min(x))
}
