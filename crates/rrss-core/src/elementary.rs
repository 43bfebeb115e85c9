//! The elementary functions of the inverse kinematics, the setpoint hot
//! path: `sin_cos` of the platform angle and a four-lane `atan2` for the
//! arm angles.
//!
//! The libm and glibc versions take branches, call out of line (glibc's
//! `sincos` also saves and restores the floating-point environment), and
//! cannot be evaluated for the four chains side by side. These are
//! straight-line fdlibm kernels that the compiler inlines and vectorizes,
//! within 2 ulp of `std` in f64 and f32 (checked in the tests).
//!
//! ## sin_cos
//! `theta = k pi/2 + r`, `|r| <= pi/4`, with `k` the nearest integer and
//! `pi/2` split in two parts (`PIO2_1` has 33 significant bits, so
//! `k PIO2_1` is exact for `|k| < 2^20`); fdlibm's `__kernel_sin` and
//! `__kernel_cos` polynomials on `r`; the quadrant `k mod 4` swaps and
//! negates. Beyond `|theta| = SIN_COS_RANGE` the library function is used.
//!
//! ## atan2: reduction
//! With `lo = min(|x|, |y|)` and `hi = max(|x|, |y|)` the angle
//! `a = atan(lo / hi)` lies in `[0, pi/4]`. For `lo / hi > tan(pi/8)`,
//! `atan(t) = pi/4 + atan((t - 1) / (t + 1))`, and `(t - 1) / (t + 1) =
//! (lo - hi) / (lo + hi)`, so one division leaves an argument `b` with
//! `|b| <= tan(pi/8) = 0.4142`. There `atan(b) = b - b z P(z)`, `z = b^2`,
//! with the degree-10 polynomial `P` of fdlibm's `s_atan.c` (Sun
//! Microsystems, freely redistributable), accurate on `|b| < 7/16`.
//! The octant is then restored: `pi/2 - a` if `|y| > |x|`, `pi - a` if
//! `x < 0`, and the sign of `y`.
//!
//! ## Multiply-adds
//! [`atan2`] and [`sin_cos`] evaluate as written (what every one-pose
//! function uses). The block solver of the inverse kinematics
//! ([`crate::robot::block`]) calls [`atan2_with`] and
//! [`sin_cos_kernel_with`] instead, whose polynomials' steps go through a
//! [`MulAdd`]: [`Separate`] (the same bits) or [`crate::lanes::Fused`]
//! (one rounding per step, in code compiled with FMA). Both are within
//! 2 ulp of `std` (the tests check both).

// The coefficients are printed as in fdlibm, to more digits than f64 holds.
#![allow(clippy::excessive_precision)]

use crate::lanes::{MulAdd, Separate};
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
/// 0 for the origin. Branch-free: the compiler evaluates many calls side
/// by side in SIMD registers (the four chains of one pose).
#[inline(always)]
pub(crate) fn atan2<T: Real>(y: T, x: T) -> T {
    atan2_with::<T, Separate>(y, x)
}

/// [`atan2`] with the polynomial's multiply-adds evaluated by `M` (the
/// block solver's, a block of poses side by side).
#[inline(always)]
pub(crate) fn atan2_with<T: Real, M: MulAdd>(y: T, x: T) -> T {
    let zero = T::zero();
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (lo, hi) = if steep { (ax, ay) } else { (ay, ax) };
    let shifted = lo > hi * c(TAN_PI_8);
    let (num, den) = if shifted {
        (lo - hi, lo + hi)
    } else {
        (lo, hi)
    };
    // The origin: 0 / 1 instead of 0 / 0.
    let b = num / if den > zero { den } else { T::one() };
    let z = b * b;
    // The branch on the precision folds away in each monomorphization.
    let coefficients: &[f64] = if T::default_epsilon() > c(1e-10) {
        &AT_F32
    } else {
        &AT
    };
    // The octant, folded into an offset k and a sign s off the critical
    // path: the angle is k + s atan(b), with k and s of
    //   a0 = shifted pi/4 + atan(b), a1 = steep ? pi/2 - a0 : a0,
    //   a2 = x < 0 ? pi - a1 : a1,   a = y < 0 ? -a2 : a2.
    let mut k = if shifted { T::frac_pi_4() } else { zero };
    let mut sb = b;
    if steep {
        (k, sb) = (T::frac_pi_2() - k, -sb);
    }
    if x < zero {
        (k, sb) = (T::pi() - k, -sb);
    }
    // atan(b) = b - b z P(z), times the sign, plus the offset.
    // k + sb first: in this order the Cortex-M4F code is 2 instructions
    // shorter per chain.
    let k_sb = k + sb;
    let a2 = M::mul_sub(sb, z * polynomial::<T, M>(z, coefficients), k_sb);
    // The sign of y last, on the result: the same bits as negating k and
    // s (rounding to nearest is symmetric), one negation instead of two.
    if y < zero {
        -a2
    } else {
        a2
    }
}

