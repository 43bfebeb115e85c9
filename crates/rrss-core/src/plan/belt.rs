//! Picking from a moving belt: the belt's motion as one more superposed
//! term on a gate move (not in the paper, built in its spirit), and the
//! intercept of a moving item.
//!
//! ## The tracking term
//! A gate plan `G(t)` runs from rest to rest. A move that starts with the
//! horizontal velocity `v0` and ends with `v1` (a belt's, or 0) is the
//! plan plus the displacement
//!
//! `D(t) = v0 t + (v1 - v0) T H(t / T)`, `D' = v0 + (v1 - v0) h(t / T)`,
//!
//! where `h(u) = 10 u^3 - 15 u^4 + 6 u^5` is the 3-4-5 law (0 to 1 with
//! zero slope and curvature at both ends) and `H(u) = 5/2 u^4 - 3 u^5 +
//! u^6` its integral (`H(1) = 1/2`). So `D' = v0` and `D' = v1` at the
//! ends, and `D'' = (v1 - v0) h'(t/T) / T` and `D''' = (v1 - v0) h''(t/T)
//! / T^2` vanish there: the move's acceleration and jerk at its ends are
//! the gate's, and every leg stays a closed-form law. Before the move the
//! displacement continues at `v0`, after it at `v1` (a grip dwell on the
//! belt follows the item exactly). The term peaks at `15/8 |v1 - v0| / T`
//! of acceleration, at mid-move.
//!
//! ## The intercept
//! A move from the start pose `A` (moving at `v0`) at time `t0` to a
//! target that moves at `w` (an item on the belt: it ends with `v1 = w`;
//! a fixed place: `w = v1 = 0`) ends at `B + D(T)` with `D(T) = (v0 + v1)
//! T / 2`, where `B` is the gate's own end and `T` its duration. It meets
//! the target, `B + D(T) = P(t0) + w T`, for `B(T) = P(t0) + (w - (v0 +
//! v1) / 2) T`, and the duration must be the gate's to that end: `T =
//! T_gate(B(T))`. The gap `g(T) = T_gate(B(T)) - T` is positive at `T = 0`
//! (a gate to anywhere takes time) and negative for large `T` (the gate's
//! time grows with the square root of its length, `T` linearly), so a
//! root is bracketed by doubling and found by the Illinois method to the
//! resolution of the scalar ([`MAX_BRACKET`] doublings and
//! [`MAX_ROOT_STEPS`] steps at most). With several roots (a robot slower
//! than the belt) the one found lies in the first bracket that changes
//! sign.

use super::gate::{GateLegs, GateMove, GatePlan, GateSpec};
use crate::error::{Error, Limit};
use crate::real::{c, finite, finite_vector, non_negative, Real};
use nalgebra::{Vector2, Vector4};

/// Doublings of the intercept's bracket (from the gate's time to the
/// target's pose at the start, up to 2^60 times that).
pub const MAX_BRACKET: usize = 60;
/// Illinois steps of the intercept's root.
pub const MAX_ROOT_STEPS: usize = 100;

/// A conveyor belt: items ride on it along `direction` at `speed`; the
/// robot can pick them while their belt coordinate `s = direction .
/// (x, y)` is in `[window_start, window_end]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Belt<T> {
    /// Direction of travel in the xy-plane (unit vector `[x, y]`).
    pub direction: [T; 2],
    /// Speed (m/s, >= 0).
    pub speed: T,
    /// Where the reach window starts along `direction` (m).
    pub window_start: T,
    /// Where it ends (m, > `window_start`).
    pub window_end: T,
}

impl<T: Real> Belt<T> {
    /// Checks the belt: a finite unit direction (within 1e-6), speed >=
    /// 0, a window of positive length.
    pub fn validate(&self) -> Result<(), Error> {
        let d = Vector2::from(self.direction);
        finite(d.x, "direction")?;
        finite(d.y, "direction")?;
        if !((d.norm() - T::one()).abs() <= c(1e-6)) {
            return Err(Error::out_of_range("direction", "must be a unit vector"));
        }
        non_negative(self.speed, "speed")?;
        finite(self.window_start, "window_start")?;
        if !(finite(self.window_end, "window_end")? > self.window_start) {
            return Err(Error::out_of_range(
                "window_end",
                "must be beyond window_start",
            ));
        }
        Ok(())
    }

    /// The belt's velocity (m/s) in the xy-plane.
    pub fn velocity(&self) -> Vector2<T> {
        Vector2::from(self.direction) * self.speed
    }

    /// Belt coordinate of a pose (m): how far along `direction` it is.
    pub fn coordinate(&self, pose: &Vector4<T>) -> T {
        self.direction[0] * pose.x + self.direction[1] * pose.y
    }
}

