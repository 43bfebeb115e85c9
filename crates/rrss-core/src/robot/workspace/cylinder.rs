//! The largest cylinder about the z axis inside the workspace, for a
//! range of platform angles: the work envelope as vendors state it
//! (diameter and height), and the rotation range a given cylinder allows.
//!
//! ## Why about the z axis
//! Turning the whole robot by a half turn about z maps chain i onto
//! chain i + 2 (the anchors at `gamma_i + zeta3` and the platform points
//! at `beta_i` both repeat after two chains), so the workspace is
//! symmetric under `(x, y) -> (-x, -y)` at every height and platform
//! angle: the z axis is its centre, and the axis the robot's envelope is
//! stated about.
//!
//! ## Sampling
//! A point passes when the pose is reachable ([`Robot::reach`]) at every
//! sampled platform angle of the required range (evenly spaced, no
//! farther apart than [`CylinderSearch::theta_step`], both ends
//! included), and, when a largest condition number is given, its
//! condition number is no larger there. The disc at a height is the
//! largest radius up to which every ray of [`CylinderSearch::rays`]
//! evenly spaced directions passes, stepped out from the axis in steps
//! of at most [`CylinderSearch::radius_step`] and the failing step
//! bisected to [`CylinderSearch::tolerance`] (stepping out, bisecting); a
//! ray is only searched up to the smallest radius found so far. The
//! cylinder is then chosen among windows of the evenly spaced heights
//! [`CylinderSearch::z`]. Features between the rays, the heights or the
//! sampled angles are not seen: that is the resolution.

use super::bracket::last_passing;
use super::grid::Axis;
use super::rotation::{range_within, RotationRange, RotationSearch};
use crate::real::{c, finite, positive, Real};
use crate::robot::Robot;
use crate::Error;
use nalgebra::{Vector3, Vector4};

/// A vertical cylinder about the z axis (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder<T> {
    /// Radius (m).
    pub radius: T,
    /// Height of its bottom face (m).
    pub z_bottom: T,
    /// Height of its top face (m).
    pub z_top: T,
}

impl<T: Real> Cylinder<T> {
    /// `z_top - z_bottom` (m).
    pub fn height(&self) -> T {
        self.z_top - self.z_bottom
    }

    /// `pi radius^2 height` (m^3).
    pub fn volume(&self) -> T {
        T::pi() * self.radius * self.radius * self.height()
    }

    /// Checks the cylinder: finite, radius >= 0, `z_bottom <= z_top`.
    pub fn validate(&self) -> Result<(), Error> {
        let r = finite(self.radius, "radius")?;
        if !(r >= T::zero()) {
            return Err(Error::negative("radius"));
        }
        let (lo, hi) = (
            finite(self.z_bottom, "z_bottom")?,
            finite(self.z_top, "z_top")?,
        );
        if !(lo <= hi) {
            return Err(Error::out_of_range("z_top", "must not be below z_bottom"));
        }
        Ok(())
    }
}

/// How the largest inscribed cylinder is searched (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderSearch<T> {
    /// The platform angles every point of the cylinder must reach (rad).
    pub theta: RotationRange<T>,
    /// Largest spacing of the sampled angles in `theta` (rad).
    pub theta_step: T,
    /// The heights searched (m): the cylinder's faces are two of them.
    pub z: Axis<T>,
    /// Directions from the axis sampled at every height (>= 3).
    pub rays: usize,
    /// Largest radius searched (m).
    pub radius_max: T,
    /// Largest radial step (m).
    pub radius_step: T,
    /// The radial bisection's tolerance (m).
    pub tolerance: T,
    /// Largest condition number of `J` allowed at every point (see
    /// [`crate::robot::Conditioning::condition`]); `None`: the robot's
    /// margins alone.
    pub max_condition: Option<T>,
}

impl<T: Real> CylinderSearch<T> {
    /// A search at the platform angles `theta` over the heights `z`
    /// (m) up to radius `radius_max` (m): 72 rays (5 degrees apart),
    /// radial steps of a fiftieth of `radius_max`, bisected to a
    /// thousandth, angles 0.05 rad apart.
    pub fn new(theta: RotationRange<T>, z: Axis<T>, radius_max: T) -> Self {
        CylinderSearch {
            theta,
            theta_step: c(0.05),
            z,
            rays: 72,
            radius_max,
            radius_step: radius_max * c(0.02),
            tolerance: radius_max * c(0.001),
            max_condition: None,
        }
    }