/// `sum_k coefficients[k] z^k`, as the even and odd halves in `z^2`
/// evaluated side by side: `E(z^2) + z O(z^2)`. Half the dependent
/// multiply-adds of Horner's scheme (the IK is latency-bound), with the
/// same accuracy on these small arguments.
#[inline(always)]
fn polynomial<T: Real, M: MulAdd>(z: T, coefficients: &[f64]) -> T {
    let z2 = z * z;
    let (mut even, mut odd) = (T::zero(), T::zero());
    for (k, &ck) in coefficients.iter().enumerate().rev() {
        if k % 2 == 0 {
            even = M::mul_add(even, z2, c(ck));
        } else {
            odd = M::mul_add(odd, z2, c(ck));
        }
    }
    M::mul_add(z, odd, even)
}

/// fdlibm's `__kernel_sin` coefficients S1..S6 (`x + x^3 (S1 + ...)`).
const SIN: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];

/// fdlibm's `__kernel_cos` coefficients C1..C6 (`1 - x^2/2 + x^4 (C1 + ...)`).
const COS: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];

/// pi/2 in two parts and the largest |theta| (rad) reduced with them
/// (beyond it `T::sin_cos` is used): f64, the first 33 bits (fdlibm's
/// `pio2_1`, `pio2_1t`, `k pio2_1` exact for |k| < 2^20); f32, the first
/// 17 bits (`k pio2_1` exact in f32 for |k| < 2^7).
const PIO2_F64: (f64, f64, f64) = (
    1.570_796_326_734_125_614_17,
    6.077_100_506_506_192_249_32e-11,
    1.0e5,
);
const PIO2_F32: (f64, f64, f64) = (1.570_785_522_460_937_5, 1.080_433_412_4e-5, 100.0);

