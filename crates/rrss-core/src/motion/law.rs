//! Point-to-point motion laws (paper section 3) as closed-form shapes.
//!
//! Each law is an acceleration shape of peak value `a` on a time scale
//! `t`; [`super::Profile`] scales it to a distance and a peak
//! acceleration or a duration. Dimensionless coefficients (for a move of
//! length L and duration T): `Cv = v_peak T / L`, `Ca = a_peak T^2 / L`,
//! `Cj = j_peak T^3 / L`.
//!
//! | law | Ca | Cv | Cj |
//! |---|---|---|---|
//! | 3-4-5 polynomial | 10/sqrt(3) = 5.7735 | 15/8 | 60 |
//! | 4-5-6-7 polynomial | 7.5132 | 35/16 | 52.5 |
//! | cycloidal | 2 pi | 2 | 4 pi^2 |
//! | modified sine | 4 pi^2/(4 + pi) = 5.5280 | 4 pi/(4 + pi) = 1.7596 | 69.47 |
//! | modified trapezoid | 8 pi/(2 + pi) = 4.8881 | 2 | 61.43 |
//! | constant acceleration | 4 | 2 | unbounded |
//! | 345-corrected trapezoid (default) | 80/(7 sqrt(3) + 5) = 4.6717 | 1.9266 | 97.1 |
//!
//! The coefficients reported by [`Law::coefficients`] are not typed in:
//! they are measured on the law's own closed-form profile
//! ([`Profile`](super::Profile)).

use super::segment::Builder;
use crate::real::{c, Real};
use crate::Error;

/// A point-to-point motion law.
///
/// Named by [`LAW_NAMES`] ([`Law::name`], [`Law::from_name`]). With the
/// `serde` feature a law is its name (`"cycloidal"`), and the
/// 345-corrected trapezoid its name with its parameter
/// (`{ "345-corrected": { "lambda1": 0.2023 } }`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law<T> {
    /// 3-4-5 polynomial `s = L (10 tau^3 - 15 tau^4 + 6 tau^5)` (paper eq. 7, 9).
    Polynomial345,
    /// 4-5-6-7 polynomial `s = L (35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7)`.
    Polynomial4567,
    /// Cycloidal (sine acceleration) `s = L (tau - sin(2 pi tau) / (2 pi))`.
    Cycloidal,
    /// Modified sine: sine ramps on the first and last eighth, one slow
    /// cosine over the middle three quarters.
    ModifiedSine,
    /// Classic modified trapezoid cam law (the paper's 修正梯形, eq. 10):
    /// sine ramp, constant, cosine, constant, sine ramp on the
    /// 1/8, 1/4, 1/4, 1/4, 1/8 split of the duration.
    ModifiedTrapezoid,
    /// Constant acceleration (bang-bang, eq. 8); with a velocity limit it
    /// becomes the trapezoidal velocity profile.
    ConstantAcceleration,
    /// The 345-corrected trapezoid of paper eq. 11-17: 345 rising
    /// quarter, constant-acceleration hold, 345 middle, optional cruise,
    /// and the mirror image.
    Corrected345 {
        /// Share of the distance covered by the six 3-4-5 pieces when the
        /// profile has no cruise (the paper's lambda1, in [0, 1]).
        /// 0 is constant acceleration, 1 the pure 3-4-5 polynomial.
        lambda1: T,
    },
}

/// Names of the laws, as accepted by [`Law::from_name`].
pub const LAW_NAMES: [&str; 7] = [
    "345",
    "4567",
    "cycloidal",
    "modified-sine",
    "modified-trapezoid",
    "constant-acceleration",
    "345-corrected",
];

/// serde of [`Law`] through [`LAW_NAMES`]: the unit variants by name, the
/// 345-corrected trapezoid as a struct variant with its `lambda1`.
#[cfg(feature = "serde")]
mod serde_names {
    use super::{Law, LAW_NAMES};
    use crate::real::Real;
    use core::fmt;
    use core::marker::PhantomData;
    use serde::de::{self, EnumAccess, VariantAccess, Visitor};
    use serde::ser::SerializeStructVariant;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Index of [`Law::Corrected345`] in [`LAW_NAMES`].
    const CORRECTED: usize = 6;

