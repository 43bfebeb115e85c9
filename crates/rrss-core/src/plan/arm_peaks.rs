//! Peak active-arm angular velocity, acceleration and jerk and peak motor
//! torque along a gate plan, from the analytic inverse kinematics, its
//! derivatives (eq. 4-6, [`Robot::joint_jerk`]) and the inverse dynamics
//! ([`Robot::inverse_dynamics`]), never from differenced angles.
//!
//! The plan is sampled piece by piece ([`super::sampling`]). At every
//! sample the arms' angles come with their first three derivatives, so
//! each chain's `|qd|` and `|qdd|` come with their slopes, `sign(qd) qdd`
//! and `sign(qdd) qddd`; the jerk's and the torque's slopes are one-sided
//! differences over a ten-thousandth of the sample interval in f64 (in
//! f32 over 3.5e-3 of it, and never below the resolution of the time:
//! [`super::sampling`]; a second
//! evaluation per sample, only when they are wanted). A local maximum
//! between two samples shows as a slope that changes from rising to
//! falling, whatever its height at the samples: such brackets whose
//! linear extrapolation from either end may beat the largest sample are
//! refined, |qd| and |qdd| by the secant method on their analytic slopes
//! (regula falsi on the slope, exact in one step on a quadratic
//! arc: two or three evaluations each), the jerk and the torque by
//! golden-section search (twelve). A piece's one-sided limits are
//! sampled a little inside it (a billionth of it, but at least 16 units in
//! the last place of the time, [`super::sampling`]) and extrapolated from
//! there to its end along the slope: in f32, 28.6 s into a plan, 16 units
//! are 30 us, over which a steep arm jerk after a breakpoint fell by
//! 0.35 %. Only two local maxima and a minimum
//! between them within one sample interval could hide (a wiggle shorter
//! than a quarter of the shortest segment). Where a motor's speed changes
//! sign between two samples its Coulomb friction jumps: the torque's
//! supremum there is taken at the crossing, found by Newton's method.
//!
//! The tests compare every peak with a ten times finer sampling of every
//! piece (on 3,000 random plans of every law, legs of 0.5 to 2,000 m/s^2,
//! the worst shortfall was 6e-8).

use super::sampling::for_each_sample;
use super::sampling::Scanned;
use crate::error::Limit;
use crate::maximize::{golden, slope_peak, Sloped};
use crate::real::{c, Real};
use crate::robot::{ArmMotion, JointState, Robot, Torques};
use crate::Error;
use core::cell::Cell;
use nalgebra::Vector4;

/// Brackets of local maxima kept for refinement, per quantity and chain.
const CANDIDATES: usize = 4;
/// Golden-section steps per refined peak of a quantity whose slope is a
/// difference (brackets shrink to 0.618^12 = 0.3 % of a sample interval).
const REFINE_STEPS: usize = 12;
/// Most secant steps per refined peak of |qd| or |qdd|, whose slopes are
/// analytic ([`slope_peak`]; two or three are usual).
pub(crate) const SLOPE_STEPS: usize = 8;
/// A refined peak stops when the tangents at its bracket's ends bound it
/// within this share of its value.
pub(crate) const SLOPE_TOLERANCE: f64 = 1e-6;
/// Newton steps to the instant where a motor's speed changes sign.
const COULOMB_STEPS: usize = 12;

/// The largest value of one quantity over a plan and the four chains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak<T> {
    /// The value (in the quantity's unit).
    pub value: T,
    /// Chain (1..=4) where it is reached.
    pub chain: u8,
    /// When (s).
    pub time: T,
}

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
    /// Peak |angular jerk| over all arms (rad/s^3; between the instants
    /// where a law's acceleration jumps, where the jerk is an impulse).
    /// `None` where it was not asked for ([`arm_peaks`] always gives it).
    pub qddd: Option<Peak<T>>,
    /// Peak |motor torque| over all motors (N m, at the motor shaft);
    /// `None` where it was not asked for ([`arm_peaks`] always gives it).
    pub torque: Option<Peak<T>>,
}

