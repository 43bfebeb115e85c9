//! Choosing the overlap ratio k_mix (paper section 4, eq. 21-25, Fig. 8-9).
//!
//! Every rule works on the grid `k_min, k_min + dk, ..., 1` (the last
//! point is exactly 1), with `k_min` the lower bound of eq. 19.
//!
//! * [`KMix::Constrained`] (the default; not in the paper): the smallest
//!   grid k_mix, hence the shortest move, whose arm velocity and
//!   acceleration peaks stay within limits and, optionally, whose path
//!   stays above a clearance height away from the pick and place points.
//! * [`KMix::Entropy`]: the paper's entropy-weight method, reading its
//!   composite index as a score to maximize. Eq. 21-22 normalize both
//!   criteria so that 1 is best (the shortest time, the lowest peak), so
//!   the best compromise is the largest index.
//! * [`KMix::EntropyLiteral`]: the paper's printed rule, the smallest
//!   composite index, which by the same normalization is the worst
//!   compromise; kept to reproduce the paper (docs/paper-errata.md).
//! * [`KMix::Fixed`]: a given value.

use super::arm_peaks::{
    arm_quantities, maxima, peaks_of, scan, violation, ArmLimits, ArmPeaks, Quantities, Scan,
    Wants, SLOPE_STEPS, SLOPE_TOLERANCE,
};
use super::gate::{GateLegs, GatePlan};
use super::sampling::GRID;
use crate::error::Limit;
use crate::maximize::{golden, slope_peak, Sloped};
use crate::real::{c, finite, positive, Real};
use crate::robot::Robot;
use crate::Error;

/// The paper's grid step, 0.01.
pub const DEFAULT_DK: f64 = 0.01;
/// Most grid points a sweep may have.
pub const MAX_GRID: usize = 100_001;

/// An obstacle: outside a horizontal radius around the pick and the
/// place point the end effector must stay at or above `z_min`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Clearance<T> {
    /// Lowest allowed height in the guarded region (m, absolute z).
    pub z_min: T,
    /// Horizontal distance from the pick and from the place point inside
    /// which the height is free (m, >= 0).
    pub radius: T,
}

/// Limits of the constrained k_mix rule.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct Constraints<T> {
    /// Arm velocity and acceleration limits.
    pub arms: ArmLimits<T>,
    /// Optional obstacle clearance.
    pub clearance: Option<Clearance<T>>,
}

/// How to choose k_mix: a rule ([`KMixRule`]) with its data.
///
/// With the `serde` feature the variants are named by
/// [`KMixRule::NAMES`]: `"entropy"`, `"entropy-literal"`,
/// `{ fixed = 0.73 }`, `{ constrained = { arms = .., clearance = .. } }`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        rename_all = "kebab-case",
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub enum KMix<T> {
    /// Use this value (checked against the lower bound).
    Fixed(T),
    /// Smallest grid value that keeps the constraints.
    Constrained(Constraints<T>),
    /// Entropy-weight method, best compromise (largest composite index).
    Entropy,
    /// Entropy-weight method as printed in the paper (smallest index).
    EntropyLiteral,
}

impl<T> KMix<T> {
    /// The rule, without its data.
    pub fn rule(&self) -> KMixRule {
        match self {
            KMix::Fixed(_) => KMixRule::Fixed,
            KMix::Constrained(_) => KMixRule::Constrained,
            KMix::Entropy => KMixRule::Entropy,
            KMix::EntropyLiteral => KMixRule::EntropyLiteral,
        }
    }
}

/// The k_mix rules by name, the names users type: `"constrained"`,
/// `"entropy"`, `"entropy-literal"` and `"fixed"` ([`KMixRule::NAMES`],
/// also the serde names of [`KMix`] and of this type).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum KMixRule {
    /// [`KMix::Constrained`], the default.
    Constrained,
    /// [`KMix::Entropy`].
    Entropy,
    /// [`KMix::EntropyLiteral`].
    EntropyLiteral,
    /// [`KMix::Fixed`].
    Fixed,
}

impl KMixRule {
    /// Every rule, the default first.
    pub const ALL: [KMixRule; 4] = [
        KMixRule::Constrained,
        KMixRule::Entropy,
        KMixRule::EntropyLiteral,
        KMixRule::Fixed,
    ];
    /// Their names, in the order of [`KMixRule::ALL`].
    pub const NAMES: [&'static str; 4] = [
        KMixRule::Constrained.name(),
        KMixRule::Entropy.name(),
        KMixRule::EntropyLiteral.name(),
        KMixRule::Fixed.name(),
    ];