    impl<T: Serialize> Serialize for Law<T> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            // `index` < 7, so the cast is exact.
            let index = self.index() as u32;
            match self {
                Law::Corrected345 { lambda1 } => {
                    let mut v = s.serialize_struct_variant("Law", index, self.name(), 1)?;
                    v.serialize_field("lambda1", lambda1)?;
                    v.end()
                }
                _ => s.serialize_unit_variant("Law", index, self.name()),
            }
        }
    }

    /// A law's position in [`LAW_NAMES`], read from its name.
    struct Tag(usize);

    impl<'de> Deserialize<'de> for Tag {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct Names;
            impl Visitor<'_> for Names {
                type Value = Tag;
                fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                    f.write_str("a motion law name")
                }
                fn visit_str<E: de::Error>(self, v: &str) -> Result<Tag, E> {
                    LAW_NAMES
                        .iter()
                        .position(|n| *n == v)
                        .map(Tag)
                        .ok_or_else(|| E::unknown_variant(v, &LAW_NAMES))
                }
                fn visit_u64<E: de::Error>(self, v: u64) -> Result<Tag, E> {
                    match usize::try_from(v) {
                        Ok(i) if i < LAW_NAMES.len() => Ok(Tag(i)),
                        _ => Err(E::invalid_value(
                            de::Unexpected::Unsigned(v),
                            &"a law index below 7",
                        )),
                    }
                }
            }
            d.deserialize_identifier(Names)
        }
    }

    /// The data of the 345-corrected variant.
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Corrected<T> {
        lambda1: T,
    }

    impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Law<T> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct Laws<T>(PhantomData<T>);
            impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for Laws<T> {
                type Value = Law<T>;
                fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                    f.write_str("a motion law name, or { \"345-corrected\": { \"lambda1\": .. } }")
                }
                fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Law<T>, A::Error> {
                    let (Tag(i), v) = data.variant()?;
                    if i == CORRECTED {
                        let c: Corrected<T> = v.newtype_variant()?;
                        return Ok(Law::Corrected345 { lambda1: c.lambda1 });
                    }
                    v.unit_variant()?;
                    Law::all()
                        .get(i)
                        .copied()
                        .ok_or_else(|| de::Error::custom("law index out of range"))
                }
            }
            d.deserialize_enum("Law", &LAW_NAMES, Laws(PhantomData))
        }
    }
}

/// sqrt(3), written out once.
const SQRT3: f64 = 1.732_050_807_568_877_2;
/// Peak of the 3-4-5 acceleration shape `60 s - 180 s^2 + 120 s^3`,
/// reached at `s = (3 - sqrt(3)) / 6`: `10 / sqrt(3)`.
const PEAK_345: f64 = 10.0 / SQRT3;
/// Where the 3-4-5 acceleration peaks, as a fraction of its period.
const TAU1: f64 = (3.0 - SQRT3) / 6.0;

impl<T: Real> Law<T> {
    /// The paper's default 345-corrected trapezoid, `T_M = 2 T_M345`
    /// (eq. 16-17): the 3-4-5 pieces take half the move time.
    pub fn corrected345() -> Self {
        Law::Corrected345 {
            lambda1: lambda1_from_fraction(c(0.5)),
        }
    }

    /// Every law, in the order of [`LAW_NAMES`] (the 345-corrected
    /// trapezoid as [`Law::corrected345`]).
    pub fn all() -> [Self; 7] {
        [
            Law::Polynomial345,
            Law::Polynomial4567,
            Law::Cycloidal,
            Law::ModifiedSine,
            Law::ModifiedTrapezoid,
            Law::ConstantAcceleration,
            Law::corrected345(),
        ]
    }

    /// Looks a law up by its name in [`LAW_NAMES`] (`345-corrected` is
    /// the paper's default variant).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::all().into_iter().find(|l| l.name() == name)
    }
}

impl<T> Law<T> {
    /// Position of the law in [`LAW_NAMES`].
    pub const fn index(&self) -> usize {
        match self {
            Law::Polynomial345 => 0,
            Law::Polynomial4567 => 1,
            Law::Cycloidal => 2,
            Law::ModifiedSine => 3,
            Law::ModifiedTrapezoid => 4,
            Law::ConstantAcceleration => 5,
            Law::Corrected345 { .. } => 6,
        }
    }

    /// The law's name in [`LAW_NAMES`].
    pub const fn name(&self) -> &'static str {
        LAW_NAMES[self.index()]
    }
}

impl<T: Real> Law<T> {
    /// Checks the law's parameter: `lambda1` in [0, 1], and not in
    /// `(0, lambda1_min)` ([`Law::lambda1_min`]).
    pub fn validate(&self) -> Result<(), Error> {
        if let Law::Corrected345 { lambda1 } = *self {
            let l = crate::real::finite(lambda1, "lambda1")?;
            if !(l >= T::zero() && l <= T::one()) {
                return Err(Error::out_of_range("lambda1", "must lie in [0, 1]"));
            }
            if l > T::zero() && l < Self::lambda1_min() {
                return Err(Error::out_of_range(
                    "lambda1",
                    "too small to resolve in this scalar type (below about 1.6e-16 in f64, 8.2e-8 in f32): use 0, the constant-acceleration end",
                ));
            }
        }
        Ok(())
    }