impl<T: Real> ArmPeaks<T> {
    /// Peak motor speed (rad/s): the arms' peak velocity through the gear.
    pub fn motor_speed(&self, robot: &Robot<T>) -> T {
        self.qd * robot.drive().gear_ratio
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
    /// (peaks 7.9 rad/s and 126-194 rad/s^2 over k_mix) they make the
    /// constrained rule choose k_mix = 0.77, a gate with rounded corners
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

    /// The limit of each quantity, in the order of [`Quantities`].
    fn of(&self) -> [(Option<T>, Limit); 4] {
        [
            (Some(self.qd_max), Limit::ArmVelocity),
            (Some(self.qdd_max), Limit::ArmAcceleration),
            (self.qddd_max, Limit::ArmJerk),
            (self.torque_max, Limit::MotorTorque),
        ]
    }

    /// The quantity `limit` bounds, as its index in [`Quantities`] order,
    /// and the bound (`None` for a limit that is not set, or not an arm's
    /// or a motor's).
    pub(crate) fn bound_on(&self, limit: Limit) -> Option<(usize, T)> {
        let q = self.of().iter().position(|(_, l)| *l == limit)?;
        Some((q, self.of()[q].0?))
    }

    /// The limits of `robot`'s motors alone: the highest speed through the
    /// gear, the peak torque, and no limit on the arm acceleration.
    pub fn of_motors(robot: &Robot<T>) -> Self {
        let motor = &robot.dynamics().motor;
        ArmLimits {
            qd_max: motor.max_speed / robot.drive().gear_ratio,
            qdd_max: T::max_value().unwrap_or(T::one()),
            qddd_max: None,
            torque_max: Some(motor.peak_torque),
        }
    }

    /// The limits that `peaks` exceed, in the order qd_max, qdd_max,
    /// qddd_max, torque_max (a limit that is not set, or a peak that was
    /// not measured, is not exceeded): what a plan whose k_mix was not
    /// chosen by these limits reports against them.
    pub fn exceeded<'a>(&'a self, peaks: &'a ArmPeaks<T>) -> impl Iterator<Item = Limit> + 'a {
        let values = [
            Some(peaks.qd),
            Some(peaks.qdd),
            peaks.qddd.map(|p| p.value),
            peaks.torque.map(|p| p.value),
        ];
        self.of()
            .into_iter()
            .zip(values)
            .filter_map(|((limit, which), value)| match (limit, value) {
                (Some(l), Some(v)) if v > l => Some(which),
                _ => None,
            })
    }

    /// What a scan against these limits must follow.
    pub(crate) fn wants(&self) -> Wants {
        Wants {
            jerk: self.qddd_max.is_some(),
            torque: self.torque_max.is_some(),
            per_chain: false,
        }
    }
}

/// Which of the optional quantities a scan follows, and whether it
/// refines every chain's peak or only those that may be the largest.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Wants {
    pub(crate) jerk: bool,
    pub(crate) torque: bool,
    pub(crate) per_chain: bool,
}

impl Wants {
    const ALL: Wants = Wants {
        jerk: true,
        torque: true,
        per_chain: false,
    };
    /// The arms' velocity and acceleration only.
    pub(crate) const MOTION: Wants = Wants {
        jerk: false,
        torque: false,
        per_chain: false,
    };
}

/// Either the peaks (over the chains, and of each chain as (value,
/// time) per quantity and chain), or the first limit found violated and
/// when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Scan<T> {
    Peaks(ArmPeaks<T>, [[(T, T); 4]; 4]),
    Violated(Limit, T),
}

/// The largest value so far of each quantity and chain, and when.
#[derive(Clone, Copy)]
struct Bests<T>([[(T, T); 4]; 4]);

impl<T: Real> Bests<T> {
    /// Keeps `value` at time `t` if it beats quantity `q`'s best on chain `i`.
    fn offer(&mut self, q: usize, i: usize, value: T, t: T) {
        if value > self.0[q][i].0 {
            self.0[q][i] = (value, t);
        }
    }

    /// Quantity `q`'s largest value over the chains, its chain (1..=4) and time.
    fn over_chains(&self, q: usize) -> (T, u8, T) {
        let mut out = (self.0[q][0].0, 1, self.0[q][0].1);
        for (i, &(v, t)) in self.0[q].iter().enumerate().skip(1) {
            if v > out.0 {
                out = (v, i as u8 + 1, t);
            }
        }
        out
    }
}

/// One chain's |qd|, |qdd|, |qddd| and |motor torque| at an instant, in
/// this order, with their slopes where known.
pub(crate) type Quantities<T> = [[(T, Option<T>); 4]; 4];

