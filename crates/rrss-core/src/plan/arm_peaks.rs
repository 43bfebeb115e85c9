//! Peak active-arm angular velocity and acceleration along a gate plan,
//! from the analytic inverse kinematics, Jacobian and acceleration map
//! (eq. 4-6), never from differenced angles.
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
//! shortest segment); the tests compare the result with a ten times finer
//! sampling of every piece.

use super::gate::GatePlan;
use crate::error::Limit;
use crate::maximize::golden;
use crate::real::{c, Real};
use crate::robot::Robot;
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

/// Calls `f(t)` for every sample time of `plan` in time order (see the
/// module docs); stops at the first `Err`.
fn for_each_sample<T: Real, E>(
    plan: &GatePlan<T>,
    mut f: impl FnMut(T) -> Result<(), E>,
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
            |x: T| nalgebra::try_convert::<T, f64>(x).map_or(0, |x| x.ceil().min(1e6) as usize);
        let by_share = count(len / total * c(GRID as f64));
        let by_feature = feature_time(plan, (a + b) * c(0.5))
            .map_or(0, |tau| count(len / tau * c(PER_FEATURE as f64)));
        let k = by_share.max(by_feature).max(MIN_PER_PIECE);
        // Both one-sided limits at the piece's ends: at a breakpoint itself
        // a leg that starts there is still at rest, so its right limit
        // (the constant-acceleration law's full acceleration) is only seen
        // just after it.
        let h = len / c(k as f64);
        let edge = len * c(ONE_SIDED);
        f(a + edge)?;
        for i in 1..k {
            f(a + h * c(i as f64))?;
        }
        f(b - edge)?;
    }
    // The end itself, at rest on the place pose.
    f(total)
}

/// A bracket of a local maximum of one chain's |qd| or |qdd|: the chain,
/// the sample times around it, and how high it may reach (the larger
/// linear extrapolation from its ends).
#[derive(Clone, Copy)]
struct Candidate<T> {
    reach: T,
    chain: usize,
    bracket: (T, T),
}

/// One chain's |qd| or |qdd| at a sample, with its time derivative.
#[derive(Clone, Copy)]
struct Sample<T> {
    t: T,
    value: T,
    slope: T,
}

/// The best peak found so far of one quantity: value, chain (1..=4), time.
type Best<T> = (T, u8, T);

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
    let mut best: [Best<T>; 2] = [(T::zero(), 1, T::zero()); 2];
    let mut candidates = [[none; CANDIDATES]; 2];
    // The previous sample of each quantity and chain.
    let mut previous: Option<[[Sample<T>; 4]; 2]> = None;
    let mut violated = None;
    let sampled = for_each_sample(plan, |t| {
        let (s, jerk) = plan.state_with_jerk(t);
        let (j, qddd) = robot.joint_jerk(&s.pose, &s.velocity, &s.acceleration, &jerk)?;
        let mut here = [[Sample {
            t,
            value: T::zero(),
            slope: T::zero(),
        }; 4]; 2];
        for i in 0..4 {
            let sign = |x: T| if x < T::zero() { -T::one() } else { T::one() };
            here[0][i].value = j.qd[i].abs();
            here[0][i].slope = sign(j.qd[i]) * j.qdd[i];
            here[1][i].value = j.qdd[i].abs();
            here[1][i].slope = sign(j.qdd[i]) * qddd[i];
        }
        for (q, here) in here.iter().enumerate() {
            for (i, h) in here.iter().enumerate() {
                if h.value > best[q].0 {
                    best[q] = (h.value, i as u8 + 1, t);
                }
                let Some(before) = previous.map(|p| p[q][i]) else {
                    continue;
                };
                if before.slope > T::zero() && h.slope < T::zero() {
                    let dt = h.t - before.t;
                    let reach = (before.value + before.slope * dt).max(h.value - h.slope * dt);
                    keep_largest(
                        &mut candidates[q],
                        Candidate {
                            reach,
                            chain: i,
                            bracket: (before.t, h.t),
                        },
                    );
                }
            }
        }
        previous = Some(here);
        let maxima = [0, 1].map(|q| best[q]);
        if let Some(found) = violation(limits, &[(maxima[0].0, 0), (maxima[1].0, 0)], t) {
            violated = Some((
                found.0,
                if found.0 == Limit::ArmVelocity {
                    maxima[0].2
                } else {
                    maxima[1].2
                },
            ));
            return Err(Error::Infeasible { limit: found.0 });
        }
        Ok(())
    });
    if let Some((limit, t)) = violated {
        return Ok(Scan::Violated(limit, t));
    }
    sampled?;
    let failure = Cell::new(None);
    for q in 0..2 {
        let floor = best[q].0 * c(0.995);
        for cand in candidates[q] {
            if !(cand.reach >= floor) {
                continue;
            }
            let f = |t: T| {
                let s = plan.state(t);
                match robot.joint_state(&s.pose, &s.velocity, &s.acceleration) {
                    Ok(j) => [j.qd, j.qdd][q][cand.chain].abs(),
                    Err(e) => {
                        failure.set(Some(e));
                        T::zero()
                    }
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