    /// The smallest positive `lambda1` the scalar type resolves: the one
    /// whose 3-4-5 pieces take a share `f = sqrt(epsilon)` of the
    /// accelerating time (1.6e-16 in f64, 8.2e-8 in f32). Below it the
    /// pieces would be shorter than the resolution of the move's times
    /// (about epsilon of the duration) times `1 / sqrt(epsilon)`, their
    /// states would be evaluated off their own interval, and their jerk
    /// coefficients `a / (f t)^3` overflow; such values are refused rather
    /// than rounded to the bang-bang end, which they approach as
    /// `sqrt(lambda1)`.
    pub fn lambda1_min() -> T {
        lambda1_from_fraction(T::default_epsilon().sqrt())
    }

    /// True for the laws that take a cruise phase under a velocity limit
    /// (the others are stretched in time instead).
    pub fn has_cruise(&self) -> bool {
        matches!(self, Law::ConstantAcceleration | Law::Corrected345 { .. })
    }

    /// Builds the shape with peak acceleration `a` on the time scale `t`
    /// (the whole duration, or for the cruise laws the accelerating plus
    /// decelerating time), with a cruise of `cruise` seconds at the peak
    /// velocity in the middle (cruise laws only).
    pub(crate) fn build(&self, a: T, t: T, cruise: T) -> Builder<T> {
        let mut b = Builder::new();
        let z = T::zero();
        let pi = T::pi();
        match *self {
            Law::Polynomial345 => b.poly(t, cubic345(a, t, z)),
            Law::Polynomial4567 => {
                // S''(tau) = 420 tau^2 - 1680 tau^3 + 2100 tau^4 - 840 tau^5,
                // scaled to peak `a` at tau* = (5 - sqrt 5) / 10 (root of S''').
                let k = peak_4567::<T>();
                let s = a / k;
                let (t2, t3) = (t * t, t * t * t);
                b.poly(
                    t,
                    [
                        z,
                        z,
                        s * c(420.0) / t2,
                        -s * c(1680.0) / t3,
                        s * c(2100.0) / (t2 * t2),
                        -s * c(840.0) / (t2 * t3),
                    ],
                );
            }
            Law::Cycloidal => b.sine(t, a, c::<T>(2.0) * pi / t, z),
            Law::ModifiedSine => {
                let w = c::<T>(4.0) * pi / t;
                let half_pi = T::frac_pi_2();
                b.sine(t / c(8.0), a, w, z);
                b.sine(t * c(0.75), a, w / c(3.0), half_pi);
                b.sine(t / c(8.0), a, w, -half_pi);
            }
            Law::ModifiedTrapezoid => {
                let w = c::<T>(4.0) * pi / t;
                let half_pi = T::frac_pi_2();
                b.sine(t / c(8.0), a, w, z);
                b.constant(t / c(4.0), a);
                b.sine(t / c(4.0), a, w, half_pi);
                b.constant(t / c(4.0), -a);
                b.sine(t / c(8.0), a, w, -half_pi);
            }
            Law::ConstantAcceleration => corrected(&mut b, a, t, cruise, z),
            Law::Corrected345 { lambda1 } => {
                corrected(&mut b, a, t, cruise, fraction_from_lambda1(lambda1))
            }
        }
        b
    }
}

/// Acceleration polynomial (in local time u) of the 3-4-5 shape of
/// period `t345` and peak `a`, starting at phase `s0` of its period:
/// the Taylor expansion of `a h(s0 + u/t345)` with
/// `h(s) = (60 s - 180 s^2 + 120 s^3) / (10/sqrt 3)`.
fn cubic345<T: Real>(a: T, t345: T, s0: T) -> [T; 6] {
    let k = a / c::<T>(PEAK_345);
    let h0 = k * s0 * (c::<T>(60.0) - c::<T>(180.0) * s0 + c::<T>(120.0) * s0 * s0);
    let h1 = k * (c::<T>(60.0) - c::<T>(360.0) * s0 + c::<T>(360.0) * s0 * s0);
    let h2 = k * (c::<T>(-180.0) + c::<T>(360.0) * s0);
    let h3 = k * c::<T>(120.0);
    let z = T::zero();
    [
        h0,
        h1 / t345,
        h2 / (t345 * t345),
        h3 / (t345 * t345 * t345),
        z,
        z,
    ]
}