    /// The rule's name.
    pub const fn name(self) -> &'static str {
        match self {
            KMixRule::Constrained => "constrained",
            KMixRule::Entropy => "entropy",
            KMixRule::EntropyLiteral => "entropy-literal",
            KMixRule::Fixed => "fixed",
        }
    }

    /// The rule of a name in [`KMixRule::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }

    /// True for the rules that choose k_mix themselves (all but
    /// [`KMixRule::Fixed`], which needs the value).
    pub const fn chooses(self) -> bool {
        !matches!(self, KMixRule::Fixed)
    }
}

/// One point of a k_mix sweep. `Default` is all zeros, to fill a buffer
/// for [`sweep`] or [`select`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SweepRow<T> {
    /// The overlap ratio.
    pub k_mix: T,
    /// Total time T_sum (s).
    pub duration: T,
    /// Peak arm angular velocity (rad/s).
    pub peak_qd: T,
    /// Peak arm angular acceleration (rad/s^2).
    pub peak_qdd: T,
    /// Composite entropy-weight index M_i of eq. 25 (larger is better).
    pub score: T,
}

/// A chosen k_mix with its plan and peaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Selection<T> {
    /// The overlapped plan.
    pub plan: GatePlan<T>,
    /// The arm peaks the rule looked at: the velocity and acceleration,
    /// and under [`KMix::Constrained`] the jerk and the motor torque
    /// where they are limited (the others `None`; [`arm_peaks`](fn@super::arm_peaks) gives
    /// them all, at about ten times the cost of these two).
    pub peaks: ArmPeaks<T>,
}

/// The k_mix grid of a set of legs.
#[derive(Clone, Copy, Debug)]
struct Grid<T> {
    k_min: T,
    dk: T,
    len: usize,
}

impl<T: Real> Grid<T> {
    fn new(legs: &GateLegs<T>, dk: T) -> Result<Self, Error> {
        let dk = positive(dk, "dk")?;
        if dk > T::one() {
            return Err(Error::out_of_range("dk", "must not exceed 1"));
        }
        let k_min = legs.k_mix_min();
        let steps = ((T::one() - k_min) / dk + c(1e-9)).floor();
        let steps = nalgebra::try_convert::<T, f64>(steps).unwrap_or(f64::INFINITY);
        let too_many = || Error::out_of_range("dk", "is too small: more than 100001 grid points");
        // `steps` intervals of dk from k_min, and 1 itself if the last
        // one falls short of it: the points, at most MAX_GRID of them.
        if !(steps < MAX_GRID as f64) {
            return Err(too_many());
        }
        let mut len = steps as usize + 1;
        if k_min + dk * c(steps) < T::one() - dk * c(1e-6) {
            len += 1;
        }
        if len > MAX_GRID {
            return Err(too_many());
        }
        Ok(Grid { k_min, dk, len })
    }

    fn k(&self, i: usize) -> T {
        if i + 1 >= self.len {
            T::one()
        } else {
            self.k_min + self.dk * c(i as f64)
        }
    }
}

/// Number of grid points (rows) a sweep of `legs` with step `dk` fills.
pub fn grid_len<T: Real>(legs: &GateLegs<T>, dk: T) -> Result<usize, Error> {
    Ok(Grid::new(legs, dk)?.len)
}

/// Sweeps k_mix over the grid, filling `rows[..n]` with time, arm peaks
/// and the entropy-weight score; returns `n`.
pub fn sweep<T: Real>(
    robot: &Robot<T>,
    legs: &GateLegs<T>,
    dk: T,
    rows: &mut [SweepRow<T>],
) -> Result<usize, Error> {
    let n = grid_len(legs, dk)?;
    let rows = rows
        .get_mut(..n)
        .ok_or(Error::BufferTooSmall { needed: n })?;
    sweep_points(robot, legs, dk, 0, rows)?;
    entropy_scores(rows);
    Ok(n)
}

/// Grid points `first, first + 1, ..` of [`sweep`] into `rows`, as many
/// as it is long: k_mix, duration and arm peaks, the score left 0. A
/// sweep in pieces (a caller that must stay responsive between them),
/// finished by [`entropy_scores`] over all the rows. Asking past the end
/// of the grid is [`Error::OutOfRange`] on `first`.
pub fn sweep_points<T: Real>(
    robot: &Robot<T>,
    legs: &GateLegs<T>,
    dk: T,
    first: usize,
    rows: &mut [SweepRow<T>],
) -> Result<(), Error> {
    let grid = Grid::new(legs, dk)?;
    if first.saturating_add(rows.len()) > grid.len {
        let why = "is past the end: the grid has fewer points";
        return Err(Error::out_of_range("first", why));
    }
    for (i, row) in rows.iter_mut().enumerate() {
        let plan = GatePlan::new(*legs, grid.k(first + i))?;
        // A row needs the velocity and acceleration peaks only.
        let p = peaks_of(robot, &plan, Wants::MOTION)?;
        *row = SweepRow {
            k_mix: plan.k_mix(),
            duration: plan.duration(),
            peak_qd: p.qd,
            peak_qdd: p.qdd,
            score: T::zero(),
        };
    }
    Ok(())
}

