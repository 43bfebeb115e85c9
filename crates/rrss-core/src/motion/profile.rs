//! A planned point-to-point motion of one law over one distance.
//!
//! ## The working range
//! A profile is a handful of polynomial (and harmonic) segments whose
//! coefficients scale as `a / t^k` (k up to 5, and up to
//! `a / (f t)^3` for the short 3-4-5 pieces of a 345-corrected trapezoid
//! with a small `lambda1`, `f >= sqrt(epsilon)`), with `a` the peak
//! acceleration and `t` the law's time scale (the accelerating time).
//! Far from ordinary magnitudes they overflow (an `Ok` profile with
//! infinite states) or fall into the subnormals, where they lose their
//! precision (a profile that ends off its distance, or breaks its
//! limits). So every scalar type has a working range ([`WorkingRange`]),
//! and the planners refuse what falls outside it, naming the input:
//!
//! | quantity | f32 | f64 |
//! |---|---|---|
//! | distance (m or rad) | 0, or up to 1e6 | 0, or up to 1e12 |
//! | acceleration: `a_max`, and the peak of every planned profile (m/s^2, rad/s^2) | 1e-6 to 1e6 | 1e-12 to 1e12 |
//! | velocity limit `v_max` (m/s, rad/s) | 1e-6 to 1e6 | 1e-12 to 1e12 |
//! | duration: a requested one, every planned profile's, and its accelerating time (s) | 1e-5 to 1e4 | 1e-9 to 1e9 |
//!
//! The longest plan ([`max_duration`]) is 1e4 s (2.8 hours) in f32 and
//! 1e9 s (32 years) in f64: beyond it the times of a stream at a
//! millisecond period no longer resolve in f32, and no move of a robot
//! lasts that long in f64. At the extremes of the range the coefficients
//! stay at least four orders of magnitude inside the scalar's normal
//! numbers (in f32, `a / t^5` of the 4-5-6-7 law reaches 1e31 of 3.4e38,
//! and `1e-6 / 1e4^5 = 1e-26` of the smallest normal 1.2e-38), so within
//! it a profile is finite, keeps its limits to rounding and ends at its
//! distance to a few units of the scalar's precision (the harness,
//! `tests/harness.rs`, checks this on random profiles across the range).

use super::law::Law;
use super::segment::{locate, Builder, Lookup, MotionState, Segment, MAX_SEGMENTS};
use crate::error::{Error, Param};
use crate::lanes::BLOCK;
use crate::real::{c, non_negative, positive, Real};

/// The closed range `min ..= max` of one quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span<T> {
    /// Smallest value (in the quantity's unit).
    pub min: T,
    /// Largest value (in the quantity's unit).
    pub max: T,
}

impl<T: Real> Span<T> {
    /// Whether `x` lies in the range (false for NaN).
    pub fn contains(&self, x: T) -> bool {
        x >= self.min && x <= self.max
    }
}

/// The working range of the motion laws in a scalar type (module docs):
/// what the planners of [`Profile`] (and through them the gate legs)
/// accept and plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkingRange<T> {
    /// Largest distance of a move (m or rad); 0 is always a valid move.
    pub distance_max: T,
    /// Accelerations (m/s^2 or rad/s^2): the limits given, and the peak
    /// acceleration of every planned profile.
    pub acceleration: Span<T>,
    /// Velocity limits (m/s or rad/s).
    pub velocity: Span<T>,
    /// Durations (s): a requested duration, the duration of every planned
    /// profile and its law's time scale (its accelerating time).
    pub duration: Span<T>,
}

impl<T: Real> WorkingRange<T> {
    /// The range of the scalar type `T`: f32's for a type as coarse as
    /// f32 (epsilon 1.2e-7), f64's otherwise (module docs).
    pub fn of_scalar() -> Self {
        let coarse = T::default_epsilon() >= c(f32::EPSILON as f64);
        let (distance, acceleration, duration) = if coarse {
            (1e6, (1e-6, 1e6), (1e-5, 1e4))
        } else {
            (1e12, (1e-12, 1e12), (1e-9, 1e9))
        };
        let span = |(min, max): (f64, f64)| Span {
            min: c(min),
            max: c(max),
        };
        WorkingRange {
            distance_max: c(distance),
            acceleration: span(acceleration),
            velocity: span(acceleration),
            duration: span(duration),
        }
    }
}

