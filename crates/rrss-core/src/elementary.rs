//! A branch-free `atan2` for the inverse kinematics, the one
//! transcendental function per chain on the setpoint hot path.
//!
//! The libm and glibc `atan2` take branches on the octant and call out of
//! line; this one is straight-line code that the compiler inlines into
//! the four chains (and may vectorize across them), within 2 ulp of the
//! correctly rounded result in f64 (checked against `std` in the tests).
//!
//! ## Reduction
//! With `lo = min(|x|, |y|)` and `hi = max(|x|, |y|)` the angle
//! `a = atan(lo / hi)` lies in `[0, pi/4]`. For `lo / hi > tan(pi/8)`,
//! `atan(t) = pi/4 + atan((t - 1) / (t + 1))`, and `(t - 1) / (t + 1) =
//! (lo - hi) / (lo + hi)`, so one division leaves an argument `b` with
//! `|b| <= tan(pi/8) = 0.4142`. There `atan(b) = b - b z P(z)`, `z = b^2`,
//! with the degree-10 polynomial `P` of fdlibm's `s_atan.c` (Sun
//! Microsystems, freely redistributable), accurate on `|b| < 7/16`.
//! The octant is then restored: `pi/2 - a` if `|y| > |x|`, `pi - a` if
//! `x < 0`, and the sign of `y`.

use crate::real::{c, Real};

/// fdlibm's `aT[0..10]`: atan(b) = b - b z (aT0 + aT1 z + ... + aT10 z^10).
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];

/// fdlibm's `s_atanf.c` `aT[0..4]`, enough for f32.
const AT_F32: [f64; 5] = [
    3.333_332_836_6e-1,
    -1.999_915_838_2e-1,
    1.425_363_570_5e-1,
    -1.064_801_737_7e-1,
    6.168_760_731_8e-2,
];

/// `tan(pi/8)`, the switch to the `pi/4`-shifted argument.
const TAN_PI_8: f64 = 0.414_213_562_373_095_048_8;

/// Angle of the point `(x, y)` in `(-pi, pi]` (rad), as `f64::atan2`;
/// 0 for the origin.
#[inline(always)]
pub(crate) fn atan2<T: Real>(y: T, x: T) -> T {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ay > ax { (ax, ay) } else { (ay, ax) };
    let shifted = lo > hi * c(TAN_PI_8);
    let (num, den) = if shifted {
        (lo - hi, lo + hi)
    } else {
        (lo, hi)
    };
    // The origin: 0 / 1 instead of 0 / 0.
    let den = if den > T::zero() { den } else { T::one() };
    let b = num / den;
    let z = b * b;
    // The branch on the precision folds away in each monomorphization.
    let coefficients: &[f64] = if T::default_epsilon() > c(1e-10) {
        &AT_F32
    } else {
        &AT
    };
    let mut p = T::zero();
    for &k in coefficients.iter().rev() {
        p = p * z + c(k);
    }
    let mut a = b - b * z * p;
    if shifted {
        a += T::frac_pi_4();
    }
    if ay > ax {
        a = T::frac_pi_2() - a;
    }
    if x < T::zero() {
        a = T::pi() - a;
    }
    if y < T::zero() {
        -a
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::atan2;

    #[test]
    fn agrees_with_std_to_two_ulp() {
        let mut worst = 0.0f64;
        let n = 2000;
        for i in 0..n {
            for r in [1e-3, 0.7, 1.0, 3.0e4] {
                let phi = -core::f64::consts::PI
                    + 2.0 * core::f64::consts::PI * (i as f64 + 0.5) / n as f64;
                let (y, x) = (r * phi.sin(), r * phi.cos());
                let (ours, reference) = (atan2(y, x), y.atan2(x));
                worst = worst.max(
                    (ours - reference).abs()
                        / (reference.abs() * f64::EPSILON).max(f64::MIN_POSITIVE),
                );
                let ours32 = atan2(y as f32, x as f32);
                assert!(
                    (ours32 - (y as f32).atan2(x as f32)).abs()
                        <= 2.0 * f32::EPSILON * ours32.abs().max(1e-30)
                );
            }
        }
        assert!(worst <= 2.0, "{worst} ulp");
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-2.0, -2.0),
            (0.0, 0.0),
        ] {
            assert!(
                (atan2(y, x) - f64::atan2(y, x)).abs() <= 4.0 * f64::EPSILON,
                "({y}, {x})"
            );
        }
    }
}