/// The arms at an instant, as far as a scan wants them.
#[derive(Clone, Copy)]
struct Arms<T> {
    joints: JointState<T>,
    qddd: Vector4<T>,
    torques: Option<Torques<T>>,
}

/// The arms at time `t` of `plan`: with the torques only if wanted.
fn arms_at<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    t: T,
    torque: bool,
) -> Result<Arms<T>, Error> {
    let (s, jerk) = plan.state_with_jerk(t);
    if torque {
        let m = robot.arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)?;
        Ok(Arms {
            joints: m.joints,
            qddd: m.qddd,
            torques: Some(m.torques),
        })
    } else {
        let (joints, qddd) = robot.joint_jerk(&s.pose, &s.velocity, &s.acceleration, &jerk)?;
        Ok(Arms {
            joints,
            qddd,
            torques: None,
        })
    }
}

/// The arms' full motion at time `t` of `plan`.
pub(crate) fn motion_at<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    t: T,
) -> Result<ArmMotion<T>, Error> {
    let (s, jerk) = plan.state_with_jerk(t);
    robot.arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)
}

/// The quantities of `a` (module docs): slopes analytic for |qd| and
/// |qdd|, one-sided differences over `step` (s) to `next` for the others
/// (none without `next`); zeros for the quantities not followed.
fn quantities<T: Real>(a: &Arms<T>, next: Option<(&Arms<T>, T)>) -> Quantities<T> {
    let j = &a.joints;
    let sign = |x: T| if x < T::zero() { -T::one() } else { T::one() };
    let slope = |now: T, later: Option<T>| {
        next.and_then(|(_, step)| later.map(|l| (l.abs() - now.abs()) / step))
    };
    let n = next.map(|(n, _)| n);
    // By reference: `Option::map` on the value copies the whole torques.
    let torque = |a: &Arms<T>, i: usize| a.torques.as_ref().map(|t| t.motor[i]);
    [
        core::array::from_fn(|i| (j.qd[i].abs(), Some(sign(j.qd[i]) * j.qdd[i]))),
        core::array::from_fn(|i| (j.qdd[i].abs(), Some(sign(j.qdd[i]) * a.qddd[i]))),
        core::array::from_fn(|i| (a.qddd[i].abs(), slope(a.qddd[i], n.map(|n| n.qddd[i])))),
        core::array::from_fn(|i| {
            let tau = torque(a, i).unwrap_or(T::zero());
            (tau.abs(), slope(tau, n.and_then(|n| torque(n, i))))
        }),
    ]
}

/// Every chain's quantities at time `t` of `plan`, with the analytic
/// slopes of |qd| and |qdd| only (zero for the quantities not wanted).
pub(crate) fn arm_quantities<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    t: T,
    wants: Wants,
) -> Result<Quantities<T>, Error> {
    Ok(quantities(&arms_at(robot, plan, t, wants.torque)?, None))
}

/// The largest of each quantity over the chains.
pub(crate) fn maxima<T: Real>(q: &Quantities<T>) -> [T; 4] {
    q.map(|chains| chains.iter().fold(T::zero(), |m, v| m.max(v.0)))
}

/// Peak arm velocity, acceleration and jerk and motor torque along `plan`.
pub fn arm_peaks<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
) -> Result<ArmPeaks<T>, Error> {
    peaks_of(robot, plan, Wants::ALL)
}

/// The peaks of what `wants` asks for beside |qd| and |qdd| (the others
/// `None`).
pub(crate) fn peaks_of<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    wants: Wants,
) -> Result<ArmPeaks<T>, Error> {
    match scan(robot, plan, None, wants)? {
        Scan::Peaks(p, _) => Ok(p),
        // Not reached: without limits nothing is violated.
        Scan::Violated(limit, _) => Err(Error::Infeasible { limit }),
    }
}

/// The arm peaks of `plan` that `limits` bound (velocity, acceleration
/// and, where limited, jerk and motor torque; the others `None`), or the
/// first limit it breaks ([`Error::Infeasible`]): the scan stops at the
/// first sample or refined peak above a limit, and follows only what is
/// limited, so checking a plan costs less than [`arm_peaks`].
pub fn within_limits<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    limits: &ArmLimits<T>,
) -> Result<ArmPeaks<T>, Error> {
    limits.validate()?;
    match scan(robot, plan, Some(limits), limits.wants())? {
        Scan::Peaks(p, _) => Ok(p),
        Scan::Violated(limit, _) => Err(Error::Infeasible { limit }),
    }
}

