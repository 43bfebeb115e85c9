//! How far the platform can turn at a point: the contiguous range of
//! platform angles around a reference angle in which the pose is
//! reachable ([`Robot::reach`]), found by stepping out from the
//! reference and bisecting the last step.
//!
//! ## Resolution
//! From the reference `theta0` the angle steps out by at most
//! [`RotationSearch::step`] each way until a pose fails or the search
//! window ends; the failing step is then bisected until it is shorter
//! than [`RotationSearch::tolerance`]. Every sampled angle between the
//! two ends passed, each end is a sampled angle that passed, and a
//! failing angle lies within `tolerance` beyond it (unless the window
//! ended there). An unreachable gap narrower than `step` lying between
//! two passing samples is not seen: that is the search's resolution.

use super::bracket::last_passing;
use super::grid::Grid;
use crate::real::{c, Real};
use crate::robot::Robot;
use crate::Error;
use nalgebra::{Vector3, Vector4};

/// A range of platform angles `[min, max]` (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationRange<T> {
    /// Lowest angle (rad).
    pub min: T,
    /// Highest angle (rad).
    pub max: T,
}

impl<T: Real> RotationRange<T> {
    /// `max - min` (rad).
    pub fn width(&self) -> T {
        self.max - self.min
    }

    /// The largest `h` with `[theta0 - h, theta0 + h]` inside the range
    /// (rad; negative when `theta0` is outside it).
    pub fn half_width_about(&self, theta0: T) -> T {
        (theta0 - self.min).min(self.max - theta0)
    }

    /// The range common to both (`None` when they do not overlap).
    pub fn intersect(&self, other: &Self) -> Option<Self> {
        let (min, max) = (self.min.max(other.min), self.max.min(other.max));
        (min <= max).then_some(RotationRange { min, max })
    }
}

/// How a rotation range is searched (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationSearch<T> {
    /// Half-width of the search window about the reference angle, in
    /// (0, pi] (rad): a range that reaches it is reported as ending there.
    pub limit: T,
    /// Largest step between sampled angles (rad, > 0): the resolution.
    pub step: T,
    /// Bisect the failing step down to this (rad, > 0).
    pub tolerance: T,
}

impl<T: Real> Default for RotationSearch<T> {
    /// The whole turn (pi each way), steps of 1 degree, ends to 1e-4 rad.
    fn default() -> Self {
        RotationSearch {
            limit: T::pi(),
            step: c(1f64.to_radians()),
            tolerance: c(1e-4),
        }
    }
}

impl<T: Real> RotationSearch<T> {
    /// Checks the search: `limit` in (0, pi], `step` and `tolerance`
    /// positive, `step` at least a millionth of `limit` (so a search
    /// takes at most about two million steps).
    pub fn validate(&self) -> Result<(), Error> {
        let limit = crate::real::positive(self.limit, "limit")?;
        if !(limit <= T::pi()) {
            return Err(Error::out_of_range("limit", "must be at most pi"));
        }
        let step = crate::real::positive(self.step, "step")?;
        crate::real::positive(self.tolerance, "tolerance")?;
        if !(step >= limit * c(1e-6)) {
            return Err(Error::out_of_range(
                "step",
                "must be at least a millionth of limit",
            ));
        }
        Ok(())
    }
}

/// Whether a pose passes a check.
pub(super) type Check<'a, T> = &'a dyn Fn(&Vector4<T>) -> Result<bool, Error>;

/// The contiguous range of angles in `[lo, hi]` around `theta0` (which
/// must lie in it) in which `ok` passes at point `p`; `None` when it
/// fails at `theta0`.
pub(super) fn range_within<T: Real>(
    ok: Check<'_, T>,
    p: &Vector3<T>,
    theta0: T,
    lo: T,
    hi: T,
    search: &RotationSearch<T>,
) -> Result<Option<RotationRange<T>>, Error> {
    if !ok(&Vector4::new(p.x, p.y, p.z, theta0))? {
        return Ok(None);
    }
    let at = |theta: T| ok(&Vector4::new(p.x, p.y, p.z, theta));
    let max = last_passing(&at, theta0, hi, search.step, search.tolerance)?;
    let min = last_passing(&at, theta0, lo, search.step, search.tolerance)?;
    Ok(Some(RotationRange { min, max }))
}

/// The contiguous range of platform angles around `theta0` (rad) in
/// which the robot reaches the point `p = (x, y, z)` (m), within
/// `theta0 +- search.limit`; `None` when `theta0` itself fails. See the
/// module docs for the resolution.
///
/// ```
/// use rrss_core::robot::workspace::{rotation_range, RotationSearch};
/// use rrss_core::Robot;
/// use nalgebra::Vector3;
/// let robot = Robot::<f64>::default();
/// let centre = Vector3::new(0.0, 0.0, -0.45);
/// let r = rotation_range(&robot, &centre, 0.0, &RotationSearch::default()).unwrap().unwrap();
/// assert!(r.min < 0.0 && r.max > 0.0);
/// ```
pub fn rotation_range<T: Real>(
    robot: &Robot<T>,
    p: &Vector3<T>,
    theta0: T,
    search: &RotationSearch<T>,
) -> Result<Option<RotationRange<T>>, Error> {
    search.validate()?;
    crate::real::finite(theta0, "theta")?;
    let ok = |x: &Vector4<T>| Ok(robot.reach(x)?.is_ok());
    range_within(
        &ok,
        p,
        theta0,
        theta0 - search.limit,
        theta0 + search.limit,
        search,
    )
}

/// The rotation map of `grid`: `out[k]` is [`rotation_range`] at the
/// position of `grid.pose(k)` about `grid.theta`.
///
/// Fails like [`super::map()`], and on an invalid `search` (naming
/// `limit`, `step` or `tolerance`). Cost per cell: about
/// `2 limit / step + 2 log2(step / tolerance)` evaluations of
/// [`Robot::reach`] where the whole window is reachable, fewer where the
/// range is narrower.
pub fn rotation_map<T: Real>(
    robot: &Robot<T>,
    grid: &Grid<T>,
    search: &RotationSearch<T>,
    out: &mut [Option<RotationRange<T>>],
) -> Result<(), Error> {
    grid.validate()?;
    search.validate()?;
    let n = grid.len();
    if out.len() < n {
        return Err(Error::BufferTooSmall { needed: n });
    }
    for (k, r) in out[..n].iter_mut().enumerate() {
        let x = grid.pose(k);
        *r = rotation_range(robot, &x.xyz(), grid.theta, search)?;
    }
    Ok(())
}
