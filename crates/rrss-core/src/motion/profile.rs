//! A planned point-to-point motion of one law over one distance.

use super::law::Law;
use super::segment::{locate, Builder, MotionState, Segment, MAX_SEGMENTS};
use crate::error::{Error, Param};
use crate::lanes::BLOCK;
use crate::real::{c, non_negative, positive, Real};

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
    len: usize,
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

/// What a law's unit shape (peak acceleration 1, time scale 1, no
/// cruise) covers: its distance `K` and its peak (mid-move) velocity `G`.
fn unit_shape<T: Real>(law: &Law<T>) -> (T, T) {
    let b = law.build(T::one(), T::one(), T::zero());
    let half: T = c(0.5);
    let mid = locate(&b.segments[..b.len], half).map_or(T::zero(), |s| s.state(half - s.start).v);
    (b.s, mid)
}

impl<T: Real> Profile<T> {
    fn rest(law: Law<T>, duration: T) -> Self {
        Profile {
            law,
            distance: T::zero(),
            duration,
            segments: [Segment::empty(); MAX_SEGMENTS],
            len: 0,
        }
    }

    fn from_builder(law: Law<T>, distance: T, b: Builder<T>) -> Self {
        Profile {
            law,
            distance,
            duration: b.t,
            segments: b.segments,
            len: b.len,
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
    pub fn from_acceleration(
        law: Law<T>,
        distance: T,
        a_max: T,
        v_max: Option<T>,
    ) -> Result<Self, Error> {
        law.validate()?;
        let distance = non_negative(distance, "distance")?;
        let a_max = positive(a_max, "a_max")?;
        let v_max = v_max.map(|v| positive(v, "v_max")).transpose()?;
        if distance == T::zero() {
            return Ok(Self::rest(law, T::zero()));
        }
        let (k, g) = unit_shape(&law);
        // Distance scales as a t^2 K, peak velocity as a t G.
        let t = (distance / (a_max * k)).sqrt();
        let b = match v_max {
            Some(v) if a_max * t * g > v => {
                if law.has_cruise() {
                    let t = v / (a_max * g);
                    let cruise = (distance - a_max * t * t * k) / v;
                    law.build(a_max, t, cruise.max(T::zero()))
                } else {
                    let t = distance * g / (k * v);
                    law.build(distance / (k * t * t), t, T::zero())
                }
            }
            _ => law.build(a_max, t, T::zero()),
        };
        Ok(Self::from_builder(law, distance, b))
    }

    /// Plans the motion of `distance` (>= 0) that takes exactly
    /// `duration` (s, >= 0), with an optional peak-velocity limit.
    ///
    /// For a cruise law whose no-cruise peak velocity exceeds `v_max`,
    /// the peak acceleration is solved from
    /// `T = v/(a G) + (L - K v^2/(a G^2)) / v`, i.e.
    /// `a = v (G - K) / (G^2 (T - L/v))`; this needs `v_max T > L`.
    /// The other laws cannot cruise and report an impossible duration.
    pub fn from_duration(
        law: Law<T>,
        distance: T,
        duration: T,
        v_max: Option<T>,
    ) -> Result<Self, Error> {
        law.validate()?;
        let distance = non_negative(distance, "distance")?;
        let duration = non_negative(duration, "duration")?;
        let v_max = v_max.map(|v| positive(v, "v_max")).transpose()?;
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
        let b = match v_max {
            Some(v) if a * duration * g > v => {
                if !law.has_cruise() || v * duration <= distance {
                    return Err(Error::ImpossibleDuration {
                        param: Param::new("duration"),
                    });
                }
                let a = v * (g - k) / (g * g * (duration - distance / v));
                let t = v / (a * g);
                law.build(a, t, (duration - t).max(T::zero()))
            }
            _ => law.build(a, duration, T::zero()),
        };
        Ok(Self::from_builder(law, distance, b))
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
        match locate(self.segments(), t) {
            Some(seg) => seg.state(t - seg.start),
            None => MotionState::default_zero(),
        }
    }

    /// Distance travelled at time `t` (s): `state(t).s`, computed alone.
    #[inline]
    pub fn position(&self, t: T) -> T {
        if !(t > T::zero()) {
            return T::zero();
        }
        if t >= self.duration {
            return self.distance;
        }
        locate(self.segments(), t).map_or(T::zero(), |seg| seg.position(t - seg.start))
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
            Some(seg) => {
                // Horner's scheme from the highest nonzero coefficient:
                // the value of `polynomial`, bit for bit (for finite u,
                // which `inside` guarantees, the zero terms above it sum
                // to a signed zero that adding that coefficient removes),
                // in fewer steps (degree 5 or 2 for the trapezoids).
                let p = &seg.poly;
                let top = p.iter().rposition(|&ck| ck != zero).unwrap_or(7);
                let mut u = [zero; BLOCK];
                for (s, t) in s.chunks_mut(BLOCK).zip(t.chunks(BLOCK)) {
                    for (u, &t) in u.iter_mut().zip(t) {
                        *u = t - seg.start;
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
    /// harmonic term: where `position` and `state` evaluate its
    /// polynomial for each of them.
    #[inline(always)]
    fn polynomial_segment(&self, t: &[T]) -> Option<&Segment<T>> {
        let zero = T::zero();
        let segments = self.segments();
        let &t0 = t.first()?;
        let i = segments.iter().rposition(|seg| t0 >= seg.start)?;
        let seg = &segments[i];
        let end = segments.get(i + 1).map_or(self.duration, |n| n.start);
        // `position` and `state` take this segment for t in [start, end)
        // with t > 0 and t < duration (false for NaN).
        let inside = t.iter().fold(true, |all, &t| {
            all & (t > zero) & (t >= seg.start) & (t < end)
        });
        (inside && seg.harmonic.amplitude == zero).then_some(seg)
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
            Some(seg) => {
                for (k, &t) in t.iter().enumerate() {
                    put(k, seg.polynomial_state(t - seg.start));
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
        for (i, seg) in segs.iter().enumerate() {
            let end = segs.get(i + 1).map_or(self.duration, |n| n.start);
            let d = end - seg.start;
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