/// The longest profile the scalar type `T` plans (s): 1e4 s in f32, 1e9 s
/// in f64 ([`WorkingRange::duration`], module docs). A gate move of three
/// legs lasts at most three times as long.
pub fn max_duration<T: Real>() -> T {
    WorkingRange::<T>::of_scalar().duration.max
}

/// The reasons of the working range's errors (module docs); the gate
/// legs translate those about a distance into the gate's words.
pub(crate) mod reason {
    /// A distance above [`super::WorkingRange::distance_max`].
    pub(crate) const DISTANCE_FAR: &str =
        "is beyond the working range of distances (1e6 in f32, 1e12 in f64; m or rad)";
    /// A distance whose move would be shorter than the working range.
    pub(crate) const DISTANCE_SHORT: &str = "is too short for a_max: the move would last less than the working range's shortest duration (1e-5 s in f32, 1e-9 s in f64)";
    /// A distance whose peak acceleration in the duration given would be
    /// below the working range.
    pub(crate) const DISTANCE_CREEP: &str = "is too short for the duration: the peak acceleration would be below the working range (1e-6 in f32, 1e-12 in f64)";
    /// An acceleration limit outside the working range.
    pub(crate) const ACCELERATION: &str = "is outside the working range of accelerations (1e-6 to 1e6 in f32, 1e-12 to 1e12 in f64; m/s^2 or rad/s^2)";
    /// An acceleration limit so small that the move would last too long.
    pub(crate) const ACCELERATION_SLOW: &str = "is too small for the distance: the move would last longer than the longest plan (max_duration: 1e4 s in f32, 1e9 s in f64)";
    /// A velocity limit outside the working range.
    pub(crate) const VELOCITY: &str = "is outside the working range of velocities (1e-6 to 1e6 in f32, 1e-12 to 1e12 in f64; m/s or rad/s)";
    /// A velocity limit so small that the move would last too long.
    pub(crate) const VELOCITY_SLOW: &str = "is too small for the distance: the move would last longer than the longest plan (max_duration: 1e4 s in f32, 1e9 s in f64)";
    /// A velocity limit so small beside the acceleration limit that the
    /// accelerating phases would be too short, or their peak acceleration
    /// too small.
    pub(crate) const VELOCITY_RAMP: &str = "is too small for the acceleration limit: the accelerating phases would last less than the working range's shortest duration (1e-5 s in f32, 1e-9 s in f64), or peak below its smallest acceleration";
    /// A duration outside the working range.
    pub(crate) const DURATION: &str =
        "is outside the working range of durations (1e-5 s to 1e4 s in f32, 1e-9 s to 1e9 s in f64)";
    /// A duration so short that the peak acceleration would be above the
    /// working range, or the accelerating phases too short.
    pub(crate) const DURATION_SHORT: &str = "is too short for the distance: the peak acceleration would be above the working range (1e6 in f32, 1e12 in f64), or the accelerating phases shorter than its shortest duration";
}

/// How a planned profile's scales fall outside the working range, for
/// the caller to name its parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OffRange {
    /// Its time scale is below the shortest duration, with the velocity
    /// limit binding (`true`: a short ramp to `v_max`) or not (a short
    /// distance for `a_max`).
    Short { by_velocity: bool },
    /// It would last longer than [`max_duration`], with the velocity limit
    /// binding or not (a small `a_max`).
    Long { by_velocity: bool },
    /// A velocity-limited law stretched in time whose peak acceleration
    /// falls below the working range.
    Weak,
}

impl OffRange {
    /// The error of [`Profile::from_acceleration`]: on its `distance`,
    /// `a_max` or `v_max`.
    fn error(self) -> Error {
        let (param, why) = match self {
            OffRange::Short { by_velocity: false } => ("distance", reason::DISTANCE_SHORT),
            OffRange::Short { by_velocity: true } | OffRange::Weak => {
                ("v_max", reason::VELOCITY_RAMP)
            }
            OffRange::Long { by_velocity: false } => ("a_max", reason::ACCELERATION_SLOW),
            OffRange::Long { by_velocity: true } => ("v_max", reason::VELOCITY_SLOW),
        };
        Error::out_of_range(param, why)
    }
}

/// `value` (finite, > 0) if it lies in `span`, else [`Error::OutOfRange`]
/// on `param` with `why`.
pub(crate) fn in_span<T: Real>(
    value: T,
    span: Span<T>,
    param: &'static str,
    why: &'static str,
) -> Result<T, Error> {
    if span.contains(positive(value, param)?) {
        Ok(value)
    } else {
        Err(Error::out_of_range(param, why))
    }
}

