//! Peak active-arm angular velocity, acceleration and jerk and peak motor
//! torque along a gate plan, from the analytic inverse kinematics, its
//! derivatives (eq. 4-6, [`Robot::joint_jerk`]) and the inverse dynamics
//! ([`Robot::inverse_dynamics`]), never from differenced angles.
//!
//! ## Where the samples go
//! The breakpoints of the legs (segment starts and ends, shifted by each
//! leg's start) cut the plan into pieces inside which every leg is one
//! closed-form segment, so the arm quantities are smooth there; at the
//! breakpoints they may have kinks (and, for the constant-acceleration
//! law, jumps). Every piece is sampled on its own, with the most of
//! * `MIN_PER_PIECE` intervals,
//! * its share of `GRID` intervals over the plan (`ceil(GRID len / T)`),
//! * `PER_FEATURE` intervals per feature time of the segments moving in
//!   it (a quarter period of a harmonic, the duration over the degree of
//!   an acceleration polynomial: [`crate::motion::Segment::feature_time`]),
//!
//! the one-sided limits at both its ends included. So a short leg
//! inside a long plan is sampled as densely as a long one (a fixed grid
//! over the plan once missed the peak of a short lift inside a long
//! traverse: 9.3 rad/s^2 where the true peak was 1,935), and a whole 3-4-5
//! or cycloidal leg in one segment gets samples for each of its bumps.
//!
//! ## Finding the peaks between samples
//! At every sample the arms' angles come with their first three
//! derivatives (analytic, [`Robot::joint_jerk`]), so each chain's `|qd|`
//! and `|qdd|` come with their slopes, `sign(qd) qdd` and
//! `sign(qdd) qddd`. A local maximum between two samples shows as a slope
//! that changes from rising to falling, whatever its height at the
//! samples: such brackets whose linear extrapolation from either end
//! reaches within half a percent of the largest sample are refined by golden-section
//! search. Only two local maxima and a minimum between them within one
//! sample interval could hide (a wiggle shorter than a quarter of the
//! shortest segment). The jerk's and the torque's slopes are one-sided
//! differences over a ten-thousandth of the sample interval (a second
//! evaluation per sample). The tests compare every peak with a ten times
//! finer sampling of every piece (on 3,000 random plans of every law, legs
//! of 0.5 to 2,000 m/s^2, the worst shortfall was 6e-8).

use super::gate::GatePlan;
use crate::error::Limit;
use crate::maximize::golden;
use crate::real::{c, Real};
use crate::robot::{ArmMotion, Robot};
use crate::Error;
use core::cell::Cell;

/// Sampling intervals per plan, shared among its pieces by length.
pub const GRID: usize = 64;
/// Fewest sampling intervals of any piece between two breakpoints.
pub const MIN_PER_PIECE: usize = 2;
/// Sampling intervals per feature time of the moving legs' segments
/// ([`crate::motion::Segment::feature_time`]).
pub const PER_FEATURE: usize = 2;
/// Most breakpoints of a plan: 3 legs of up to 7 segments, plus leg ends.
const MAX_BREAKS: usize = 3 * (crate::motion::segment::MAX_SEGMENTS + 1);
/// Brackets of local maxima kept for refinement, per quantity.
const CANDIDATES: usize = 12;
/// Golden-section steps per refined peak (brackets shrink to 0.618^12 =
/// 0.3 % of two sample intervals).
const REFINE_STEPS: usize = 12;
/// Where a piece's one-sided limits are sampled, as a share of its length
/// after its start and before its end.
const ONE_SIDED: f64 = 1e-9;
/// The step of the one-sided differences that give the jerk's and the
/// torque's slopes, as a share of the sample interval.
const DIFFERENCE_STEP: f64 = 1e-4;

/// Peak arm quantities over a plan: for each, the value, the chain
/// (1..=4) and the time (s).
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
    /// Peak |angular jerk| over all arms (rad/s^3), between the instants
    /// where a law's acceleration jumps (there the jerk is an impulse).
    pub qddd: T,
    /// Chain (1..=4) with the peak angular jerk.
    pub qddd_chain: u8,
    /// Time of the peak angular jerk (s).
    pub qddd_time: T,
    /// Peak |motor torque| over all motors (N m, at the motor shaft).
    pub torque: T,
    /// Chain (1..=4) with the peak motor torque.
    pub torque_chain: u8,
    /// Time of the peak motor torque (s).
    pub torque_time: T,
}

impl<T: Real> ArmPeaks<T> {
    /// Peak motor speed (rad/s): the arm's peak velocity through the gear.
    pub fn motor_speed(&self, robot: &Robot<T>) -> T {
        self.qd * robot.dynamics().motor.gear_ratio
    }