/// An item on a belt: its pose when it was seen, and when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Item<T> {
    /// Pose (x, y, z, theta) at the latch time (m, rad): the gripping
    /// pose, z included.
    pub pose: Vector4<T>,
    /// When a sensor or camera latched it (s).
    pub latch: T,
}

impl<T: Real> Item<T> {
    /// The item's pose at time `t` (s) on `belt`.
    pub fn pose_at(&self, belt: &Belt<T>, t: T) -> Vector4<T> {
        let d = belt.velocity() * (t - self.latch);
        Vector4::new(
            self.pose.x + d.x,
            self.pose.y + d.y,
            self.pose.z,
            self.pose.w,
        )
    }
}

/// The superposed velocity blend of a move (module docs): from `v0` to
/// `v1` (m/s, horizontal) over `duration` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracking<T> {
    /// Velocity at the start (m/s).
    pub v0: Vector2<T>,
    /// Velocity at the end (m/s).
    pub v1: Vector2<T>,
    /// Duration of the blend: the move's (s).
    pub duration: T,
}

/// Displacement (m) and its first three derivatives of a [`Tracking`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState<T> {
    /// Displacement (m).
    pub d: Vector2<T>,
    /// Velocity (m/s).
    pub v: Vector2<T>,
    /// Acceleration (m/s^2).
    pub a: Vector2<T>,
    /// Jerk (m/s^3).
    pub j: Vector2<T>,
}

impl<T: Real> TrackingState<T> {
    /// Adds the displacement and its rates to a state's x and y.
    #[inline(always)]
    pub(crate) fn add_to(&self, s: &mut super::CartesianState<T>) {
        s.pose = add_xy(s.pose, self.d);
        s.velocity = add_xy(s.velocity, self.v);
        s.acceleration = add_xy(s.acceleration, self.a);
    }
}

impl<T: Real> Tracking<T> {
    /// No tracking: both velocities zero.
    pub fn none() -> Self {
        Tracking {
            v0: Vector2::zeros(),
            v1: Vector2::zeros(),
            duration: T::zero(),
        }
    }

    /// Whether both velocities are zero (the term adds nothing).
    pub fn is_none(&self) -> bool {
        self.v0 == Vector2::zeros() && self.v1 == Vector2::zeros()
    }

    /// The displacement `D(T) = (v0 + v1) T / 2` over the whole blend (m).
    pub fn total(&self) -> Vector2<T> {
        (self.v0 + self.v1) * (self.duration * c(0.5))
    }

    /// Displacement only at time `t` (s): `state(t).d`, computed alone.
    #[inline]
    pub fn displacement(&self, t: T) -> Vector2<T> {
        let big_t = self.duration;
        if !(t > T::zero()) {
            return self.v0 * t;
        }
        if !(t < big_t) {
            return self.total() + self.v1 * (t - big_t);
        }
        let u = t / big_t;
        let u4 = (u * u) * (u * u);
        let integral = u4 * (c::<T>(2.5) + u * (c::<T>(-3.0) + u));
        self.v0 * t + (self.v1 - self.v0) * (big_t * integral)
    }

    /// Displacement, velocity, acceleration and jerk at time `t` (s):
    /// continued at `v0` before the blend and at `v1` after it.
    #[inline]
    pub fn state(&self, t: T) -> TrackingState<T> {
        let zero = Vector2::zeros();
        let big_t = self.duration;
        let d = self.displacement(t);
        if !(t > T::zero()) {
            return TrackingState {
                d,
                v: self.v0,
                a: zero,
                j: zero,
            };
        }
        if !(t < big_t) {
            return TrackingState {
                d,
                v: self.v1,
                a: zero,
                j: zero,
            };
        }
        let u = t / big_t;
        let dv = self.v1 - self.v0;
        let u2 = u * u;
        // h, h' and h'' of the 3-4-5 law.
        let h = u2 * u * (c::<T>(10.0) + u * (c::<T>(-15.0) + u * c(6.0)));
        let h1 = u2 * (c::<T>(30.0) + u * (c::<T>(-60.0) + u * c(30.0)));
        let h2 = u * (c::<T>(60.0) + u * (c::<T>(-180.0) + u * c(120.0)));
        TrackingState {
            d,
            v: self.v0 + dv * h,
            a: dv * (h1 / big_t),
            j: dv * (h2 / (big_t * big_t)),
        }
    }
}

/// A gate plan with a [`Tracking`] term: a move between moving ends.
///
/// Outside `[0, duration]` it continues at its end velocities (`v0`
/// before, `v1` after); with no tracking it is the plan itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackedPlan<T> {
    /// The gate plan (rest to rest), in the frame that the tracking term
    /// moves.
    pub plan: GatePlan<T>,
    /// The superposed blend, over the plan's duration.
    pub tracking: Tracking<T>,
}