/// An acceleration limit (finite, > 0, in the working range).
pub(crate) fn acceleration_limit<T: Real>(a: T, param: &'static str) -> Result<T, Error> {
    in_span(
        a,
        WorkingRange::of_scalar().acceleration,
        param,
        reason::ACCELERATION,
    )
}

/// A velocity limit (finite, > 0, in the working range).
pub(crate) fn velocity_limit<T: Real>(v: T, param: &'static str) -> Result<T, Error> {
    in_span(
        v,
        WorkingRange::of_scalar().velocity,
        param,
        reason::VELOCITY,
    )
}

/// A distance (finite, >= 0, at most the working range's).
pub(crate) fn distance<T: Real>(d: T, param: &'static str) -> Result<T, Error> {
    if non_negative(d, param)? <= WorkingRange::of_scalar().distance_max {
        Ok(d)
    } else {
        Err(Error::out_of_range(param, reason::DISTANCE_FAR))
    }
}

/// A planned point-to-point motion of one law over one distance.
///
/// Built by [`Profile::from_acceleration`] or [`Profile::from_duration`];
/// evaluated in closed form by [`Profile::state`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile<T> {
    law: Law<T>,
    distance: T,
    duration: T,
    segments: [Segment<T>; MAX_SEGMENTS],
    /// Each segment's own duration (s): a segment is evaluated on
    /// `[0, duration]` of its local time only.
    lengths: [T; MAX_SEGMENTS],
    len: usize,
    /// The segment search and shapes of [`Profile::position`] and
    /// [`Profile::state`].
    lookup: Lookup<T>,
}

/// Peak magnitudes of a profile (m/s, m/s^2, m/s^3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks<T> {
    /// Peak |velocity|.
    pub v: T,
    /// Peak |acceleration|.
    pub a: T,
    /// Peak |jerk|, `None` when the acceleration jumps.
    pub j: Option<T>,
}

/// Local time `u` (s) of a segment, at most its `length` (s): a compare
/// and a select, not `min` (a library call where the FPU has no minimum,
/// as the Cortex-M4F's; `u` is never NaN here).
#[inline(always)]
fn within<T: Real>(u: T, length: T) -> T {
    if u > length {
        length
    } else {
        u
    }
}

/// What a law's unit shape (peak acceleration 1, time scale 1, no
/// cruise) covers: its distance `K` and its peak (mid-move) velocity `G`.
fn unit_shape<T: Real>(law: &Law<T>) -> (T, T) {
    let b = law.build(T::one(), T::one(), T::zero());
    let half: T = c(0.5);
    let mid = locate(&b.segments[..b.len], half).map_or(T::zero(), |i| {
        let s = &b.segments[i];
        s.state(within(half - s.start, b.durations[i])).v
    });
    (b.s, mid)
}

impl<T: Real> Profile<T> {
    fn rest(law: Law<T>, duration: T) -> Self {
        Profile {
            law,
            distance: T::zero(),
            duration,
            segments: [Segment::empty(); MAX_SEGMENTS],
            lengths: [T::zero(); MAX_SEGMENTS],
            len: 0,
            lookup: Lookup::new(&[]),
        }
    }

    fn from_builder(law: Law<T>, distance: T, b: Builder<T>) -> Self {
        Profile {
            law,
            distance,
            duration: b.t,
            segments: b.segments,
            lengths: b.durations,
            len: b.len,
            lookup: Lookup::new(&b.segments[..b.len]),
        }
    }

    /// Plans the shortest motion of `distance` (m or rad, >= 0) whose
    /// peak acceleration is `a_max` (> 0), with an optional peak-velocity
    /// limit `v_max` (> 0).
    ///
    /// Without a velocity limit the duration is `T = sqrt(Ca L / a_max)`
    /// (eq. 9, 10, 16). When the velocity limit binds, the cruise laws
    /// (345-corrected trapezoid, constant acceleration) insert a cruise at
    /// `v_max` (t3..t4 of eq. 11-13); the other laws are stretched in time
    /// to `T = Cv L / v_max`, which lowers their peak acceleration.
    /// A zero distance is a valid move of zero duration.
    ///
    /// Inputs and the planned profile must lie in the working range of
    /// the scalar type ([`WorkingRange`], module docs): outside it the
    /// error names `distance`, `a_max` or `v_max`
    /// ([`Error::OutOfRange`]).
    pub fn from_acceleration(
        law: Law<T>,
        distance: T,
        a_max: T,
        v_max: Option<T>,
    ) -> Result<Self, Error> {
        law.validate()?;
        let distance = self::distance(distance, "distance")?;
        let a_max = acceleration_limit(a_max, "a_max")?;
        let v_max = v_max.map(|v| velocity_limit(v, "v_max")).transpose()?;
        Self::plan(law, distance, a_max, v_max).map_err(OffRange::error)
    }