    /// The peak of quantity `q` as (value, chain, time).
    fn peak(&self, q: usize) -> (T, u8, T) {
        match q {
            0 => (self.qd, self.qd_chain, self.qd_time),
            1 => (self.qdd, self.qdd_chain, self.qdd_time),
            2 => (self.qddd, self.qddd_chain, self.qddd_time),
            _ => (self.torque, self.torque_chain, self.torque_time),
        }
    }
}

/// Limits on the arms' angular velocity, acceleration and (optionally)
/// jerk, and on the motors' torque.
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
    /// Largest |angular jerk| of any arm (rad/s^3), if limited.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub qddd_max: Option<T>,
    /// Largest |torque| at any motor shaft (N m), if limited.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub torque_max: Option<T>,
}

impl<T: Real> Default for ArmLimits<T> {
    /// 15 rad/s and 150 rad/s^2, no jerk or torque limit: illustrative
    /// limits for the default robot. On the standard move at 25 m/s^2
    /// (peaks 8.1 rad/s and 125-196 rad/s^2 over k_mix) they make the
    /// constrained rule choose k_mix = 0.78, a gate with rounded corners
    /// near the paper's 0.73.
    fn default() -> Self {
        ArmLimits {
            qd_max: c(15.0),
            qdd_max: c(150.0),
            qddd_max: None,
            torque_max: None,
        }
    }
}

impl<T: Real> ArmLimits<T> {
    /// Checks the limits.
    pub fn validate(&self) -> Result<(), Error> {
        crate::real::positive(self.qd_max, "qd_max")?;
        crate::real::positive(self.qdd_max, "qdd_max")?;
        if let Some(j) = self.qddd_max {
            crate::real::positive(j, "qddd_max")?;
        }
        if let Some(t) = self.torque_max {
            crate::real::positive(t, "torque_max")?;
        }
        Ok(())
    }

    /// The limit of each quantity of a scan, with its name.
    fn of(&self) -> [(Option<T>, Limit); 4] {
        [
            (Some(self.qd_max), Limit::ArmVelocity),
            (Some(self.qdd_max), Limit::ArmAcceleration),
            (self.qddd_max, Limit::ArmJerk),
            (self.torque_max, Limit::MotorTorque),
        ]
    }
}

/// Either the peaks, or the first limit found violated and when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Scan<T> {
    Peaks(ArmPeaks<T>),
    Violated(Limit, T),
}

/// The quantities a scan follows, in the order of [`ArmPeaks::peak`]:
/// |qd|, |qdd|, |qddd| and |motor torque| of each chain, with their
/// slopes: analytic for the first two (qdd and qddd), one-sided
/// differences over `step` (s) to the motion `next` for the others; no
/// slopes without `next`.
fn quantities<T: Real>(
    m: &ArmMotion<T>,
    next: Option<(&ArmMotion<T>, T)>,
) -> [[(T, Option<T>); 4]; 4] {
    let j = &m.joints;
    let sign = |x: T| if x < T::zero() { -T::one() } else { T::one() };
    let slope = |now: T, later: Option<T>| {
        next.and_then(|(_, step)| later.map(|later| (later.abs() - now.abs()) / step))
    };
    let have = next.is_some();
    core::array::from_fn(|i| {
        let n = next.map(|(n, _)| n);
        [
            (j.qd[i].abs(), have.then(|| sign(j.qd[i]) * j.qdd[i])),
            (j.qdd[i].abs(), have.then(|| sign(j.qdd[i]) * m.qddd[i])),
            (m.qddd[i].abs(), slope(m.qddd[i], n.map(|n| n.qddd[i]))),
            (
                m.torques.motor[i].abs(),
                slope(m.torques.motor[i], n.map(|n| n.torques.motor[i])),
            ),
        ]
    })
    .transpose4()
}

/// Transposing a 4x4 array of per-chain quantities.
trait Transpose4<V> {
    fn transpose4(self) -> [[V; 4]; 4];
}

impl<V: Copy> Transpose4<V> for [[V; 4]; 4] {
    fn transpose4(self) -> [[V; 4]; 4] {
        core::array::from_fn(|q| core::array::from_fn(|i| self[i][q]))
    }
}

/// The arms' motion at time `t` of `plan`.
pub(crate) fn motion_at<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    t: T,
) -> Result<ArmMotion<T>, Error> {
    let (s, jerk) = plan.state_with_jerk(t);
    robot.arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)
}