    /// Checks the search, naming the field.
    pub fn validate(&self) -> Result<(), Error> {
        finite(self.theta.min, "theta")?;
        finite(self.theta.max, "theta")?;
        if !(self.theta.min <= self.theta.max) {
            return Err(Error::out_of_range("theta", "range must have min <= max"));
        }
        let step = positive(self.theta_step, "theta_step")?;
        if !(self.theta.width() <= step * c(1e4)) {
            return Err(Error::out_of_range(
                "theta_step",
                "too small: more than 10^4 angles per point",
            ));
        }
        self.z.validate("z")?;
        if !(self.rays >= 3 && self.rays <= 1 << 16) {
            return Err(Error::out_of_range("rays", "must be in [3, 65536]"));
        }
        let r = positive(self.radius_max, "radius_max")?;
        let dr = positive(self.radius_step, "radius_step")?;
        positive(self.tolerance, "tolerance")?;
        if !(dr >= r * c(1e-6)) {
            return Err(Error::out_of_range(
                "radius_step",
                "must be at least a millionth of radius_max",
            ));
        }
        if let Some(k) = self.max_condition {
            if !(positive(k, "max_condition")? >= T::one()) {
                return Err(Error::out_of_range(
                    "max_condition",
                    "must be at least 1 (the best condition number)",
                ));
            }
        }
        Ok(())
    }

    /// The number of sampled platform angles.
    fn angles(&self) -> usize {
        angle_count(&self.theta, self.theta_step)
    }
}

/// Sampled angles of `theta` no farther apart than `step`.
fn angle_count<T: Real>(theta: &RotationRange<T>, step: T) -> usize {
    let n = (theta.width() / step).ceil().max(T::zero());
    n.truncate_to_i32().max(0) as usize + 1
}

/// Angle `k` of `n` evenly spaced in `theta`, taken from both ends
/// inward (the ends first: they fail first).
fn angle<T: Real>(theta: &RotationRange<T>, k: usize, n: usize) -> T {
    if n <= 1 {
        return theta.min;
    }
    // 0, n-1, 1, n-2, ...
    let i = if k % 2 == 0 { k / 2 } else { n - 1 - k / 2 };
    theta.min + theta.width() * c::<T>(i as f64) / c::<T>((n - 1) as f64)
}

/// Whether pose `x` is reachable and, if `max_condition` is given, no
/// worse conditioned.
pub(super) fn passes<T: Real>(
    robot: &Robot<T>,
    x: &Vector4<T>,
    max_condition: Option<T>,
) -> Result<bool, Error> {
    if !robot.reach(x)?.is_ok() {
        return Ok(false);
    }
    Ok(match max_condition {
        None => true,
        Some(k) => robot.conditioning(x).is_ok_and(|m| m.condition <= k),
    })
}

