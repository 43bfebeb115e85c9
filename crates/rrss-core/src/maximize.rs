//! Maximizing a scalar function of time on an interval: a uniform scan
//! refined by golden-section search around the best samples, and the
//! refinement of a bracketed peak of a function whose slope is known.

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

/// A time with the value and slope of a function there.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sloped<T> {
    pub(crate) t: T,
    pub(crate) value: T,
    pub(crate) slope: T,
}

impl<T: Real> Sloped<T> {
    /// Value and slope 0 at `t`: where a function could not be evaluated.
    pub(crate) fn flat(t: T) -> Self {
        Sloped {
            t,
            value: T::zero(),
            slope: T::zero(),
        }
    }
}

/// The local maximum of a smooth `f` (value and slope at a time) between
/// `lo`, where it rises, and `hi`, where it falls, by the secant method
/// on the slope (regula falsi, with the Illinois halving so that one end
/// cannot stall): exact in one step where `f` is quadratic.
///
/// It stops when the tangents at the bracket's ends meet inside it less
/// than `tol` times the best value above it (on a concave arc they bound
/// the maximum from above), when a value exceeds `stop`, or after `steps`
/// evaluations. Returns the best value seen, the value of `f` at an
/// instant, and when.
pub(crate) fn slope_peak<T: Real>(
    f: impl Fn(T) -> Sloped<T>,
    mut lo: Sloped<T>,
    mut hi: Sloped<T>,
    tol: T,
    stop: T,
    steps: usize,
) -> (T, T) {
    let zero = T::zero();
    let mut best = if lo.value >= hi.value {
        (lo.value, lo.t)
    } else {
        (hi.value, hi.t)
    };
    // The slopes as the secant sees them (halved at a stalled end).
    let (mut d_lo, mut d_hi) = (lo.slope, hi.slope);
    let mut stalled = 0i8;
    for _ in 0..steps {
        if !(lo.slope > zero && hi.slope < zero && hi.t > lo.t) || best.0 > stop {
            break;
        }
        // Where the tangents meet: the bound on a concave arc (which
        // the bracket is not where they meet outside it).
        let meet =
            (hi.value - lo.value + lo.slope * lo.t - hi.slope * hi.t) / (lo.slope - hi.slope);
        let reach = lo.value + lo.slope * (meet - lo.t);
        let concave = meet >= lo.t && meet <= hi.t;
        if concave && !(reach - best.0 > tol * best.0.abs()) {
            break;
        }
        let mut t = lo.t + d_lo * (hi.t - lo.t) / (d_lo - d_hi);
        if !(t > lo.t && t < hi.t) {
            t = (lo.t + hi.t) * c(0.5);
        }
        let here = f(t);
        if here.value > best.0 {
            best = (here.value, t);
        }
        if here.slope > zero {
            (lo, d_lo) = (here, here.slope);
            d_hi = if stalled == 1 { d_hi * c(0.5) } else { d_hi };
            stalled = 1;
        } else if here.slope < zero {
            (hi, d_hi) = (here, here.slope);
            d_lo = if stalled == -1 { d_lo * c(0.5) } else { d_lo };
            stalled = -1;
        } else {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::{slope_peak, Sloped};
    use core::cell::Cell;

    /// `f(t)` with its derivative, and a count of the calls.
    fn sampled<'a, F: Fn(f64) -> (f64, f64) + 'a>(
        f: F,
        calls: &'a Cell<usize>,
    ) -> impl Fn(f64) -> Sloped<f64> + 'a {
        move |t| {
            calls.set(calls.get() + 1);
            let (value, slope) = f(t);
            Sloped { t, value, slope }
        }
    }

    #[test]
    fn a_quadratic_peak_takes_one_secant_step() {
        // f = 3 - 2 (t - 0.37)^2 on [0, 1]: the secant of the linear slope
        // lands on the peak.
        let f = |t: f64| (3.0 - 2.0 * (t - 0.37).powi(2), -4.0 * (t - 0.37));
        let calls = Cell::new(0);
        let g = sampled(f, &calls);
        let (value, at) = slope_peak(&g, g(0.0), g(1.0), 1e-9, f64::INFINITY, 8);
        assert!((value - 3.0).abs() < 1e-15 && (at - 0.37).abs() < 1e-12);
        assert_eq!(calls.get(), 3, "two ends and one step");
    }

    #[test]
    fn skewed_peaks_are_found_to_the_tolerance_in_a_few_steps() {
        // t e^(-t / tau): maximum tau / e at t = tau, on brackets around it
        // (the first far wider than the peak, convex beyond t = 2 tau), with
        // the most evaluations each may take.
        for (tau, lo, hi, most) in [(0.3, 0.05, 2.0, 14), (1.0, 0.9, 1.5, 6), (2.0, 0.1, 2.1, 7)] {
            let f = |t: f64| (t * (-t / tau).exp(), (1.0 - t / tau) * (-t / tau).exp());
            let calls = Cell::new(0);
            let g = sampled(f, &calls);
            let (value, at) = slope_peak(&g, g(lo), g(hi), 1e-6, f64::INFINITY, 12);
            let peak = tau / core::f64::consts::E;
            assert!(
                value <= peak && value >= peak * (1.0 - 1e-6),
                "tau {tau}: {value}"
            );
            assert!((at - tau).abs() < 2e-3 * tau, "tau {tau}: at {at}");
            assert!(calls.get() <= most, "tau {tau}: {} calls", calls.get());
        }
    }

    #[test]
    fn it_stops_above_the_stop_value_and_within_its_steps() {
        let f = |t: f64| ((3.0 * t).sin(), 3.0 * (3.0 * t).cos());
        let calls = Cell::new(0);
        let g = sampled(f, &calls);
        let (lo, hi) = (g(0.1), g(1.0));
        let (value, _) = slope_peak(&g, lo, hi, 0.0, 0.5, 8);
        // Both ends are below 0.5 (sin 0.3 = 0.296, sin 3 = 0.141); the
        // first step is above it, and the search stops there.
        assert!(
            value > 0.5 && calls.get() == 3,
            "{value} after {}",
            calls.get()
        );
        calls.set(0);
        let (value, _) = slope_peak(&g, lo, hi, 0.0, f64::INFINITY, 3);
        assert!(value <= 1.0 && calls.get() == 3, "{} calls", calls.get());
        // A bracket that does not rise then fall is not searched.
        calls.set(0);
        let (value, at) = slope_peak(&g, hi, lo, 0.0, f64::INFINITY, 8);
        assert!(calls.get() == 0 && value == lo.value.max(hi.value) && at == 0.1);
    }
}