/// `(sin(theta), cos(theta))`, as `T::sin_cos`.
#[inline(always)]
pub(crate) fn sin_cos<T: Real>(theta: T) -> (T, T) {
    // The branches on the precision fold away in each monomorphization;
    // f32 needs only the first terms of the kernel (the rest are below
    // its ulp).
    let single = T::default_epsilon() > c(1e-10);
    let (pio2_1, pio2_1t, range) = if single { PIO2_F32 } else { PIO2_F64 };
    // Nearest integer by the 1.5 * 2^(p-1) trick (no libcall for round):
    // adding it leaves no fraction bits, and ties go to even.
    let magic: T = c(if single {
        12_582_912.0
    } else {
        6_755_399_441_055_744.0
    });
    // Within +-pi/4 (the platform's usual range) there is nothing to
    // reduce, and the range check is not needed either: one comparison.
    // The branch is predictable and shortens the dependency chain.
    let (k, r) = if theta.abs() <= T::frac_pi_4() {
        (T::zero(), theta)
    } else if !(theta.abs() <= c(range)) {
        // Beyond the range of the two-part pi/2, and NaN.
        return theta.sin_cos();
    } else {
        let k = (theta * c(core::f64::consts::FRAC_2_PI) + magic) - magic;
        (k, (theta - k * c(pio2_1)) - k * c(pio2_1t))
    };
    let (sin, cos) = sin_cos_kernel_with::<T, Separate>(r);
    let quadrant = k.truncate_to_i32() & 3;
    match quadrant {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// `(sin(r), cos(r))` for `|r| <= pi/4` (rad), with no reduction:
/// branch-free, so that a block of angles is evaluated side by side. `M`
/// evaluates the polynomials' multiply-adds; with [`Separate`] this is
/// what [`sin_cos`] returns there, bit for bit.
#[inline(always)]
pub(crate) fn sin_cos_kernel_with<T: Real, M: MulAdd>(r: T) -> (T, T) {
    let terms = if T::default_epsilon() > c(1e-10) {
        4
    } else {
        6
    };
    let z = r * r;
    let (ps, pc) = (
        polynomial::<T, M>(z, &SIN[..terms]),
        polynomial::<T, M>(z, &COS[..terms]),
    );
    let sin = M::mul_add(r * z, ps, r);
    let cos = M::mul_add(z * z, pc, M::mul_sub(z, c(0.5), T::one()));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::{atan2_with, sin_cos, sin_cos_kernel_with};
    use crate::lanes::{Fused, MulAdd, Separate};

    #[test]
    fn sin_cos_agrees_with_std() {
        let ulps = |a: f64, b: f64| (a - b).abs() / f64::EPSILON;
        for i in 0..200_001 {
            let theta = (i as f64 - 100_000.0) * 1e-4 * 7.3 + 1e-7;
            let ((s, c), (rs, rc)) = (sin_cos(theta), theta.sin_cos());
            // Absolute error in ulps of 1 (the values are at most 1).
            assert!(
                ulps(s, rs) <= 2.0 && ulps(c, rc) <= 2.0,
                "theta {theta}: {s} {c} vs {rs} {rc}"
            );
            let ((s, c), (rs, rc)) = (sin_cos(theta as f32), (theta as f32).sin_cos());
            assert!(
                (s - rs).abs() <= 2.0 * f32::EPSILON && (c - rc).abs() <= 2.0 * f32::EPSILON,
                "f32 theta {theta}"
            );
        }
        for theta in [0.0, -0.0, 1e6, -3e7, f64::INFINITY, f64::NAN] {
            let ((s, c), (rs, rc)) = (sin_cos(theta), theta.sin_cos());
            assert!(s == rs || (s.is_nan() && rs.is_nan()));
            assert!(c == rc || (c.is_nan() && rc.is_nan()));
        }
    }

    #[test]
    fn fused_sin_cos_kernel_agrees_with_std() {
        let ulps = |a: f64, b: f64| (a - b).abs() / f64::EPSILON;
        for i in 0..100_001 {
            let r = (i as f64 / 50_000.0 - 1.0) * core::f64::consts::FRAC_PI_4;
            let ((s, c), (rs, rc)) = (sin_cos_kernel_with::<_, Fused>(r), r.sin_cos());
            assert!(ulps(s, rs) <= 2.0 && ulps(c, rc) <= 2.0, "r {r}");
            let (s, c) = sin_cos_kernel_with::<_, Fused>(r as f32);
            let (rs, rc) = (r as f32).sin_cos();
            assert!((s - rs).abs() <= 2.0 * f32::EPSILON && (c - rc).abs() <= 2.0 * f32::EPSILON);
        }
    }

    /// `atan2` with the multiply-adds of `M` against the C library's:
    /// within 2 ulp, and exact on the axes and diagonals.
    fn atan2_agrees_with_std<M: MulAdd>() {
        let mut worst = 0.0f64;
        let n = 2000;
        for i in 0..n {
            for r in [1e-3, 0.7, 1.0, 3.0e4] {
                let phi = -core::f64::consts::PI
                    + 2.0 * core::f64::consts::PI * (i as f64 + 0.5) / n as f64;
                let (y, x) = (r * phi.sin(), r * phi.cos());
                let (ours, reference) = (atan2_with::<_, M>(y, x), y.atan2(x));
                worst = worst.max(
                    (ours - reference).abs()
                        / (reference.abs() * f64::EPSILON).max(f64::MIN_POSITIVE),
                );
                let ours32 = atan2_with::<_, M>(y as f32, x as f32);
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
                (atan2_with::<_, M>(y, x) - f64::atan2(y, x)).abs() <= 4.0 * f64::EPSILON,
                "({y}, {x})"
            );
        }
    }

    #[test]
    fn atan2_agrees_with_std_to_two_ulp() {
        atan2_agrees_with_std::<Separate>();
        atan2_agrees_with_std::<Fused>();
    }
}