/// Whether the point `p` passes at every sampled angle (module docs).
fn point_passes<T: Real>(
    robot: &Robot<T>,
    p: &Vector3<T>,
    search: &CylinderSearch<T>,
) -> Result<bool, Error> {
    let n = search.angles();
    for k in 0..n {
        let x = Vector4::new(p.x, p.y, p.z, angle(&search.theta, k, n));
        if !passes(robot, &x, search.max_condition)? {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Direction `j` of `n` evenly spaced about the z axis: (cos, sin).
fn ray<T: Real>(j: usize, n: usize) -> (T, T) {
    let phi = T::two_pi() * c::<T>(j as f64) / c::<T>(n as f64);
    (phi.cos(), phi.sin())
}

/// The radius of the largest disc about the axis at height `z` (m)
/// every sampled point of which passes (module docs), at most
/// `search.radius_max`; `None` when the axis itself fails there.
pub fn disc_radius<T: Real>(
    robot: &Robot<T>,
    z: T,
    search: &CylinderSearch<T>,
) -> Result<Option<T>, Error> {
    search.validate()?;
    finite(z, "z")?;
    disc(robot, z, search)
}

fn disc<T: Real>(robot: &Robot<T>, z: T, search: &CylinderSearch<T>) -> Result<Option<T>, Error> {
    if !point_passes(robot, &Vector3::new(T::zero(), T::zero(), z), search)? {
        return Ok(None);
    }
    let mut radius = search.radius_max;
    for j in 0..search.rays {
        let (cx, sy) = ray::<T>(j, search.rays);
        let at = |r: T| point_passes(robot, &Vector3::new(r * cx, r * sy, z), search);
        radius = last_passing(&at, T::zero(), radius, search.radius_step, search.tolerance)?;
        if radius == T::zero() {
            break;
        }
    }
    Ok(Some(radius))
}

/// The disc radius ([`disc_radius`]) at every height of `search.z`:
/// `out[k]` at `search.z.value(k)`.
///
/// Fails on an invalid search (naming the field) or with
/// [`Error::BufferTooSmall`] when `out` is shorter than `search.z.n`.
pub fn disc_profile<T: Real>(
    robot: &Robot<T>,
    search: &CylinderSearch<T>,
    out: &mut [Option<T>],
) -> Result<(), Error> {
    search.validate()?;
    let n = search.z.n;
    if out.len() < n {
        return Err(Error::BufferTooSmall { needed: n });
    }
    for (k, r) in out[..n].iter_mut().enumerate() {
        *r = disc(robot, search.z.value(k), search)?;
    }
    Ok(())
}

/// The best cylinder of a disc profile over the heights `z`
/// ([`disc_profile`]): its radius is the smallest disc over the heights
/// it spans, its faces two heights of `z`.
///
/// With `min_height` (m), the largest radius among the cylinders at
/// least that tall (the lowest of equals); without, the largest volume
/// (the larger radius of equals). `None` when no window of heights has a
/// disc at every height (or none is tall enough).
pub fn best_cylinder<T: Real>(
    z: &Axis<T>,
    profile: &[Option<T>],
    min_height: Option<T>,
) -> Option<Cylinder<T>> {
    let n = z.n.min(profile.len());
    let mut best: Option<(Cylinder<T>, T)> = None;
    for a in 0..n {
        let mut radius = T::max_value()?;
        for (b, r) in profile.iter().enumerate().take(n).skip(a) {
            let Some(r) = *r else { break };
            radius = radius.min(r);
            let cyl = Cylinder {
                radius,
                z_bottom: z.value(a),
                z_top: z.value(b),
            };
            let score = match min_height {
                Some(h) if cyl.height() < h => continue,
                Some(_) => radius,
                None => cyl.volume(),
            };
            let better = match &best {
                None => true,
                Some((old, s)) => score > *s || (score == *s && radius > old.radius),
            };
            if better {
                best = Some((cyl, score));
            }
            // Taller windows only shrink the radius: with a height
            // required, the first tall enough one is the best of `a`.
            if min_height.is_some() {
                break;
            }
        }
    }
    best.map(|(c, _)| c)
}

/// The largest cylinder about the z axis inside the workspace for the
/// platform angles `search.theta` ([`disc_profile`], then
/// [`best_cylinder`]); `profile` is working memory of at least
/// `search.z.n` entries and holds the disc profile afterwards.
///
/// ```
/// use rrss_core::robot::workspace::{largest_cylinder, Axis, CylinderSearch, RotationRange};
/// use rrss_core::Robot;
/// let robot = Robot::<f64>::default();
/// let theta = RotationRange { min: 0.0, max: 0.0 };
/// let z = Axis { min: -0.55, max: -0.35, n: 5 };
/// let mut search = CylinderSearch::new(theta, z, 0.4);
/// search.rays = 24;
/// let mut profile = [None; 5];
/// let cyl = largest_cylinder(&robot, &search, Some(0.05), &mut profile).unwrap().unwrap();
/// assert!(cyl.radius > 0.05 && cyl.height() >= 0.05);
/// ```
pub fn largest_cylinder<T: Real>(
    robot: &Robot<T>,
    search: &CylinderSearch<T>,
    min_height: Option<T>,
    profile: &mut [Option<T>],
) -> Result<Option<Cylinder<T>>, Error> {
    if let Some(h) = min_height {
        crate::real::non_negative(h, "min_height")?;
    }
    disc_profile(robot, search, profile)?;
    Ok(best_cylinder(&search.z, &profile[..search.z.n], min_height))
}

/// Where a given cylinder is sampled: `levels` evenly spaced heights
/// from its bottom to its top face, and at each the axis and `rings`
/// circles (radii `radius i / rings`, i = 1..=rings) of `rays` points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderSampling {
    /// Heights (>= 1; one: the bottom face alone).
    pub levels: usize,
    /// Circles besides the axis (>= 1).
    pub rings: usize,
    /// Points on each circle (>= 3).
    pub rays: usize,
}

impl Default for CylinderSampling {
    /// 3 heights, 6 circles of 36 points (10 degrees apart): 651 points.
    fn default() -> Self {
        CylinderSampling {
            levels: 3,
            rings: 6,
            rays: 36,
        }
    }
}

impl CylinderSampling {
    /// Checks the sampling, naming the field.
    pub fn validate(&self) -> Result<(), Error> {
        if !(1..=1 << 12).contains(&self.levels) {
            return Err(Error::out_of_range("levels", "must be in [1, 4096]"));
        }
        if !(1..=1 << 12).contains(&self.rings) {
            return Err(Error::out_of_range("rings", "must be in [1, 4096]"));
        }
        if !(3..=1 << 16).contains(&self.rays) {
            return Err(Error::out_of_range("rays", "must be in [3, 65536]"));
        }
        Ok(())
    }

    /// Number of points, `levels (1 + rings rays)`.
    pub fn len(&self) -> usize {
        self.levels * (1 + self.rings * self.rays)
    }

    /// Whether there are no points (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Point `k` of `cylinder` (m), the axis of each height first.
    pub fn point<T: Real>(&self, cylinder: &Cylinder<T>, k: usize) -> Vector3<T> {
        let per = 1 + self.rings * self.rays;
        let heights = Axis {
            min: cylinder.z_bottom,
            max: cylinder.z_top,
            n: self.levels,
        };
        let (level, i) = (k / per, k % per);
        let z = heights.value(level);
        if i == 0 {
            return Vector3::new(T::zero(), T::zero(), z);
        }
        let (ring, j) = ((i - 1) / self.rays + 1, (i - 1) % self.rays);
        let r = cylinder.radius * c::<T>(ring as f64) / c::<T>(self.rings as f64);
        let (cx, sy) = ray::<T>(j, self.rays);
        Vector3::new(r * cx, r * sy, z)
    }
}

/// The range of platform angles around `theta0` (rad) that every sampled
/// point of `cylinder` reaches (each point's [`super::rotation_range`],
/// with `max_condition` as in [`CylinderSearch::max_condition`],
/// intersected); `None` when a point fails at `theta0` itself. Each
/// point is searched only within the range common to the points before
/// it.
pub fn cylinder_rotation<T: Real>(
    robot: &Robot<T>,
    cylinder: &Cylinder<T>,
    sampling: &CylinderSampling,
    theta0: T,
    search: &RotationSearch<T>,
    max_condition: Option<T>,
) -> Result<Option<RotationRange<T>>, Error> {
    cylinder.validate()?;
    sampling.validate()?;
    search.validate()?;
    finite(theta0, "theta")?;
    let ok = |x: &Vector4<T>| passes(robot, x, max_condition);
    let mut common = RotationRange {
        min: theta0 - search.limit,
        max: theta0 + search.limit,
    };
    for k in 0..sampling.len() {
        let p = sampling.point(cylinder, k);
        match range_within(&ok, &p, theta0, common.min, common.max, search)? {
            None => return Ok(None),
            Some(r) => common = r,
        }
    }
    Ok(Some(common))
}

/// The worst conditioning over sampled poses, and how many failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Worst<T> {
    /// Smallest transmission index (of any chain).
    pub transmission: T,
    /// Smallest normalized `|det J_x|`.
    pub parallel: T,
    /// Largest condition number of `J`.
    pub condition: T,
    /// Poses sampled.
    pub samples: usize,
    /// Poses that are not reachable ([`Robot::reach`]); their
    /// conditioning is left out.
    pub unreachable: usize,
}

/// The worst conditioning of `cylinder`'s sampled points at platform
/// angles evenly spaced over `theta`, no farther apart than
/// `theta_step` (rad): the constraint values of a design.
pub fn cylinder_conditioning<T: Real>(
    robot: &Robot<T>,
    cylinder: &Cylinder<T>,
    sampling: &CylinderSampling,
    theta: &RotationRange<T>,
    theta_step: T,
) -> Result<Worst<T>, Error> {
    cylinder.validate()?;
    sampling.validate()?;
    positive(theta_step, "theta_step")?;
    if !(theta.min <= theta.max) {
        return Err(Error::out_of_range("theta", "range must have min <= max"));
    }
    let n = angle_count(theta, theta_step);
    let mut worst = Worst {
        transmission: T::one(),
        parallel: T::one(),
        condition: T::one(),
        samples: 0,
        unreachable: 0,
    };
    for k in 0..sampling.len() {
        let p = sampling.point(cylinder, k);
        for a in 0..n {
            let x = Vector4::new(p.x, p.y, p.z, angle(theta, a, n));
            worst.samples += 1;
            if !robot.reach(&x)?.is_ok() {
                worst.unreachable += 1;
                continue;
            }
            if let Ok(m) = robot.conditioning(&x) {
                worst.transmission = worst.transmission.min(m.transmission.min());
                worst.parallel = worst.parallel.min(m.parallel);
                worst.condition = worst.condition.max(m.condition);
            }
        }
    }
    Ok(worst)
}