impl<T: Real> TrackedPlan<T> {
    /// `plan` with the velocity blend from `v0` to `v1` (m/s) over its
    /// duration.
    pub fn new(plan: GatePlan<T>, v0: Vector2<T>, v1: Vector2<T>) -> Result<Self, Error> {
        for (v, name) in [(v0, "v0"), (v1, "v1")] {
            finite(v.x, name)?;
            finite(v.y, name)?;
        }
        Ok(TrackedPlan {
            plan,
            tracking: Tracking {
                v0,
                v1,
                duration: plan.duration(),
            },
        })
    }

    /// Duration (s): the plan's.
    pub fn duration(&self) -> T {
        self.plan.duration()
    }

    /// The start pose (m, rad).
    pub fn start(&self) -> Vector4<T> {
        self.plan.legs().gate.pick
    }

    /// The end pose (m, rad): the gate's end moved by the whole blend.
    pub fn end(&self) -> Vector4<T> {
        add_xy(self.plan.legs().gate.place, self.tracking.total())
    }

    /// Pose, velocity and acceleration at `t` (s), with the jerk.
    #[inline]
    pub fn state_with_jerk(&self, t: T) -> (super::CartesianState<T>, Vector4<T>) {
        let (mut s, mut jerk) = self.plan.state_with_jerk(t);
        if !self.tracking.is_none() {
            let d = self.tracking.state(t);
            d.add_to(&mut s);
            jerk = add_xy(jerk, d.j);
        }
        (s, jerk)
    }

    /// Pose only at `t` (s): `state_with_jerk(t).0.pose` bit for bit.
    #[inline]
    pub fn pose(&self, t: T) -> Vector4<T> {
        let pose = self.plan.pose(t);
        if self.tracking.is_none() {
            pose
        } else {
            add_xy(pose, self.tracking.displacement(t))
        }
    }
}

/// `p` with `d` added to its x and y.
#[inline(always)]
pub(crate) fn add_xy<T: Real>(p: Vector4<T>, d: Vector2<T>) -> Vector4<T> {
    Vector4::new(p.x + d.x, p.y + d.y, p.z, p.w)
}

/// How a move to a moving target is planned: the gate's laws and limits,
/// its overlap and its lift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveSpec<T> {
    /// Laws and limits of the legs.
    pub spec: GateSpec<T>,
    /// Overlap of the legs (fixed, so that the time is continuous in the
    /// target).
    pub k_mix: T,
    /// Lift above the start pose (m, >= 0).
    pub lift: T,
}

/// The move from `from` (moving at `v0`, m/s) at time 0 to a target that
/// is at `to` then and moves at `moving` (m/s), ending on it with the
/// velocity `v1` (the target's own to grip it, or 0 to place): module
/// docs. Errors of the gate (a descent below 0, a bad spec) name their
/// parameter; a target the robot cannot catch within the bracket's
/// doublings is [`Error::OutOfRange`] on `moving`.
pub fn intercept<T: Real>(
    from: &Vector4<T>,
    v0: Vector2<T>,
    to: &Vector4<T>,
    moving: Vector2<T>,
    v1: Vector2<T>,
    how: &MoveSpec<T>,
) -> Result<TrackedPlan<T>, Error> {
    finite_vector(from, "from")?;
    finite_vector(to, "to")?;
    for (v, name) in [(v0, "v0"), (moving, "moving"), (v1, "v1")] {
        finite(v.x, name)?;
        finite(v.y, name)?;
    }
    // B(T) = to + rate T, rate = moving - (v0 + v1) / 2 (module docs).
    let rate = moving - (v0 + v1) * c::<T>(0.5);
    let plan_to = |duration: T| -> Result<GatePlan<T>, Error> {
        let gate = GateMove {
            pick: *from,
            place: add_xy(*to, rate * duration),
            lift: how.lift,
        };
        GatePlan::new(GateLegs::plan(&gate, &how.spec)?, how.k_mix)
    };
    let gap = |duration: T| -> Result<T, Error> { Ok(plan_to(duration)?.duration() - duration) };
    let t_rest = plan_to(T::zero())?.duration();
    let duration = if rate == Vector2::zeros() || !(t_rest > T::zero()) {
        t_rest
    } else {
        // Bracket: g(lo) > 0 >= g(hi).
        let (mut lo, mut g_lo) = (T::zero(), t_rest);
        let mut hi = t_rest;
        let mut g_hi = gap(hi)?;
        let mut doublings = 0;
        while g_hi > T::zero() {
            if doublings == MAX_BRACKET {
                return Err(Error::out_of_range(
                    "moving",
                    "runs away faster than the robot can follow: no intercept",
                ));
            }
            (lo, g_lo) = (hi, g_hi);
            hi = hi + hi;
            g_hi = gap(hi)?;
            doublings += 1;
        }
        // Illinois: regula falsi that halves the stale end's weight.
        let mut side = 0i8;
        for _ in 0..MAX_ROOT_STEPS {
            if g_hi == T::zero() || !(hi - lo > (hi.abs() * T::default_epsilon()) * c(4.0)) {
                break;
            }
            let mut x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
            if !(x > lo && x < hi) {
                x = (lo + hi) * c(0.5);
            }
            let gx = gap(x)?;
            if gx > T::zero() {
                (lo, g_lo) = (x, gx);
                if side == -1 {
                    g_hi *= c(0.5);
                }
                side = -1;
            } else {
                (hi, g_hi) = (x, gx);
                if side == 1 {
                    g_lo *= c(0.5);
                }
                side = 1;
            }
        }
        hi
    };
    TrackedPlan::new(plan_to(duration)?, v0, v1)
}