    /// [`Profile::from_acceleration`] of inputs already checked (finite,
    /// the distance >= 0, the limits > 0): the profile, or how its scales
    /// fall outside the working range.
    pub(crate) fn plan(
        law: Law<T>,
        distance: T,
        a_max: T,
        v_max: Option<T>,
    ) -> Result<Self, OffRange> {
        if distance == T::zero() {
            return Ok(Self::rest(law, T::zero()));
        }
        let (k, g) = unit_shape(&law);
        // Distance scales as a t^2 K, peak velocity as a t G.
        let t = (distance / (a_max * k)).sqrt();
        let (a, t, cruise, by_velocity) = match v_max {
            Some(v) if a_max * t * g > v => {
                if law.has_cruise() {
                    let t = v / (a_max * g);
                    let cruise = (distance - a_max * t * t * k) / v;
                    (a_max, t, cruise.max(T::zero()), true)
                } else {
                    let t = distance * g / (k * v);
                    (distance / (k * t * t), t, T::zero(), true)
                }
            }
            _ => (a_max, t, T::zero(), false),
        };
        let range = WorkingRange::<T>::of_scalar();
        if !(t >= range.duration.min) {
            return Err(OffRange::Short { by_velocity });
        }
        if !(t + cruise <= range.duration.max) {
            return Err(OffRange::Long { by_velocity });
        }
        if !range.acceleration.contains(a) {
            return Err(OffRange::Weak);
        }
        Ok(Self::from_builder(law, distance, law.build(a, t, cruise)))
    }

    /// Plans the motion of `distance` (>= 0) that takes exactly
    /// `duration` (s, >= 0), with an optional peak-velocity limit.
    ///
    /// For a cruise law whose no-cruise peak velocity exceeds `v_max`,
    /// the peak acceleration is solved from
    /// `T = v/(a G) + (L - K v^2/(a G^2)) / v`, i.e.
    /// `a = v (G - K) / (G^2 (T - L/v))`; this needs `v_max T > L`.
    /// The other laws cannot cruise and report an impossible duration.
    ///
    /// Inputs and the planned profile must lie in the working range of
    /// the scalar type ([`WorkingRange`], module docs): outside it the
    /// error names `distance`, `duration` or `v_max`
    /// ([`Error::OutOfRange`]).
    pub fn from_duration(
        law: Law<T>,
        distance: T,
        duration: T,
        v_max: Option<T>,
    ) -> Result<Self, Error> {
        law.validate()?;
        let distance = self::distance(distance, "distance")?;
        let duration = non_negative(duration, "duration")?;
        let v_max = v_max.map(|v| velocity_limit(v, "v_max")).transpose()?;
        let range = WorkingRange::<T>::of_scalar();
        if duration > range.duration.max || (duration > T::zero() && duration < range.duration.min)
        {
            return Err(Error::out_of_range("duration", reason::DURATION));
        }
        if distance == T::zero() {
            return Ok(Self::rest(law, duration));
        }
        if duration == T::zero() {
            return Err(Error::ImpossibleDuration {
                param: Param::new("duration"),
            });
        }
        let (k, g) = unit_shape(&law);
        let a = distance / (k * duration * duration);
        let (a, t, cruise) = match v_max {
            Some(v) if a * duration * g > v => {
                if !law.has_cruise() || v * duration <= distance {
                    return Err(Error::ImpossibleDuration {
                        param: Param::new("duration"),
                    });
                }
                let a = v * (g - k) / (g * g * (duration - distance / v));
                let t = v / (a * g);
                (a, t, (duration - t).max(T::zero()))
            }
            _ => (a, duration, T::zero()),
        };
        if a < range.acceleration.min {
            return Err(Error::out_of_range("distance", reason::DISTANCE_CREEP));
        }
        if !(a <= range.acceleration.max && t >= range.duration.min) {
            return Err(Error::out_of_range("duration", reason::DURATION_SHORT));
        }
        Ok(Self::from_builder(law, distance, law.build(a, t, cruise)))
    }