/// A bracket of a local maximum of one chain's quantity: the samples
/// around it (time, value, slope), and how high it may reach (the larger
/// linear extrapolation from its ends).
#[derive(Clone, Copy)]
struct Candidate<T> {
    reach: T,
    bracket: (Sloped<T>, Sloped<T>),
}

/// Samples and refines the peaks of what `wants` asks for beside |qd| and
/// |qdd|; with `limits`, stops at the first sample or refined peak above
/// a limit (the limits' own optional quantities are then followed too).
pub(crate) fn scan<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    limits: Option<&ArmLimits<T>>,
    wants: Wants,
) -> Result<Scan<T>, Error> {
    let wants = match limits {
        Some(l) => Wants {
            jerk: wants.jerk || l.wants().jerk,
            torque: wants.torque || l.wants().torque,
            per_chain: wants.per_chain,
        },
        None => wants,
    };
    let followed = [true, true, wants.jerk, wants.torque];
    let second = wants.jerk || wants.torque;
    let nowhere = Sloped::flat(T::zero());
    let none = Candidate {
        reach: -T::one(),
        bracket: (nowhere, nowhere),
    };
    let mut best = Bests([[(T::zero(), T::zero()); 4]; 4]);
    let mut candidates = [[[none; CANDIDATES]; 4]; 4];
    // The sample before this one: its time, quantities and motor speeds.
    let mut previous: Option<(T, Quantities<T>, Vector4<T>)> = None;
    let bounds = limits.map(ArmLimits::of);
    let coulomb = wants.torque && robot.dynamics().motor.coulomb > T::zero();
    let over = |best: &Bests<T>| {
        let b = bounds.as_ref()?;
        let q = (0..4).find(|&q| b[q].0.is_some_and(|l| best.over_chains(q).0 > l))?;
        Some((b[q].1, best.over_chains(q).2))
    };
    let mut violated = None;
    let sampled = for_each_sample(plan, |t, step, to_end| {
        let now = arms_at(robot, plan, t, wants.torque)?;
        let next = if second && step != T::zero() {
            Some((arms_at(robot, plan, t + step, wants.torque)?, step))
        } else {
            None
        };
        let here = quantities(&now, next.as_ref().map(|(a, s)| (a, *s)));
        for q in (0..4).filter(|&q| followed[q]) {
            for i in 0..4 {
                let (value, slope) = here[q][i];
                best.offer(q, i, value, t);
                // A one-sided limit, extrapolated from its sample to the
                // piece's end along the slope (module docs).
                if let (true, Some(d)) = (to_end != T::zero(), slope) {
                    best.offer(q, i, value + d * to_end, t + to_end);
                }
                let Some((t0, before, _)) = &previous else {
                    continue;
                };
                let (v0, d0) = before[q][i];
                if let (Some(d0), Some(d1)) = (d0, slope) {
                    if d0 > T::zero() && d1 < T::zero() {
                        let dt = t - *t0;
                        let reach = (v0 + d0 * dt).max(value - d1 * dt);
                        let ends = (
                            Sloped {
                                t: *t0,
                                value: v0,
                                slope: d0,
                            },
                            Sloped {
                                t,
                                value,
                                slope: d1,
                            },
                        );
                        keep_largest(
                            &mut candidates[q][i],
                            Candidate {
                                reach,
                                bracket: ends,
                            },
                        );
                    }
                }
            }
        }
        let speed = now.joints.qd * robot.drive().gear_ratio;
        if let (true, Some((t0, _, before))) = (coulomb, &previous) {
            for i in 0..4 {
                if before[i] * speed[i] < T::zero() {
                    let (value, at) = coulomb_peak(robot, plan, i, (*t0, before[i]), t)?;
                    best.offer(3, i, value, at);
                }
            }
        }
        previous = Some((t, here, speed));
        if let Some(found) = over(&best) {
            violated = Some(found);
            return Err(Error::Infeasible { limit: found.0 });
        }
        Ok(())
    });
    if let Some((limit, t)) = violated {
        return Ok(Scan::Violated(limit, t));
    }
    sampled?;
    let failure = Cell::new(None);
    for q in (0..4).filter(|&q| followed[q]) {
        for (i, kept) in candidates[q].iter().enumerate() {
            // The extrapolation from a bracket's ends bounds its peak (where
            // the quantity is concave): only those that may beat the largest
            // sample (of the chain, or over the chains).
            let target = if wants.per_chain {
                best.0[q][i].0
            } else {
                best.over_chains(q).0
            };
            for cand in kept {
                let (lo, hi) = cand.bracket;
                if !(cand.reach >= target * c(0.995)) || !(hi.t > lo.t) {
                    continue;
                }
                let at_time = |t: T| match arms_at(robot, plan, t, q == 3) {
                    Ok(a) => quantities(&a, None)[q][i],
                    Err(e) => {
                        failure.set(Some(e));
                        (T::zero(), Some(T::zero()))
                    }
                };
                let (value, at) = if q < 2 {
                    // |qd| and |qdd| come with their analytic slopes.
                    let f = |t: T| {
                        let (value, slope) = at_time(t);
                        let slope = slope.unwrap_or(T::zero());
                        Sloped { t, value, slope }
                    };
                    let stop = bounds.and_then(|b| b[q].0).unwrap_or(target * c(1e6));
                    let tol = c(SLOPE_TOLERANCE);
                    slope_peak(f, lo, hi, tol, stop, SLOPE_STEPS)
                } else {
                    golden(&|t| at_time(t).0, lo.t, hi.t, REFINE_STEPS)
                };
                if let Some(e) = failure.get() {
                    return Err(e);
                }
                best.offer(q, i, value, at);
            }
        }
    }
    if let Some(found) = over(&best) {
        return Ok(Scan::Violated(found.0, found.1));
    }
    let peak = |q: usize| {
        let (value, chain, time) = best.over_chains(q);
        followed[q].then_some(Peak { value, chain, time })
    };
    let [qd, qdd] = [0, 1].map(|q| best.over_chains(q));
    Ok(Scan::Peaks(
        ArmPeaks {
            qd: qd.0,
            qd_chain: qd.1,
            qd_time: qd.2,
            qdd: qdd.0,
            qdd_chain: qdd.1,
            qdd_time: qdd.2,
            qddd: peak(2),
            torque: peak(3),
        },
        best.0,
    ))
}

