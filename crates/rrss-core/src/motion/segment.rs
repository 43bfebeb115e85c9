//! Closed-form segments: the pieces every motion law is built from.
//!
//! Every law in [`super::law`] is built as a sequence of at most
//! [`MAX_SEGMENTS`] segments. In local time `u = t - start` a segment's
//! position is a degree-7 polynomial plus one optional harmonic term,
//!
//! ```text
//! s(u) = sum_k c_k u^k + h sin(omega u + phi)
//! ```
//!
//! so position, velocity, acceleration and jerk are exact closed forms.
//! Segments are chained at build time (by the crate-private `Builder`): each starts from the
//! exact end state of the previous one, so s and v are continuous by
//! construction (and a too, for the laws whose acceleration shapes meet).

use crate::real::{c, Real};

/// Most segments any law needs (the 345-corrected trapezoid with cruise).
pub const MAX_SEGMENTS: usize = 7;

/// Position, velocity, acceleration and jerk along the path of one move
/// (m, m/s, m/s^2, m/s^3, or rad and its derivatives for a rotation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionState<T> {
    /// Distance travelled.
    pub s: T,
    /// Velocity.
    pub v: T,
    /// Acceleration.
    pub a: T,
    /// Jerk.
    pub j: T,
}

/// A harmonic position term `amplitude * sin(omega * u + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic<T> {
    /// Amplitude of the position term (m).
    pub amplitude: T,
    /// Angular frequency (rad/s).
    pub omega: T,
    /// Phase at the segment start (rad).
    pub phase: T,
}

/// One closed-form piece of a motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<T> {
    /// Start time of the segment (s).
    pub start: T,
    /// Position polynomial coefficients in local time (SI units per s^k).
    pub poly: [T; 8],
    /// Optional harmonic term (amplitude 0 when absent).
    pub harmonic: Harmonic<T>,
}

impl<T: Real> Segment<T> {
    pub(crate) fn empty() -> Self {
        let z = T::zero();
        Segment {
            start: z,
            poly: [z; 8],
            harmonic: Harmonic {
                amplitude: z,
                omega: z,
                phase: z,
            },
        }
    }

    /// Exact state at local time `u` (s after the segment start).
    #[inline]
    pub fn state(&self, u: T) -> MotionState<T> {
        let mut out = self.polynomial_state(u);
        let h = &self.harmonic;
        if h.amplitude != T::zero() {
            let (sn, cs) = (h.omega * u + h.phase).sin_cos();
            let w = h.omega;
            out.s += h.amplitude * sn;
            out.v += h.amplitude * w * cs;
            out.a -= h.amplitude * w * w * sn;
            out.j -= h.amplitude * w * w * w * cs;
        }
        out
    }

    /// The polynomial part of [`Segment::state`] at local time `u`:
    /// branch-free, so that a block of times is evaluated side by side.
    #[inline(always)]
    pub(crate) fn polynomial_state(&self, u: T) -> MotionState<T> {
        // Horner's scheme for the value and first three derivatives:
        // after the loop s, v, a2, j6 are p, p', p''/2, p'''/6.
        let p = &self.poly;
        let (mut s, mut v, mut a2, mut j6) = (p[7], T::zero(), T::zero(), T::zero());
        for &ck in p[..7].iter().rev() {
            j6 = j6 * u + a2;
            a2 = a2 * u + v;
            v = v * u + s;
            s = s * u + ck;
        }
        MotionState {
            s,
            v,
            a: a2 * c(2.0),
            j: j6 * c(6.0),
        }
    }

    /// The time scale (s) on which this segment's acceleration can turn,
    /// for a segment lasting `duration`: a quarter period of its harmonic
    /// term, or its duration divided by the degree of its acceleration
    /// polynomial (the duration itself when the acceleration is linear or
    /// constant). A sampler that takes a few samples per such time sees
    /// every bump of the segment's acceleration and jerk.
    pub fn feature_time(&self, duration: T) -> T {
        let zero = T::zero();
        let h = &self.harmonic;
        if h.amplitude != zero && h.omega != zero {
            return duration.min(T::frac_pi_2() / h.omega.abs());
        }
        let degree = self.poly.iter().rposition(|&c| c != zero).unwrap_or(0);
        // Position degree k: acceleration degree k - 2.
        if degree > 3 {
            duration / c((degree - 2) as f64)
        } else {
            duration
        }
    }

