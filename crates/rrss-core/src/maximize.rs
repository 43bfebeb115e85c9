//! Maximizing a scalar function of time on an interval: a uniform scan
//! refined by golden-section search around the best samples.

use crate::real::{c, Real};

/// Golden-section iterations: the bracket shrinks by 0.618^40 ~ 4e-9 of
/// its width, below the f32 resolution of any time in a move.
const GOLDEN_STEPS: usize = 40;

/// Maximum of `f` on `[a, b]`, from `n` uniform intervals and a
/// golden-section refinement of every local maximum of the scan that is
/// within a tenth of the best sample (so a peak hidden between two
/// samples is found to the precision of the scalar). The ends are
/// always candidates, so peaks at a kink on an end are exact.
pub(crate) fn maximize<T: Real>(f: impl Fn(T) -> T, a: T, b: T, n: usize) -> T {
    if !(b > a) || n == 0 {
        return f(a);
    }
    let h = (b - a) / c((n) as f64);
    let at = |i: usize| if i == n { b } else { a + h * c(i as f64) };
    let mut best = f(a).max(f(b));
    // First pass: best sample, so weak local maxima can be skipped.
    let mut prev = f(a);
    let mut cur = f(at(1));
    let mut best_sample = prev.max(cur);
    for i in 1..n {
        let next = f(at(i + 1));
        best_sample = best_sample.max(next);
        if cur >= prev && cur >= next && cur >= best_sample * c(0.9) {
            best = best.max(golden(&f, at(i - 1), at(i + 1), GOLDEN_STEPS).0);
        }
        prev = cur;
        cur = next;
    }
    best.max(best_sample)
}

/// Golden-section maximization of a unimodal `f` on `[lo, hi]` in
/// `steps` steps; returns the best value seen and where.
pub(crate) fn golden<T: Real>(f: &impl Fn(T) -> T, mut lo: T, mut hi: T, steps: usize) -> (T, T) {
    let r: T = c(0.618_033_988_749_894_8);
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    let mut best = if f1 >= f2 { (f1, x1) } else { (f2, x2) };
    for _ in 0..steps {
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        }
        if f1 > best.0 {
            best = (f1, x1);
        }
        if f2 > best.0 {
            best = (f2, x2);
        }
    }
    best
}