/// The largest of each quantity over the chains at time `t` (values only).
pub(crate) fn arm_maxima<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    t: T,
) -> Result<[T; 4], Error> {
    let q = quantities(&motion_at(robot, plan, t)?, None);
    Ok(q.map(|chains| chains.iter().fold(T::zero(), |m, v| m.max(v.0))))
}

/// Peak arm velocity, acceleration and jerk and motor torque along `plan`.
pub fn arm_peaks<T: Real>(robot: &Robot<T>, plan: &GatePlan<T>) -> Result<ArmPeaks<T>, Error> {
    match scan(robot, plan, None)? {
        Scan::Peaks(p) => Ok(p),
        // Not reached: without limits nothing is violated.
        Scan::Violated(limit, _) => Err(Error::Infeasible { limit }),
    }
}

/// The breakpoints of `plan` strictly inside it, sorted, with 0 and the
/// plan's end: the ends of its pieces; returns how many.
fn piece_ends<T: Real>(plan: &GatePlan<T>) -> ([T; MAX_BREAKS + 2], usize) {
    let total = plan.duration();
    let mut ends = [T::zero(); MAX_BREAKS + 2];
    let mut n = 1;
    plan.for_each_breakpoint(|t| {
        if n <= MAX_BREAKS && t > T::zero() && t < total {
            ends[n] = t;
            n += 1;
        }
    });
    ends[n] = total;
    n += 1;
    ends[..n].sort_unstable_by(|a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
    (ends, n)
}

/// The shortest [`crate::motion::Segment::feature_time`] of the legs moving at time `t`
/// of `plan` (s), or `None` when no leg moves.
fn feature_time<T: Real>(plan: &GatePlan<T>, t: T) -> Option<T> {
    let mut shortest: Option<T> = None;
    for (leg, &start) in plan.legs().legs.iter().zip(plan.starts().iter()) {
        let (u, segments) = (t - start, leg.profile.segments());
        if !(u > T::zero() && u < leg.duration()) {
            continue;
        }
        let Some(i) = segments.iter().rposition(|s| u >= s.start) else {
            continue;
        };
        let end = segments.get(i + 1).map_or(leg.duration(), |n| n.start);
        let tau = segments[i].feature_time(end - segments[i].start);
        shortest = Some(shortest.map_or(tau, |s| s.min(tau)));
    }
    shortest
}

/// Calls `f(t, step)` for every sample time `t` of `plan` in time order
/// (see the module docs), with a small step (s) that stays inside the
/// sample's piece, for a one-sided difference; stops at the first `Err`.
fn for_each_sample<T: Real, E>(
    plan: &GatePlan<T>,
    mut f: impl FnMut(T, T) -> Result<(), E>,
) -> Result<(), E> {
    let total = plan.duration();
    let (ends, n) = piece_ends(plan);
    for w in ends[..n].windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = b - a;
        if !(len > T::zero()) {
            continue;
        }
        let count =
            |x: T| nalgebra::try_convert::<T, f64>(x.ceil()).map_or(0, |x| x.min(1e6) as usize);
        let by_share = count(len / total * c(GRID as f64));
        let by_feature = feature_time(plan, (a + b) * c(0.5))
            .map_or(0, |tau| count(len / tau * c(PER_FEATURE as f64)));
        let k = by_share.max(by_feature).max(MIN_PER_PIECE);
        // Both one-sided limits at the piece's ends: at a breakpoint itself
        // a leg that starts there is still at rest, so its right limit
        // (the constant-acceleration law's full acceleration) is only seen
        // just after it.
        let h = len / c(k as f64);
        let (edge, step) = (len * c(ONE_SIDED), h * c(DIFFERENCE_STEP));
        f(a + edge, step)?;
        for i in 1..k {
            f(a + h * c(i as f64), step)?;
        }
        f(b - edge, -step)?;
    }
    // The end itself, at rest on the place pose.
    f(total, -T::zero())
}

/// A bracket of a local maximum of one chain's quantity: the chain, the
/// sample times around it, and how high it may reach (the larger linear
/// extrapolation from its ends).
#[derive(Clone, Copy)]
struct Candidate<T> {
    reach: T,
    chain: usize,
    bracket: (T, T),
}

/// One chain's quantity at a sample, with its slope (`None` at the end).
#[derive(Clone, Copy)]
struct Sample<T> {
    t: T,
    value: T,
    slope: Option<T>,
}

