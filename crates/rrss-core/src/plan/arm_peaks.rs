//! Peak active-arm angular velocity and acceleration along a gate plan,
//! from the analytic inverse kinematics, Jacobian and acceleration map
//! (eq. 4-6), never from differenced angles.
//!
//! The plan is sampled on a uniform grid of [`GRID`] intervals merged
//! with every breakpoint of the legs (where joint accelerations have
//! kinks), and every local maximum of the samples within 10 % of the
//! largest is refined by golden-section search. The tests compare the
//! result with a ten times finer uniform sampling.

use super::gate::GatePlan;
use crate::error::Limit;
use crate::maximize::golden;
use crate::real::{c, Real};
use crate::robot::Robot;
use crate::Error;
use core::cell::Cell;

/// Uniform sampling intervals per plan.
pub const GRID: usize = 64;
/// Most breakpoints of a plan: 3 legs of up to 7 segments, plus leg ends.
const MAX_BREAKS: usize = 3 * (crate::motion::segment::MAX_SEGMENTS + 1);
const MAX_SAMPLES: usize = GRID + 1 + MAX_BREAKS;
/// Golden-section steps per refined peak (brackets shrink to 0.618^12 =
/// 0.3 % of two sample intervals).
const REFINE_STEPS: usize = 12;

/// Peak arm quantities over a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPeaks<T> {
    /// Peak |angular velocity| over all arms (rad/s).
    pub qd: T,
    /// Chain (1..=4) with the peak angular velocity.
    pub qd_chain: u8,
    /// Time of the peak angular velocity (s).
    pub qd_time: T,
    /// Peak |angular acceleration| over all arms (rad/s^2).
    pub qdd: T,
    /// Chain (1..=4) with the peak angular acceleration.
    pub qdd_chain: u8,
    /// Time of the peak angular acceleration (s).
    pub qdd_time: T,
}

/// Limits on the arms' angular velocity and acceleration.
///
/// With the `serde` feature it is a table of its fields; missing fields
/// take the default's values, unknown fields are errors. Values are not
/// checked on the way in: call [`ArmLimits::validate`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct ArmLimits<T> {
    /// Largest |angular velocity| of any arm (rad/s).
    pub qd_max: T,
    /// Largest |angular acceleration| of any arm (rad/s^2).
    pub qdd_max: T,
}

impl<T: Real> Default for ArmLimits<T> {
    /// 15 rad/s and 150 rad/s^2: illustrative limits for the default robot.
    /// On the standard move at 25 m/s^2 (peaks 8.1 rad/s and 125-196
    /// rad/s^2 over k_mix) they make the constrained rule choose
    /// k_mix = 0.78, a gate with rounded corners near the paper's 0.73.
    fn default() -> Self {
        ArmLimits {
            qd_max: c(15.0),
            qdd_max: c(150.0),
        }
    }
}

impl<T: Real> ArmLimits<T> {
    /// Checks the limits.
    pub fn validate(&self) -> Result<(), Error> {
        crate::real::positive(self.qd_max, "qd_max")?;
        crate::real::positive(self.qdd_max, "qdd_max")?;
        Ok(())
    }
}

/// Either the peaks, or the first limit found violated and when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Scan<T> {
    Peaks(ArmPeaks<T>),
    Violated(Limit, T),
}

/// |qd| and |qdd| maxima over the chains at time `t`, with their chains.
pub(crate) fn arm_maxima<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    t: T,
) -> Result<[(T, u8); 2], Error> {
    let s = plan.state(t);
    let j = robot.joint_state(&s.pose, &s.velocity, &s.acceleration)?;
    let mut out = [(T::zero(), 1u8); 2];
    for i in 0..4 {
        let (v, a) = (j.qd[i].abs(), j.qdd[i].abs());
        if v > out[0].0 {
            out[0] = (v, i as u8 + 1);
        }
        if a > out[1].0 {
            out[1] = (a, i as u8 + 1);
        }
    }
    Ok(out)
}

/// Peak arm velocity and acceleration along `plan`.
pub fn arm_peaks<T: Real>(robot: &Robot<T>, plan: &GatePlan<T>) -> Result<ArmPeaks<T>, Error> {
    match scan(robot, plan, None)? {
        Scan::Peaks(p) => Ok(p),
        // Not reached: without limits nothing is violated.
        Scan::Violated(limit, _) => Err(Error::Infeasible { limit }),
    }
}