    /// The position polynomial at local time `u` (Horner's scheme).
    #[inline(always)]
    fn polynomial(&self, u: T) -> T {
        horner::<T, 7>(&self.poly, u)
    }

    /// Position only at local time `u`: the first component of
    /// [`Segment::state`] at a quarter of its cost (the setpoint stream's
    /// positions-only path).
    #[inline]
    pub fn position(&self, u: T) -> T {
        let mut s = self.polynomial(u);
        let h = &self.harmonic;
        if h.amplitude != T::zero() {
            // sin_cos, not sin, so that the value is bit-identical to `state`.
            s += h.amplitude * (h.omega * u + h.phase).sin_cos().0;
        }
        s
    }

    /// [`Segment::position`] evaluated as its `shape` allows: the same
    /// value, bit for bit.
    #[inline(always)]
    pub(crate) fn position_as(&self, u: T, shape: Shape) -> T {
        match shape {
            Shape::Quadratic => horner::<T, 2>(&self.poly, u),
            Shape::Quintic => horner::<T, 5>(&self.poly, u),
            Shape::Septic => self.polynomial(u),
            Shape::Harmonic => self.position(u),
        }
    }
}

/// `sum_k p_k u^k` for k up to `N`, by Horner's scheme from `p_N`.
///
/// When the coefficients above `N` are zero this is the value of the
/// scheme from `p_7`, bit for bit, for finite `u`: up to the highest
/// nonzero coefficient that scheme only carries signed zeros, which adding
/// that coefficient removes; below it both take the same steps.
#[inline(always)]
fn horner<T: Real, const N: usize>(p: &[T; 8], u: T) -> T {
    let mut s = p[N];
    for &ck in p[..N].iter().rev() {
        s = s * u + ck;
    }
    s
}

/// How the position of a segment is evaluated: Horner's scheme from its
/// degree-2, degree-5 or degree-7 coefficient (the trapezoid's constant
/// acceleration, the 3-4-5 pieces, the rest), or with its harmonic term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    Quadratic,
    Quintic,
    Septic,
    Harmonic,
}

impl Shape {
    /// The degree Horner's scheme starts from.
    pub(crate) fn degree(self) -> usize {
        match self {
            Shape::Quadratic => 2,
            Shape::Quintic => 5,
            Shape::Septic | Shape::Harmonic => 7,
        }
    }

    /// The cheapest shape that evaluates `seg` with the bits of
    /// [`Segment::position`].
    fn of<T: Real>(seg: &Segment<T>) -> Self {
        let zero = T::zero();
        if seg.harmonic.amplitude != zero {
            return Shape::Harmonic;
        }
        // All zero: from p_7, like `Segment::position`, whose signed
        // zero the shorter schemes would not reproduce.
        match seg.poly.iter().rposition(|&ck| ck != zero) {
            Some(0..=2) => Shape::Quadratic,
            Some(3..=5) => Shape::Quintic,
            _ => Shape::Septic,
        }
    }
}

/// What evaluating a chain of segments at one time needs, kept beside
/// them: their start times, in a table of their own for the search, and
/// the shape of each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lookup<T> {
    /// The segments' start times (s), then +inf.
    starts: [T; MAX_SEGMENTS],
    shapes: [Shape; MAX_SEGMENTS],
}

impl<T: Real> Lookup<T> {
    /// The lookup of `segments` (at most [`MAX_SEGMENTS`], in time order).
    pub(crate) fn new(segments: &[Segment<T>]) -> Self {
        let mut lookup = Lookup {
            starts: [c(f64::INFINITY); MAX_SEGMENTS],
            shapes: [Shape::Septic; MAX_SEGMENTS],
        };
        for ((start, shape), seg) in lookup
            .starts
            .iter_mut()
            .zip(lookup.shapes.iter_mut())
            .zip(segments)
        {
            (*start, *shape) = (seg.start, Shape::of(seg));
        }
        lookup
    }

    /// The index of the segment that holds time `t` (s), as [`locate`]:
    /// the last whose start is at most `t`, 0 if none (and for NaN);
    /// always below [`MAX_SEGMENTS`], a padding slot only for `t = +inf`.
    ///
    /// A scan that stops at the first later start, as `locate`'s, but over
    /// a table of the starts alone (one scalar a step, where the segments
    /// are twelve), with no length to check (the +inf padding stops it). A CPU that speculates
    /// predicts where it stops and loads the segment at once: a
    /// branch-free binary search (a chain of three dependent loads and
    /// comparisons) made one evaluation of a profile twice as slow on the
    /// x86-64 host, and cost the Cortex-M4F more at the standard move's
    /// worst setpoint than this scan.
    #[inline(always)]
    pub(crate) fn find(&self, t: T) -> usize {
        let mut i = 0;
        while i + 1 < MAX_SEGMENTS && t >= self.starts[i + 1] {
            i += 1;
        }
        i
    }