/// Samples and refines the peaks; with `limits`, stops at the first
/// sample or refined peak above a limit.
pub(crate) fn scan<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    limits: Option<&ArmLimits<T>>,
) -> Result<Scan<T>, Error> {
    let none = Candidate {
        reach: -T::one(),
        chain: 0,
        bracket: (T::zero(), T::zero()),
    };
    let mut best = [(T::zero(), 1u8, T::zero()); 4];
    let mut candidates = [[none; CANDIDATES]; 4];
    // The sample before this one, of each quantity and chain.
    let mut previous: Option<[[Sample<T>; 4]; 4]> = None;
    let bounds = limits.map(ArmLimits::of);
    let mut violated = None;
    let sampled = for_each_sample(plan, |t, step| {
        let now = motion_at(robot, plan, t)?;
        let next = if step != T::zero() {
            Some((motion_at(robot, plan, t + step)?, step))
        } else {
            None
        };
        let values = quantities(&now, next.as_ref().map(|(m, s)| (m, *s)));
        let here = values.map(|chains| chains.map(|(value, slope)| Sample { t, value, slope }));
        for q in 0..4 {
            for i in 0..4 {
                let h = here[q][i];
                if h.value > best[q].0 {
                    best[q] = (h.value, i as u8 + 1, t);
                }
                let Some(before) = previous.map(|w| w[q][i]) else {
                    continue;
                };
                let found = match (before.slope, h.slope) {
                    (Some(d0), Some(d1)) if d0 > T::zero() && d1 < T::zero() => {
                        let dt = h.t - before.t;
                        Some((
                            (before.value + d0 * dt).max(h.value - d1 * dt),
                            (before.t, h.t),
                        ))
                    }
                    _ => None,
                };
                if let Some((reach, bracket)) = found {
                    keep_largest(
                        &mut candidates[q],
                        Candidate {
                            reach,
                            chain: i,
                            bracket,
                        },
                    );
                }
            }
        }
        previous = Some(here);
        if let Some(b) = &bounds {
            if let Some(q) = (0..4).find(|&q| b[q].0.is_some_and(|l| best[q].0 > l)) {
                violated = Some((b[q].1, best[q].2));
                return Err(Error::Infeasible { limit: b[q].1 });
            }
        }
        Ok(())
    });
    if let Some((limit, t)) = violated {
        return Ok(Scan::Violated(limit, t));
    }
    sampled?;
    let failure = Cell::new(None);
    for q in 0..4 {
        // The extrapolation from a bracket's ends bounds its peak (where the
        // quantity is concave): only those that may beat the largest sample.
        let floor = best[q].0 * c(0.995);
        for cand in candidates[q] {
            if !(cand.reach >= floor) || !(cand.bracket.1 > cand.bracket.0) {
                continue;
            }
            let f = |t: T| match motion_at(robot, plan, t) {
                Ok(m) => quantities(&m, None)[q][cand.chain].0,
                Err(e) => {
                    failure.set(Some(e));
                    T::zero()
                }
            };
            let (value, at) = golden(&f, cand.bracket.0, cand.bracket.1, REFINE_STEPS);
            if let Some(e) = failure.get() {
                return Err(e);
            }
            if value > best[q].0 {
                best[q] = (value, cand.chain as u8 + 1, at);
            }
        }
    }
    let out = ArmPeaks {
        qd: best[0].0,
        qd_chain: best[0].1,
        qd_time: best[0].2,
        qdd: best[1].0,
        qdd_chain: best[1].1,
        qdd_time: best[1].2,
        qddd: best[2].0,
        qddd_chain: best[2].1,
        qddd_time: best[2].2,
        torque: best[3].0,
        torque_chain: best[3].1,
        torque_time: best[3].2,
    };
    if let Some(b) = &bounds {
        if let Some(q) = (0..4).find(|&q| b[q].0.is_some_and(|l| out.peak(q).0 > l)) {
            return Ok(Scan::Violated(b[q].1, out.peak(q).2));
        }
    }
    Ok(Scan::Peaks(out))
}

/// Puts `c` among the brackets that reach highest, dropping the lowest.
fn keep_largest<T: Real>(kept: &mut [Candidate<T>; CANDIDATES], c: Candidate<T>) {
    let (mut low, mut at) = (kept[0].reach, 0);
    for (i, k) in kept.iter().enumerate() {
        if k.reach < low {
            (low, at) = (k.reach, i);
        }
    }
    if c.reach > low {
        kept[at] = c;
    }
}

/// The first limit the per-quantity maxima `v` of a sample break, if any.
pub(crate) fn violation<T: Real>(limits: &ArmLimits<T>, v: &[T; 4]) -> Option<Limit> {
    limits
        .of()
        .iter()
        .zip(v)
        .find(|((l, _), &v)| l.is_some_and(|l| v > l))
        .map(|((_, limit), _)| *limit)
}
