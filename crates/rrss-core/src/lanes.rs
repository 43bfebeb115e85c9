//! Evaluating side by side: the block layout of the block paths and the
//! helpers that let the compiler put chains or setpoints into SIMD lanes.
//!
//! A block is [`BLOCK`] values of one quantity (one per setpoint or pose);
//! the block paths of the motion laws ([`crate::motion::Profile::positions`]),
//! of the trajectories ([`crate::stream::Trajectory::pose_block`]), of the
//! inverse kinematics ([`crate::robot::Robot::inverse_many`]) and of the
//! stream ([`crate::stream::Setpoints::fill`]) all use this layout.

use crate::real::Real;
use nalgebra::Vector4;

/// Poses solved together (a multiple of every SIMD width in use).
pub const BLOCK: usize = 16;

/// Up to [`BLOCK`] poses, one array per coordinate: x, y, z (m) and
/// theta (rad), the layout in which blocks are computed
/// ([`crate::stream::Trajectory::pose_block`]).
pub type PoseBlock<T> = [[T; BLOCK]; 4];

/// `[f(0), f(1), f(2), f(3)]`: one value per chain, written out so that
/// the compiler inlines `f` and evaluates the chains side by side (it does
/// not for `core::array::from_fn`).
#[inline(always)]
pub(crate) fn lanes<V>(f: impl Fn(usize) -> V) -> [V; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// How the block solver of the inverse kinematics evaluates its
/// multiply-adds `a * b + c` (the terms of eq. (4), the polynomials of the
/// arm angles' `atan2` and the platform angle's `sin_cos`) in a
/// positions-only [`crate::stream::Setpoints::fill`]: [`Separate`] or
/// [`Fused`]. Everything else (the motion laws, the one-pose functions,
/// the full state) is evaluated as written.
pub trait MulAdd {
    /// `a * b + c`.
    fn mul_add<T: Real>(a: T, b: T, c: T) -> T;
    /// `c - a * b`.
    fn mul_sub<T: Real>(a: T, b: T, c: T) -> T;
}

/// `a * b + c` rounded twice, as written: the same bits on every target,
/// those of the one-at-a-time functions.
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

/// Lane `k` of four arrays (pose `k` of a block, or the four chains'
/// values at pose `k`).
#[inline(always)]
pub(crate) fn lane<T: Real>(arrays: &[[T; BLOCK]; 4], k: usize) -> Vector4<T> {
    Vector4::new(arrays[0][k], arrays[1][k], arrays[2][k], arrays[3][k])
}

/// `t` (1 to [`BLOCK`] times) padded to a whole block by repeating its
/// last time: every lane holds a time of the input, so that a block is
/// always computed whole (fixed trip counts, full SIMD registers) and
/// the extra lanes, solved and ignored, cannot fail on their own.
#[inline(always)]
pub(crate) fn full_block<T: Real>(t: &[T]) -> [T; BLOCK] {
    let last = t.len().saturating_sub(1);
    core::array::from_fn(|k| t.get(k.min(last)).copied().unwrap_or(T::zero()))
}