    /// The shape of segment `i` (< [`MAX_SEGMENTS`]).
    #[inline(always)]
    pub(crate) fn shape(&self, i: usize) -> Shape {
        self.shapes[i]
    }
}

/// Builds a chain of segments from acceleration shapes, carrying the
/// exact end state of each segment into the next.
pub(crate) struct Builder<T> {
    pub(crate) segments: [Segment<T>; MAX_SEGMENTS],
    /// The duration of each segment (s), as built: not the difference of
    /// two start times, which rounds to the resolution of the later one.
    pub(crate) durations: [T; MAX_SEGMENTS],
    pub(crate) len: usize,
    /// Time, position and velocity at the end of the last segment.
    pub(crate) t: T,
    pub(crate) s: T,
    pub(crate) v: T,
}

impl<T: Real> Builder<T> {
    pub(crate) fn new() -> Self {
        let z = T::zero();
        Builder {
            segments: [Segment::empty(); MAX_SEGMENTS],
            durations: [z; MAX_SEGMENTS],
            len: 0,
            t: z,
            s: z,
            v: z,
        }
    }

    /// Appends a segment of `duration` whose acceleration is
    /// `sum_k acc[k] u^k + b sin(omega u + phase)`.
    ///
    /// Integrating twice from the current end state (s0, v0):
    /// `c_{k+2} = acc[k] / ((k+1)(k+2))`; the harmonic acceleration
    /// `b sin(.)` integrates to the position term `-(b/omega^2) sin(.)`,
    /// whose own value and slope at u = 0 are removed from `c_0`, `c_1`.
    /// Zero-length segments are skipped.
    pub(crate) fn push(&mut self, duration: T, acc: [T; 6], harmonic: Option<(T, T, T)>) {
        if !(duration > T::zero()) || self.len == MAX_SEGMENTS {
            return;
        }
        let mut seg = Segment::empty();
        seg.start = self.t;
        seg.poly[0] = self.s;
        seg.poly[1] = self.v;
        for (k, &ak) in acc.iter().enumerate() {
            let kk: T = c(((k + 1) * (k + 2)) as f64);
            seg.poly[k + 2] = ak / kk;
        }
        if let Some((b, omega, phase)) = harmonic {
            let amplitude = -b / (omega * omega);
            let (sn, cs) = phase.sin_cos();
            seg.poly[0] -= amplitude * sn;
            seg.poly[1] -= amplitude * omega * cs;
            seg.harmonic = Harmonic {
                amplitude,
                omega,
                phase,
            };
        }
        let end = seg.state(duration);
        self.segments[self.len] = seg;
        self.durations[self.len] = duration;
        self.len += 1;
        self.t += duration;
        self.s = end.s;
        self.v = end.v;
    }

    /// Appends a polynomial-acceleration segment.
    pub(crate) fn poly(&mut self, duration: T, acc: [T; 6]) {
        self.push(duration, acc, None);
    }

    /// Appends a constant-acceleration segment.
    pub(crate) fn constant(&mut self, duration: T, a: T) {
        let z = T::zero();
        self.push(duration, [a, z, z, z, z, z], None);
    }

    /// Appends a segment with acceleration `b sin(omega u + phase)`.
    pub(crate) fn sine(&mut self, duration: T, b: T, omega: T, phase: T) {
        self.push(duration, [T::zero(); 6], Some((b, omega, phase)));
    }
}

/// Finds the index of the segment that holds time `t` (0 <= t < end) by
/// a linear scan (at most [`MAX_SEGMENTS`] entries).
#[inline]
pub(crate) fn locate<T: Real>(segments: &[Segment<T>], t: T) -> Option<usize> {
    if segments.is_empty() {
        return None;
    }
    let mut found = 0;
    for (i, seg) in segments.iter().enumerate().skip(1) {
        if t >= seg.start {
            found = i;
        } else {
            break;
        }
    }
    Some(found)
}

impl<T: Real> MotionState<T> {
    /// All zero.
    pub fn default_zero() -> Self {
        MotionState {
            s: T::zero(),
            v: T::zero(),
            a: T::zero(),
            j: T::zero(),
        }
    }
}
