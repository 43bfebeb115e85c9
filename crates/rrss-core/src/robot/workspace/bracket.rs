//! Stepping out along a line of poses until one fails, then bisecting
//! the failing step: the search behind the rotation ranges (along the
//! platform angle) and the inscribed discs (along a ray from the axis).

use crate::real::{c, Real};
use crate::Error;

/// The last parameter that passes `ok`, stepping from `from` (which
/// passes) toward `to` in equal steps no longer than `step`, the failing
/// step bisected until it is no longer than `tolerance`; `to` when
/// every step passes.
///
/// Every sampled parameter between `from` and the answer passed; the
/// answer itself passed; unless it is `to`, a failing parameter lies
/// within `tolerance` beyond it. A failing gap narrower than `step`
/// between two passing samples is not seen.
pub(super) fn last_passing<T: Real>(
    ok: &dyn Fn(T) -> Result<bool, Error>,
    from: T,
    to: T,
    step: T,
    tolerance: T,
) -> Result<T, Error> {
    let span = (to - from).abs();
    if !(span > T::zero()) {
        return Ok(from);
    }
    let dir = if to > from { T::one() } else { -T::one() };
    let n = (span / step).ceil().max(T::one()).truncate_to_i32().max(1);
    let h = span / c::<T>(n as f64);
    let mut good = from;
    for k in 1..=n {
        let at = if k == n {
            to
        } else {
            from + dir * h * c::<T>(k as f64)
        };
        if ok(at)? {
            good = at;
            continue;
        }
        let mut bad = at;
        while (bad - good).abs() > tolerance {
            let mid = (good + bad) * c(0.5);
            if mid == good || mid == bad {
                break;
            }
            if ok(mid)? {
                good = mid;
            } else {
                bad = mid;
            }
        }
        return Ok(good);
    }
    Ok(good)
}

#[cfg(test)]
mod tests {
    use super::last_passing;

    #[test]
    fn finds_the_first_failure_to_the_tolerance() {
        // Passes below 0.37 only.
        let ok = |t: f64| Ok(t < 0.37);
        let end = last_passing(&ok, 0.0, 1.0, 0.1, 1e-6).unwrap();
        assert!(end < 0.37 && end > 0.37 - 1e-6, "{end}");
        // Downward.
        let ok = |t: f64| Ok(t > -0.52);
        let end = last_passing(&ok, 0.0, -1.0, 0.1, 1e-6).unwrap();
        assert!(end > -0.52 && end < -0.52 + 1e-6, "{end}");
        // Everything passes: the far end.
        assert_eq!(last_passing(&|_| Ok(true), 0.0, 0.3, 0.1, 1e-6), Ok(0.3));
        assert_eq!(last_passing(&|_| Ok(false), 0.2, 0.2, 0.1, 1e-6), Ok(0.2));
    }
}