/// Sorted sample times: the uniform grid merged with the breakpoints.
fn sample_times<T: Real>(plan: &GatePlan<T>) -> ([T; MAX_SAMPLES], usize) {
    let total = plan.duration();
    let mut breaks = [T::zero(); MAX_BREAKS];
    let mut nb = 0;
    plan.for_each_breakpoint(|t| {
        if nb < MAX_BREAKS && t > T::zero() && t < total {
            breaks[nb] = t;
            nb += 1;
        }
    });
    let breaks = &mut breaks[..nb];
    breaks.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
    let mut times = [T::zero(); MAX_SAMPLES];
    let (mut n, mut bi) = (0, 0);
    let h = total / c(GRID as f64);
    for i in 0..=GRID {
        let t = if i == GRID { total } else { h * c(i as f64) };
        while bi < breaks.len() && breaks[bi] < t {
            times[n] = breaks[bi];
            n += 1;
            bi += 1;
        }
        times[n] = t;
        n += 1;
    }
    (times, n)
}

/// Samples and refines the peaks; with `limits`, stops at the first
/// sample or refined peak above a limit.
pub(crate) fn scan<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    limits: Option<&ArmLimits<T>>,
) -> Result<Scan<T>, Error> {
    let (times, n) = sample_times(plan);
    let times = &times[..n];
    let mut values = [[(T::zero(), 1u8); 2]; MAX_SAMPLES];
    for (i, &t) in times.iter().enumerate() {
        values[i] = arm_maxima(robot, plan, t)?;
        if let Some(v) = violation(limits, &values[i], t) {
            return Ok(Scan::Violated(v.0, v.1));
        }
    }
    let values = &values[..n];
    let mut peaks = [(T::zero(), 1u8, T::zero()); 2];
    let failure = Cell::new(None);
    for (q, peak) in peaks.iter_mut().enumerate() {
        let best = values.iter().fold(T::zero(), |m, v| m.max(v[q].0));
        for i in 0..n {
            let v = values[i][q];
            if v.0 > peak.0 {
                *peak = (v.0, v.1, times[i]);
            }
            let left = if i > 0 { values[i - 1][q].0 } else { T::zero() };
            let right = values.get(i + 1).map_or(T::zero(), |r| r[q].0);
            if i == 0 || i + 1 == n || v.0 < left || v.0 < right || v.0 < best * c(0.9) {
                continue;
            }
            let f = |t: T| match arm_maxima(robot, plan, t) {
                Ok(m) => m[q].0,
                Err(e) => {
                    failure.set(Some(e));
                    T::zero()
                }
            };
            let (value, at) = golden(&f, times[i - 1], times[i + 1], REFINE_STEPS);
            if let Some(e) = failure.get() {
                return Err(e);
            }
            if value > peak.0 {
                // Re-evaluate at the argmax for its chain.
                *peak = (value, arm_maxima(robot, plan, at)?[q].1, at);
            }
        }
    }
    let out = ArmPeaks {
        qd: peaks[0].0,
        qd_chain: peaks[0].1,
        qd_time: peaks[0].2,
        qdd: peaks[1].0,
        qdd_chain: peaks[1].1,
        qdd_time: peaks[1].2,
    };
    if let Some(l) = limits {
        if out.qd > l.qd_max {
            return Ok(Scan::Violated(Limit::ArmVelocity, out.qd_time));
        }
        if out.qdd > l.qdd_max {
            return Ok(Scan::Violated(Limit::ArmAcceleration, out.qdd_time));
        }
    }
    Ok(Scan::Peaks(out))
}

/// The limit a sample breaks, if any.
pub(crate) fn violation<T: Real>(
    limits: Option<&ArmLimits<T>>,
    v: &[(T, u8); 2],
    t: T,
) -> Option<(Limit, T)> {
    let l = limits?;
    if v[0].0 > l.qd_max {
        Some((Limit::ArmVelocity, t))
    } else if v[1].0 > l.qdd_max {
        Some((Limit::ArmAcceleration, t))
    } else {
        None
    }
}