/// One pick from a belt and its place: the approach that meets the item
/// with its velocity, the grip dwell that follows it, and the retreat to
/// the place pose at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeltPick<T> {
    /// When the approach starts (s).
    pub start: T,
    /// The approach (starting at rest, ending on the item).
    pub approach: TrackedPlan<T>,
    /// The grip dwell on the moving item (s).
    pub grip: T,
    /// The retreat (starting with the belt's velocity, ending at rest on
    /// the place pose).
    pub retreat: TrackedPlan<T>,
}

impl<T: Real> BeltPick<T> {
    /// When the item is gripped: the approach's end (s).
    pub fn pick_time(&self) -> T {
        self.start + self.approach.duration()
    }

    /// When the robot is at rest on the place pose (s).
    pub fn end_time(&self) -> T {
        self.pick_time() + self.grip + self.retreat.duration()
    }
}

/// How a belt pick is planned: the approach's and the retreat's gate, and
/// the grip dwell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickSpec<T> {
    /// The move onto the item.
    pub approach: MoveSpec<T>,
    /// The move from the item to the place pose.
    pub retreat: MoveSpec<T>,
    /// Grip dwell on the moving item (s, >= 0).
    pub grip: T,
}

/// Plans the pick of `item` on `belt` by a robot at rest at `from` from
/// time `free` (s) on, and its place at `place` (at rest): the earliest
/// start at which the item is latched, gripped inside the reach window
/// and still inside it when the grip ends. If the first intercept is
/// before the window, the robot waits and meets the item where it enters
/// the window.
///
/// [`Error::Infeasible`] with [`Limit::ReachWindow`] when the item has
/// left the window (or never enters it) before the robot can grip it;
/// the arm limits are not checked here.
pub fn plan_pick<T: Real>(
    belt: &Belt<T>,
    item: &Item<T>,
    from: &Vector4<T>,
    free: T,
    place: &Vector4<T>,
    how: &PickSpec<T>,
) -> Result<BeltPick<T>, Error> {
    belt.validate()?;
    finite(free, "free")?;
    finite(item.latch, "latch")?;
    finite_vector(&item.pose, "item")?;
    let grip = non_negative(how.grip, "grip")?;
    let w = belt.velocity();
    let left = || Error::Infeasible {
        limit: Limit::ReachWindow,
    };
    let zero = Vector2::zeros();
    let mut start = free.max(item.latch);
    let mut approach = intercept(from, zero, &item.pose_at(belt, start), w, w, &how.approach)?;
    if belt.coordinate(&approach.end()) < belt.window_start {
        // Wait, and meet the item where it enters the window: a move that
        // ends there with the belt's velocity, started so that it arrives
        // when the item does.
        if !(belt.speed > T::zero()) {
            return Err(left());
        }
        let enters = item.latch + (belt.window_start - belt.coordinate(&item.pose)) / belt.speed;
        approach = intercept(
            from,
            zero,
            &item.pose_at(belt, enters),
            zero,
            w,
            &how.approach,
        )?;
        start = enters - approach.duration();
    }
    let grip_end = add_xy(approach.end(), w * grip);
    if belt.coordinate(&approach.end()) > belt.window_end
        || belt.coordinate(&grip_end) > belt.window_end
    {
        return Err(left());
    }
    let retreat = intercept(&grip_end, w, place, zero, zero, &how.retreat)?;
    Ok(BeltPick {
        start,
        approach,
        grip,
        retreat,
    })
}