    /// The law this profile follows.
    pub fn law(&self) -> Law<T> {
        self.law
    }

    /// Distance of the move (m or rad).
    pub fn distance(&self) -> T {
        self.distance
    }

    /// Duration of the move (s).
    pub fn duration(&self) -> T {
        self.duration
    }

    /// The closed-form segments, in time order.
    pub fn segments(&self) -> &[Segment<T>] {
        &self.segments[..self.len]
    }

    /// The duration of each segment of [`Profile::segments`] (s), as
    /// built. A segment is evaluated on `[0, duration]` of its local time
    /// only: a time between its start and the next segment's that is
    /// later than its own end (by the rounding of the start times, which
    /// resolve to epsilon of the profile's duration) is taken at its end,
    /// so that a piece shorter than that resolution is never evaluated
    /// off its own interval.
    pub fn segment_durations(&self) -> &[T] {
        &self.lengths[..self.len]
    }

    /// The index of the segment that holds time `t` (s, `0 < t <
    /// duration`), the segment and its local time there, clamped to the
    /// segment's own duration. A profile without segments (a rest) gives
    /// an empty segment, whose state is zero.
    #[inline(always)]
    fn local(&self, t: T) -> (usize, &Segment<T>, T) {
        let i = self.lookup.find(t);
        let seg = &self.segments[i];
        (i, seg, within(t - seg.start, self.lengths[i]))
    }

    /// Exact state at time `t` (s). Before the start (and for NaN) the
    /// move rests at 0; from `duration` on it rests at `distance`.
    #[inline]
    pub fn state(&self, t: T) -> MotionState<T> {
        if !(t > T::zero()) {
            return MotionState::default_zero();
        }
        if t >= self.duration {
            return MotionState {
                s: self.distance,
                ..MotionState::default_zero()
            };
        }
        let (_, seg, u) = self.local(t);
        seg.state(u)
    }

    /// Distance travelled at time `t` (s): `state(t).s`, computed alone.
    #[inline(always)]
    pub fn position(&self, t: T) -> T {
        if !(t > T::zero()) {
            return T::zero();
        }
        if t >= self.duration {
            return self.distance;
        }
        let (i, seg, u) = self.local(t);
        seg.position_as(u, self.lookup.shape(i))
    }

    /// [`Profile::position`] at every time of `t` (s) into `s` (m), which
    /// must be as long: the same values, bit for bit. When every time is
    /// before the start, after the end, or inside one polynomial segment (a
    /// block of a fixed-period stream, mostly), the block is filled or the
    /// polynomial evaluated for all times side by side.
    #[inline(always)]
    pub fn positions(&self, t: &[T], s: &mut [T]) {
        let zero = T::zero();
        if let Some(rest) = self.resting(t) {
            s.fill(rest);
            return;
        }
        match self.polynomial_segment(t) {
            Some((i, seg, length)) => {
                // Horner's scheme from the degree the segment's shape
                // needs: the value of `position`, bit for bit (for finite
                // u, which `inside` guarantees; see `Shape`), in fewer
                // steps (degree 5 or 2 for the trapezoids).
                let p = &seg.poly;
                let top = self.lookup.shape(i).degree();
                let mut u = [zero; BLOCK];
                for (s, t) in s.chunks_mut(BLOCK).zip(t.chunks(BLOCK)) {
                    for (u, &t) in u.iter_mut().zip(t) {
                        *u = within(t - seg.start, length);
                    }
                    s.fill(p[top]);
                    for &ck in p[..top].iter().rev() {
                        for (s, &u) in s.iter_mut().zip(&u) {
                            *s = *s * u + ck;
                        }
                    }
                }
            }
            None => {
                for (s, &t) in s.iter_mut().zip(t) {
                    *s = self.position(t);
                }
            }
        }
    }

    /// The position (m) if every time of `t` (s) is one at rest: 0 for
    /// `!(t > 0)` (NaN included), the distance from the duration on.
    #[inline(always)]
    fn resting(&self, t: &[T]) -> Option<T> {
        let zero = T::zero();
        if t.iter().fold(true, |all, &t| all & !(t > zero)) {
            Some(zero)
        } else if t.iter().fold(true, |all, &t| all & (t >= self.duration)) {
            Some(self.distance)
        } else {
            None
        }
    }