/// The 345-corrected trapezoid (eq. 12 with the cruise of eq. 11-13):
/// `f` is the share of the accelerating-plus-decelerating time `t` spent
/// in 3-4-5 pieces, so the 3-4-5 period is `T_M345 = f t` and each
/// constant-acceleration hold lasts `(1 - f) t / 2`.
///
/// A share below the scalar's epsilon is taken as 0, the constant
/// acceleration end of the family: its 3-4-5 pieces would last less than
/// the resolution of the move's times, and their jerk coefficients
/// (`a / (f t)^3`) would overflow. The family is thereby continuous down
/// to bang-bang (the profile's states differ from it by O(f)).
fn corrected<T: Real>(b: &mut Builder<T>, a: T, t: T, cruise: T, f: T) {
    let f = if f > T::default_epsilon() {
        f
    } else {
        T::zero()
    };
    let t345 = f * t;
    let hold = (T::one() - f) * t / c(2.0);
    let tau1: T = c(TAU1);
    let half: T = c(0.5);
    let one = T::one();
    let piece = |b: &mut Builder<T>, from: T, to: T| {
        if t345 > T::zero() {
            b.poly((to - from) * t345, cubic345(a, t345, from));
        }
    };
    piece(b, T::zero(), tau1);
    b.constant(hold, a);
    piece(b, tau1, half);
    b.constant(cruise, T::zero());
    piece(b, half, one - tau1);
    b.constant(hold, -a);
    piece(b, one - tau1, one);
}

/// Peak of the 4-5-6-7 acceleration shape S''(tau) at tau* = (5 - sqrt 5)/10.
fn peak_4567<T: Real>() -> T {
    let x: T = (c::<T>(5.0) - c::<T>(5.0).sqrt()) / c(10.0);
    let x2 = x * x;
    x2 * (c::<T>(420.0) - c::<T>(1680.0) * x + c::<T>(2100.0) * x2 - c::<T>(840.0) * x2 * x)
}

/// Distance covered by the 345-corrected trapezoid without cruise, per
/// unit peak acceleration and unit squared time, as a function of the
/// 3-4-5 time share `f` (the reciprocal of its Ca):
///
/// ```text
/// K(f) = sqrt(3)/10 f^2 + sqrt(3)/4 f (1 - f) + (1 - f)^2 / 4
/// ```
///
/// The three terms are the six 3-4-5 pieces (a whole 3-4-5 motion of
/// period f), the two offset rectangles `2 s_rect` of eq. 13, and the two
/// holds (`lambda2`). f = 1/2 gives `(7 sqrt 3 + 5)/80`, i.e. Ca = 4.6717.
pub fn unit_distance_corrected<T: Real>(f: T) -> T {
    let s3: T = c(SQRT3);
    let g = T::one() - f;
    s3 / c(10.0) * f * f + s3 / c(4.0) * f * g + g * g / c(4.0)
}

/// The paper's lambda1 (share of the distance in 3-4-5 pieces, no cruise)
/// for a 3-4-5 time share `f = T_M345 / T_M`:
/// `lambda1 = (sqrt(3)/10 f^2) / K(f)`. f = 1/2 gives
/// `2 sqrt(3) / (7 sqrt(3) + 5) = 0.2023` (the paper rounds to 0.2).
pub fn lambda1_from_fraction<T: Real>(f: T) -> T {
    let k = unit_distance_corrected(f);
    if k > T::zero() {
        c::<T>(SQRT3) / c(10.0) * f * f / k
    } else {
        T::zero()
    }
}

/// Inverse of [`lambda1_from_fraction`]: with `rho = (1 - f) / (2 f)` the
/// hold length per 3-4-5 period, `lambda1 = (sqrt 3/10) / (sqrt 3/10 +
/// sqrt 3/2 rho + rho^2)`, a quadratic in rho:
/// `rho = (-sqrt 3/2 + sqrt(3/4 + 4 sqrt 3/10 (1/lambda1 - 1))) / 2`,
/// and `f = 1 / (1 + 2 rho)`.
pub fn fraction_from_lambda1<T: Real>(lambda1: T) -> T {
    if !(lambda1 > T::zero()) {
        return T::zero();
    }
    let s3: T = c(SQRT3);
    let disc = c::<T>(0.75) + c::<T>(4.0) * s3 / c(10.0) * (T::one() / lambda1 - T::one());
    let rho = (disc.max(T::zero()).sqrt() - s3 / c(2.0)) / c(2.0);
    T::one() / (T::one() + c::<T>(2.0) * rho.max(T::zero()))
}