/// Where chain `i`'s motor speed changes sign between `(t0, w0)` and `t1`
/// its Coulomb friction jumps by twice `tau_c`, and the torque's supremum
/// there is the larger one-sided limit, `|tau| + tau_c` of the torque
/// without friction at the crossing ([`speed_crossing`]). Returns (value,
/// time).
fn coulomb_peak<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    i: usize,
    start: (T, T),
    t1: T,
) -> Result<(T, T), Error> {
    let (t, m) = speed_crossing(robot, plan, i, start, t1)?;
    let coulomb = robot.dynamics().motor.coulomb;
    let speed = m.torques.motor_speed[i];
    let friction = if speed > T::zero() {
        coulomb
    } else if speed < T::zero() {
        -coulomb
    } else {
        T::zero()
    };
    Ok(((m.torques.motor[i] - friction).abs() + coulomb, t))
}

/// The instant between `(t0, w0)` and `t1` where chain `i`'s speed, of
/// sign `w0` at `t0` and of the other sign at `t1`, crosses zero, with
/// the arms' motion there: Newton's method on the arm velocity (its slope
/// is the acceleration), kept inside the bracket by bisection.
pub(crate) fn speed_crossing<T: Real, P: Scanned<T> + ?Sized>(
    robot: &Robot<T>,
    plan: &P,
    i: usize,
    (mut t0, w0): (T, T),
    mut t1: T,
) -> Result<(T, ArmMotion<T>), Error> {
    let mut t = (t0 + t1) * c(0.5);
    let mut m = motion_at(robot, plan, t)?;
    for _ in 0..COULOMB_STEPS {
        let (qd, qdd) = (m.joints.qd[i], m.joints.qdd[i]);
        if qd == T::zero() || !(t1 - t0 > T::zero()) {
            break;
        }
        if (qd > T::zero()) == (w0 > T::zero()) {
            t0 = t;
        } else {
            t1 = t;
        }
        let newton = t - qd / qdd;
        t = if newton > t0 && newton < t1 {
            newton
        } else {
            (t0 + t1) * c(0.5)
        };
        m = motion_at(robot, plan, t)?;
    }
    Ok((t, m))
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