/// The row of a scored sweep that an entropy rule chooses: the largest
/// score for [`KMix::Entropy`], the smallest for [`KMix::EntropyLiteral`]
/// (the first of equal ones); `None` for the other rules or no rows.
pub fn entropy_choice<T: Real>(rule: &KMix<T>, rows: &[SweepRow<T>]) -> Option<usize> {
    let better = |a: T, b: T| match rule {
        KMix::Entropy => a > b,
        _ => a < b,
    };
    if !matches!(rule, KMix::Entropy | KMix::EntropyLiteral) || rows.is_empty() {
        return None;
    }
    let mut best = 0;
    for (i, r) in rows.iter().enumerate() {
        if better(r.score, rows[best].score) {
            best = i;
        }
    }
    Some(best)
}

/// Fills the composite index of eq. 21-25 into `rows` from their
/// durations and peak arm accelerations.
///
/// Both criteria are normalized to `(max - x) / (max - min)` (1 best,
/// eq. 21-22), turned into shares `f_ij = P_ij / sum_i P_ij`, weighted by
/// `w_j = (1 - H_j) / (2 - H_1 - H_2)` with the entropies
/// `H_j = -sum_i f_ij ln f_ij / ln n` (eq. 23-24; `0 ln 0 = 0`), and
/// summed, `M_i = sum_j w_j f_ij` (eq. 25). A criterion that does not
/// vary carries no information: its shares are uniform and its weight 0.
pub fn entropy_scores<T: Real>(rows: &mut [SweepRow<T>]) {
    let n = rows.len();
    if n < 2 {
        for r in rows.iter_mut() {
            r.score = T::one();
        }
        return;
    }
    let criteria: [fn(&SweepRow<T>) -> T; 2] = [|r| r.peak_qdd, |r| r.duration];
    let ln_n = c::<T>(n as f64).ln();
    let mut weights = [T::zero(); 2];
    let mut sums = [T::zero(); 2];
    let mut ranges = [(T::zero(), T::zero()); 2];
    for (j, crit) in criteria.iter().enumerate() {
        let (lo, hi) = rows
            .iter()
            .fold((crit(&rows[0]), crit(&rows[0])), |(lo, hi), r| {
                (lo.min(crit(r)), hi.max(crit(r)))
            });
        ranges[j] = (lo, hi);
        let norm = |r: &SweepRow<T>| {
            if hi > lo {
                (hi - crit(r)) / (hi - lo)
            } else {
                T::one()
            }
        };
        sums[j] = rows.iter().fold(T::zero(), |s, r| s + norm(r));
        let mut h = T::zero();
        for r in rows.iter() {
            let f = norm(r) / sums[j];
            if f > T::zero() {
                h -= f * f.ln();
            }
        }
        weights[j] = T::one() - h / ln_n;
    }
    let total = weights[0] + weights[1];
    let w = if total > T::zero() {
        [weights[0] / total, weights[1] / total]
    } else {
        [c(0.5), c(0.5)]
    };
    for r in rows.iter_mut() {
        let mut m = T::zero();
        for (j, crit) in criteria.iter().enumerate() {
            let (lo, hi) = ranges[j];
            let p = if hi > lo {
                (hi - crit(r)) / (hi - lo)
            } else {
                T::one()
            };
            m += w[j] * p / sums[j];
        }
        r.score = m;
    }
}

/// Lowest height (m) of the end effector inside the guarded region of
/// `clearance` (farther than `radius` horizontally from both the pick
/// and the place point), or `None` when the region is empty.
///
/// Exact, not sampled: the traverse moves monotonically along a straight
/// line, so the region is one time window `[t_a, t_b]`; the height rises
/// during the lift, holds, and falls during the descent, which starts
/// after the lift has ended (eq. 18), so its minimum over the window is
/// at one of the two ends. The ends are found by bisection on the
/// traverse profile.
pub fn clearance_z<T: Real>(plan: &GatePlan<T>, clearance: &Clearance<T>) -> Option<T> {
    let (u_a, u_b) = guarded_window(plan.legs(), clearance)?;
    let t21 = plan.starts()[1];
    Some(plan.pose(t21 + u_a).z.min(plan.pose(t21 + u_b).z))
}

