//! The scalar type every computation in the crate is generic over.

use nalgebra::RealField;

/// A floating-point scalar: `f32` or `f64`.
///
/// Float functions come from `std` on the host and from `libm` on a
/// microcontroller (enable the `libm` feature there).
pub trait Real: RealField + Copy + Default {
    /// `self as i32`: toward zero, saturating, 0 for NaN. Without a trip
    /// through f64, which is soft-float on a Cortex-M4F.
    fn truncate_to_i32(self) -> i32;
}

impl Real for f32 {
    #[inline(always)]
    fn truncate_to_i32(self) -> i32 {
        self as i32
    }
}

impl Real for f64 {
    #[inline(always)]
    fn truncate_to_i32(self) -> i32 {
        self as i32
    }
}

/// Converts an `f64` constant into the scalar type (exact for `f64`,
/// rounded to nearest for `f32`).
#[inline(always)]
pub(crate) fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Checks that `value` is finite, naming `param` otherwise.
pub(crate) fn finite<T: Real>(value: T, param: &'static str) -> Result<T, crate::Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(crate::Error::NonFinite(param))
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive<T: Real>(value: T, param: &'static str) -> Result<T, crate::Error> {
    if finite(value, param)? > T::zero() {
        Ok(value)
    } else {
        Err(crate::Error::NotPositive(param))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative<T: Real>(value: T, param: &'static str) -> Result<T, crate::Error> {
    if finite(value, param)? >= T::zero() {
        Ok(value)
    } else {
        Err(crate::Error::Negative(param))
    }
}

/// `[f(0), f(1), f(2), f(3)]`: one value per chain, written out so that
/// the compiler inlines `f` and evaluates the chains side by side (it does
/// not for `core::array::from_fn`).
#[inline(always)]
pub(crate) fn lanes<V>(f: impl Fn(usize) -> V) -> [V; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// How the block paths evaluate their multiply-adds `a * b + c` (the
/// terms of eq. (4), the polynomials of the arm angles' `atan2` and the
/// platform angle's `sin_cos`, the motion laws' Horner scheme, the sum of
/// the gate legs): [`Separate`] or [`Fused`].
pub trait MulAdd {
    /// `a * b + c`.
    fn mul_add<T: Real>(a: T, b: T, c: T) -> T;
    /// `c - a * b`.
    fn mul_sub<T: Real>(a: T, b: T, c: T) -> T;
}

/// `a * b + c` rounded twice, as written: the same bits on every target
/// (the default, and what the one-at-a-time functions do).
#[derive(Clone, Copy, Debug)]
pub struct Separate;

impl MulAdd for Separate {
    #[inline(always)]
    fn mul_add<T: Real>(a: T, b: T, c: T) -> T {
        a * b + c
    }
    #[inline(always)]
    fn mul_sub<T: Real>(a: T, b: T, c: T) -> T {
        c - a * b
    }
}

/// `a * b + c` rounded once (a fused multiply-add): fewer instructions and
/// at least as accurate, so the results differ from [`Separate`] in the
/// last bits. One instruction only in code compiled for a CPU that has it
/// (x86-64 with `#[target_feature(enable = "fma")]`, AArch64); elsewhere
/// a software routine, correct but slow.
#[derive(Clone, Copy, Debug)]
pub struct Fused;

impl MulAdd for Fused {
    #[inline(always)]
    fn mul_add<T: Real>(a: T, b: T, c: T) -> T {
        a.mul_add(b, c)
    }
    #[inline(always)]
    fn mul_sub<T: Real>(a: T, b: T, c: T) -> T {
        (-a).mul_add(b, c)
    }
}