    /// The segment that holds every time of `t` (s) if it has no
    /// harmonic term, with its duration: where `position` and `state`
    /// evaluate its polynomial for each of them.
    #[inline(always)]
    fn polynomial_segment(&self, t: &[T]) -> Option<(usize, &Segment<T>, T)> {
        let zero = T::zero();
        let segments = self.segments();
        let &t0 = t.first()?;
        // The segment of t0 where 0 < t0 < duration; `inside` refuses the
        // rest (and a rest profile has no segments to get).
        let i = self.lookup.find(t0);
        let seg = segments.get(i)?;
        let end = segments.get(i + 1).map_or(self.duration, |n| n.start);
        // `position` and `state` take this segment for t in [start, end)
        // with t > 0 and t < duration (false for NaN).
        let inside = t.iter().fold(true, |all, &t| {
            all & (t > zero) & (t >= seg.start) & (t < end)
        });
        let &length = self.segment_durations().get(i)?;
        (inside && seg.harmonic.amplitude == zero).then_some((i, seg, length))
    }

    /// Position, velocity and acceleration of [`Profile::state`] at each
    /// of the [`BLOCK`] times `t` (s): the same values, bit for bit,
    /// evaluated side by side when the block lies in one polynomial
    /// segment.
    #[inline(always)]
    pub(crate) fn state_block(&self, t: &[T; BLOCK]) -> [[T; BLOCK]; 3] {
        let mut out = [[T::zero(); BLOCK]; 3];
        if let Some(rest) = self.resting(t) {
            out[0] = [rest; BLOCK];
            return out;
        }
        // In one polynomial segment its polynomial side by side (the jerk,
        // unused, folds away); else lane by lane.
        let mut put = |k: usize, m: MotionState<T>| {
            (out[0][k], out[1][k], out[2][k]) = (m.s, m.v, m.a);
        };
        match self.polynomial_segment(t) {
            Some((_, seg, length)) => {
                for (k, &t) in t.iter().enumerate() {
                    put(k, seg.polynomial_state(within(t - seg.start, length)));
                }
            }
            None => {
                for (k, &t) in t.iter().enumerate() {
                    put(k, self.state(t));
                }
            }
        }
        out
    }

    /// Peak |v|, |a| and |j| over the move, found per segment by a scan
    /// of 64 samples refined by golden-section search; the jerk peak is
    /// `None` when the acceleration jumps at a segment boundary or at
    /// either end.
    pub fn peaks(&self) -> Peaks<T> {
        let mut peaks = Peaks {
            v: T::zero(),
            a: T::zero(),
            j: Some(T::zero()),
        };
        let segs = self.segments();
        let mut jerk = T::zero();
        let mut jump = T::zero();
        let mut prev_a = T::zero();
        for (seg, &d) in segs.iter().zip(self.segment_durations()) {
            peaks.v = peaks.v.max(segment_peak(seg, d, |m| m.v));
            peaks.a = peaks.a.max(segment_peak(seg, d, |m| m.a));
            jerk = jerk.max(segment_peak(seg, d, |m| m.j));
            jump = jump.max((seg.state(T::zero()).a - prev_a).abs());
            prev_a = seg.state(d).a;
        }
        jump = jump.max(prev_a.abs());
        if jump > c::<T>(1e-6) * peaks.a {
            peaks.j = None;
        } else {
            peaks.j = Some(jerk);
        }
        peaks
    }
}

/// Peak of |quantity| over one segment of length `d`.
fn segment_peak<T: Real>(seg: &Segment<T>, d: T, q: impl Fn(&MotionState<T>) -> T) -> T {
    let f = |u: T| q(&seg.state(u)).abs();
    crate::maximize::maximize(f, T::zero(), d, 64)
}

/// Dimensionless coefficients of a law, measured on its profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients<T> {
    /// `Cv = v_peak T / L`.
    pub cv: T,
    /// `Ca = a_peak T^2 / L`.
    pub ca: T,
    /// `Cj = j_peak T^3 / L`; `None` when the acceleration jumps (the
    /// jerk is then unbounded).
    pub cj: Option<T>,
}

impl<T: Real> Law<T> {
    /// Coefficients Cv, Ca, Cj, measured on the law's own profile (of
    /// unit distance and duration).
    pub fn coefficients(&self) -> Result<Coefficients<T>, Error> {
        let unit = Profile::from_duration(*self, T::one(), T::one(), None)?;
        let p = unit.peaks();
        Ok(Coefficients {
            cv: p.v,
            ca: p.a,
            cj: p.j,
        })
    }
}