/// Times into the traverse at which the horizontal distance from the
/// pick reaches `radius` and the distance to the place falls to it.
fn guarded_window<T: Real>(legs: &GateLegs<T>, clearance: &Clearance<T>) -> Option<(T, T)> {
    let leg = &legs.legs[1];
    let rate = leg.direction.xy().norm();
    let total = leg.profile.distance() * rate;
    if !(total > clearance.radius + clearance.radius) {
        return None;
    }
    let time_at = |dist: T| {
        let (mut lo, mut hi) = (T::zero(), leg.duration());
        for _ in 0..60 {
            let mid = (lo + hi) / c(2.0);
            if leg.profile.state(mid).s * rate < dist {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (lo + hi) / c(2.0)
    };
    Some((time_at(clearance.radius), time_at(total - clearance.radius)))
}

impl<T: Real> Constraints<T> {
    /// Checks the limits.
    pub fn validate(&self) -> Result<(), Error> {
        self.arms.validate()?;
        if let Some(cl) = &self.clearance {
            finite(cl.z_min, "z_min")?;
            crate::real::non_negative(cl.radius, "radius")?;
        }
        Ok(())
    }
}

/// The smallest grid k_mix that keeps `constraints` (see [`KMix::Constrained`]).
///
/// Grid points are tried from the lower bound up, so the first feasible
/// one is the shortest move and the point one step below violates a
/// limit. The clearance is checked exactly; the arm limits by
/// [`arm_peaks`](fn@super::arm_peaks). A rejected point remembers when
/// (relative to its nearest corner) and which limit it broke, and the next
/// point is tried there first: at that instant (the joint state alone,
/// then with the jerk), then by a short search for the peak around it
/// along the slope (`violated_near`), so that infeasible points usually
/// cost one to five arm evaluations instead of a scan (on the standard
/// move 292 evaluations in all, 77 of them joint states alone and 142 the
/// scan that accepts 0.77; 604 with the instant alone). Only a violation
/// actually found rejects a point and only the full scan accepts one: the
/// choice is that of scanning every point, except that a point whose true
/// peak exceeds its limit by less than the scan's error (which the scan
/// would pass) may be rejected. Points whose path leaves the workspace count as infeasible;
/// if none is feasible the error names the limit (or the kinematic
/// failure) at k_mix = 1.
pub fn constrained<T: Real>(
    robot: &Robot<T>,
    legs: &GateLegs<T>,
    constraints: &Constraints<T>,
    dk: T,
) -> Result<Selection<T>, Error> {
    constraints.validate()?;
    let grid = Grid::new(legs, dk)?;
    let limits = &constraints.arms;
    let window = constraints
        .clearance
        .map(|cl| (cl, guarded_window(legs, &cl)));
    let mut last = Error::Infeasible {
        limit: Limit::Clearance,
    };
    let mut witness: Option<(usize, T, Limit)> = None;
    let mut plan = GatePlan::new(*legs, grid.k(0))?;
    for i in 0..grid.len {
        plan.set_k_mix(grid.k(i))?;
        if let Some((cl, win)) = &window {
            let z = match win {
                Some((ua, ub)) => {
                    let t21 = plan.starts()[1];
                    plan.pose(t21 + *ua).z.min(plan.pose(t21 + *ub).z)
                }
                None => cl.z_min,
            };
            if z < cl.z_min {
                last = Error::Infeasible {
                    limit: Limit::Clearance,
                };
                continue;
            }
        }
        if let Some((corner, offset, limit)) = witness {
            let t = plan.starts()[corner] + offset;
            if let Some((limit, at)) = violated_near(robot, &plan, limits, t, limit) {
                last = Error::Infeasible { limit };
                witness = Some((corner, at - plan.starts()[corner], limit));
                continue;
            }
        }
        match scan(robot, &plan, Some(limits), limits.wants()) {
            Ok(Scan::Peaks(peaks, _)) => return Ok(Selection { plan, peaks }),
            Ok(Scan::Violated(limit, t)) => {
                last = Error::Infeasible { limit };
                let [_, t21, t32] = plan.starts();
                let corner = if (t - t21).abs() <= (t - t32).abs() {
                    1
                } else {
                    2
                };
                witness = Some((corner, t - plan.starts()[corner], limit));
            }
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// A limit `plan` breaks at time `t` or near it, and where, if one is
/// found there: the arms' velocity and acceleration at `t`, then all the
/// limited quantities at `t`, then the peak of the quantity of `limit`
/// within one sampling interval of the plan ([`GRID`]) around `t`. For
/// |qd| and |qdd|, on the chain largest at `t`: up to two steps of half an
/// interval the way its slope points, until the slope turns, and the
/// secant method on the slope in that bracket ([`slope_peak`]); for the
/// jerk and the torque (slopes not known at an instant), golden-section
/// search over the chains' largest. Every value compared is the plan's at
/// an instant, so a limit returned is truly broken; `None` proves nothing
/// (the full scan decides).
fn violated_near<T: Real>(
    robot: &Robot<T>,
    plan: &GatePlan<T>,
    limits: &ArmLimits<T>,
    t: T,
    limit: Limit,
) -> Option<(Limit, T)> {
    let total = plan.duration();
    if !(t > T::zero() && t < total) {
        return None;
    }
    let wants = limits.wants();
    let at = |t: T| arm_quantities(robot, plan, t, wants).ok();
    let broken = |t: T, qs: &Quantities<T>| violation(limits, &maxima(qs)).map(|l| (l, t));
    // Most points break the velocity or acceleration limit at the instant
    // itself: that needs the joint state alone, without the arm jerk and
    // the plan's (about half an evaluation). The first broken limit is the
    // same as the full check's, which tries these two first.
    let s = plan.state(t);
    let joints = robot
        .joint_state(&s.pose, &s.velocity, &s.acceleration)
        .ok()?;
    let motion = [joints.qd.amax(), joints.qdd.amax(), T::zero(), T::zero()];
    if let Some(limit) = violation(limits, &motion) {
        return Some((limit, t));
    }
    let here = at(t)?;
    if let Some(found) = broken(t, &here) {
        return Some(found);
    }
    let (q, bound) = limits.bound_on(limit)?;
    let w = total / c(GRID as f64);
    let (lo, hi) = ((t - w).max(T::zero()), (t + w).min(total));
    if q >= 2 {
        let f = |t: T| at(t).map_or(T::zero(), |qs| maxima(&qs)[q]);
        let (peak, at) = golden(&f, lo, hi, WITNESS_STEPS);
        return (peak > bound).then_some((limit, at));
    }
    let chain = (0..4).fold(0, |m, i| if here[q][i].0 > here[q][m].0 { i } else { m });
    let sloped = |t: T, qs: &Quantities<T>| Sloped {
        t,
        value: qs[q][chain].0,
        slope: qs[q][chain].1.unwrap_or(T::zero()),
    };
    let mut from = sloped(t, &here);
    let rising = from.slope > T::zero();
    let step = if rising { w * c(0.5) } else { -w * c(0.5) };
    for k in 1..=2 {
        let tk = (t + step * c(k as f64)).max(lo).min(hi);
        let qs = at(tk)?;
        if let Some(found) = broken(tk, &qs) {
            return Some(found);
        }
        let to = sloped(tk, &qs);
        if (to.slope > T::zero()) != rising {
            let (a, b) = if rising { (from, to) } else { (to, from) };
            let f = |t: T| at(t).map_or(Sloped::flat(t), |qs| sloped(t, &qs));
            let tol = c(SLOPE_TOLERANCE);
            let (peak, when) = slope_peak(f, a, b, tol, bound, SLOPE_STEPS);
            return (peak > bound).then_some((limit, when));
        }
        from = to;
    }
    None
}

/// Golden-section steps around a witness of the jerk or the torque
/// ([`violated_near`]): the bracket of two sampling intervals shrinks to
/// 0.618^10 of it, 1.6 % of an interval.
const WITNESS_STEPS: usize = 10;

/// Chooses k_mix by `rule` and returns the plan with the arm peaks the
/// rule looked at ([`Selection::peaks`]). The entropy rules sweep into
/// `rows` (see [`grid_len`] for the size needed); the other rules do not
/// touch it.
pub fn select<T: Real>(
    robot: &Robot<T>,
    legs: &GateLegs<T>,
    rule: &KMix<T>,
    dk: T,
    rows: &mut [SweepRow<T>],
) -> Result<Selection<T>, Error> {
    let k = match rule {
        KMix::Fixed(k) => *k,
        KMix::Constrained(cons) => return constrained(robot, legs, cons, dk),
        KMix::Entropy | KMix::EntropyLiteral => {
            let n = sweep(robot, legs, dk, rows)?;
            let rows = &rows[..n];
            // A grid has at least one point.
            let best = entropy_choice(rule, rows).unwrap_or(0);
            rows[best].k_mix
        }
    };
    let plan = GatePlan::new(*legs, k)?;
    let peaks = peaks_of(robot, &plan, Wants::MOTION)?;
    Ok(Selection { plan, peaks })
}
