//! Dimensional synthesis: a seeded search of the geometry (r1, r2, l1,
//! l2, zeta1..3 within bounds) for the largest work envelope or the
//! largest rotation range, judged by the workspace functions of
//! [`super::workspace`] with the robot's own limits and margins.
//!
//! ## Goals
//! * [`Goal::Cylinder`]: the largest radius of a cylinder about the z axis,
//!   at least `height` tall between the heights `z_window`, every point
//!   of which reaches every platform angle of `theta`
//!   ([`largest_cylinder`](super::workspace::largest_cylinder)).
//! * [`Goal::Rotation`]: over a required cylinder, the largest rotation
//!   `+-h` about theta = 0 that every point reaches
//!   ([`cylinder_rotation`]).
//!
//! Both take an optional largest condition number of `J` at every
//! sampled pose ([`SynthesisOptions::max_condition`]); the margins on
//! transmission and parallel index are the robot's
//! ([`RobotLimits::min_transmission`], [`RobotLimits::min_parallel`]),
//! part of "reachable".
//!
//! ## Search
//! A quarter of the evaluations go to geometries drawn uniformly within
//! the bounds; the rest to a (1+1) evolution strategy from the best of
//! them: every parameter perturbed by a normal step (its deviation a
//! share of its bound's width, scaled by 1.5 after an improvement and by
//! 1.5^(-1/4) otherwise, the 1/5 rule; reset to a tenth of the width
//! when it has shrunk to a thousandth), clipped to the bounds; a
//! candidate at least as good as the best replaces it. Geometries that
//! [`Geometry::validate`] refuses are redrawn and not counted. Each
//! candidate is judged at [`SynthesisOptions::search`]'s resolution; the
//! winner is judged again at [`SynthesisOptions::check`]'s, and that
//! verdict is what is reported, with the worst conditioning over its
//! cylinder ([`cylinder_conditioning`]).
//!
//! The random numbers come from a SplitMix64 generator of the seed and
//! the normal steps from sums of uniforms (no float library calls), so a
//! seed gives the same result on every run of one build; across
//! platforms the float library's sines and cosines (used for the robot's
//! anchor points) may differ in the last bit.

use super::geometry::{Geometry, RobotLimits};
use super::workspace::{
    best_cylinder, cylinder_conditioning, cylinder_rotation, disc_profile, Axis, Cylinder,
    CylinderSampling, CylinderSearch, RotationRange, RotationSearch, Worst,
};
use super::Robot;
use crate::real::{c, finite, positive, Real};
use crate::Error;

/// Most heights of a cylinder search's window in synthesis.
pub const MAX_LEVELS: usize = 256;

/// What the search maximizes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal<T> {
    /// The largest radius (m) of a cylinder about the z axis at least
    /// `height` tall (m) between the heights `z_window` (m, bottom and
    /// top), every point of which reaches every angle of `theta` (rad),
    /// searched up to `radius_max` (m).
    Cylinder {
        /// Platform angles every point must reach (rad).
        theta: RotationRange<T>,
        /// Least height of the cylinder (m).
        height: T,
        /// Heights the cylinder must lie between (m).
        z_window: (T, T),
        /// Largest radius searched (m).
        radius_max: T,
    },
    /// The largest `h` (rad) with every point of `cylinder` reaching
    /// every platform angle in `[-h, h]`, searched up to `limit` (rad,
    /// at most pi).
    Rotation {
        /// The required cylinder (m).
        cylinder: Cylinder<T>,
        /// Largest half-range searched (rad).
        limit: T,
    },
}

/// How finely a design is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution<T> {
    /// Directions from the axis (>= 3).
    pub rays: usize,
    /// [`Goal::Rotation`]: circles sampled besides the axis (>= 1).
    pub rings: usize,
    /// [`Goal::Rotation`]: heights sampled over the cylinder (>= 1).
    pub levels: usize,
    /// [`Goal::Cylinder`]: heights sampled within the window (>= 2).
    pub z_levels: usize,
    /// Largest step of platform angles (rad); the bisections stop at a
    /// 64th of it.
    pub theta_step: T,
    /// [`Goal::Cylinder`]: largest radial step (m); the bisection stops
    /// at a 64th of it.
    pub radius_step: T,
}

impl<T: Real> Resolution<T> {
    /// Coarse, for the search: 16 rays, 3 rings, 3 heights (9 within a
    /// cylinder goal's window), angles 2 degrees apart, radial steps of
    /// 10 mm.
    pub fn coarse() -> Self {
        Resolution {
            rays: 16,
            rings: 3,
            levels: 3,
            z_levels: 9,
            theta_step: c(2f64.to_radians()),
            radius_step: c(0.01),
        }
    }

    /// Fine, for the check: 72 rays, 8 rings, 5 heights (17 within a
    /// cylinder goal's window), angles half a degree apart, radial steps
    /// of 2 mm.
    pub fn fine() -> Self {
        Resolution {
            rays: 72,
            rings: 8,
            levels: 5,
            z_levels: 17,
            theta_step: c(0.5f64.to_radians()),
            radius_step: c(0.002),
        }
    }

    fn validate(&self) -> Result<(), Error> {
        if !(3..=1 << 12).contains(&self.rays) {
            return Err(Error::out_of_range("rays", "must be in [3, 4096]"));
        }
        if !(1..=1 << 12).contains(&self.rings) {
            return Err(Error::out_of_range("rings", "must be in [1, 4096]"));
        }
        if !(1..=MAX_LEVELS).contains(&self.levels) {
            return Err(Error::out_of_range("levels", "must be in [1, 256]"));
        }
        if !(2..=MAX_LEVELS).contains(&self.z_levels) {
            return Err(Error::out_of_range("z_levels", "must be in [2, 256]"));
        }
        positive(self.theta_step, "theta_step")?;
        positive(self.radius_step, "radius_step")?;
        Ok(())
    }
}

/// Lower and upper bounds of every dimension (m, rad): a parameter
/// whose bounds are equal is fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds<T> {
    /// The lower bounds.
    pub min: Geometry<T>,
    /// The upper bounds.
    pub max: Geometry<T>,
}

impl<T: Real> Default for Bounds<T> {
    /// Around the size of the default robot: r1 in [0.08, 0.25], r2 in
    /// [0.03, 0.12], l1 in [0.12, 0.35], l2 in [0.30, 0.70] m, zeta1 in
    /// [95, 175] deg, zeta2 and zeta3 in [-60, 60] deg.
    fn default() -> Self {
        let d = |x: f64| c::<T>(x.to_radians());
        Bounds {
            min: Geometry {
                r1: c(0.08),
                r2: c(0.03),
                l1: c(0.12),
                l2: c(0.30),
                zeta1: d(95.0),
                zeta2: d(-60.0),
                zeta3: d(-60.0),
            },
            max: Geometry {
                r1: c(0.25),
                r2: c(0.12),
                l1: c(0.35),
                l2: c(0.70),
                zeta1: d(175.0),
                zeta2: d(60.0),
                zeta3: d(60.0),
            },
        }
    }
}

/// The seven parameters as an array, in the order r1, r2, l1, l2,
/// zeta1, zeta2, zeta3.
fn params<T: Real>(g: &Geometry<T>) -> [T; 7] {
    [g.r1, g.r2, g.l1, g.l2, g.zeta1, g.zeta2, g.zeta3]
}

fn geometry<T: Real>(p: &[T; 7]) -> Geometry<T> {
    Geometry {
        r1: p[0],
        r2: p[1],
        l1: p[2],
        l2: p[3],
        zeta1: p[4],
        zeta2: p[5],
        zeta3: p[6],
    }
}

/// The names of the parameters, in the order of the search.
pub const PARAMETERS: [&str; 7] = ["r1", "r2", "l1", "l2", "zeta1", "zeta2", "zeta3"];

impl<T: Real> Bounds<T> {
    /// Checks the bounds: finite, `min <= max` for every parameter.
    pub fn validate(&self) -> Result<(), Error> {
        for ((lo, hi), name) in params(&self.min)
            .into_iter()
            .zip(params(&self.max))
            .zip(PARAMETERS)
        {
            finite(lo, name)?;
            finite(hi, name)?;
            if !(lo <= hi) {
                return Err(Error::out_of_range(name, "bounds must have min <= max"));
            }
        }
        Ok(())
    }
}

/// A synthesis problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthesisOptions<T> {
    /// What to maximize.
    pub goal: Goal<T>,
    /// Where the dimensions may lie.
    pub bounds: Bounds<T>,
    /// Joint limits, margins and branch of every candidate.
    pub limits: RobotLimits<T>,
    /// Largest condition number of `J` allowed at every sampled pose
    /// (`None`: the margins of `limits` alone).
    pub max_condition: Option<T>,
    /// Seed of the random search.
    pub seed: u64,
    /// Candidates judged (>= 1; invalid geometries are not counted).
    pub evaluations: usize,
    /// Resolution of the search.
    pub search: Resolution<T>,
    /// Resolution of the final check of the winner.
    pub check: Resolution<T>,
}

/// How a design does on a goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation<T> {
    /// The score maximized: the goal's value when feasible (m or rad, >=
    /// 0); otherwise the negated share of the goal's samples that fail
    /// (in [-1, 0)), which guides the search toward feasibility.
    pub score: T,
    /// Whether the goal is met at all (a cylinder exists, or every point
    /// of the required cylinder reaches theta = 0).
    pub feasible: bool,
    /// The cylinder found ([`Goal::Cylinder`]) or required
    /// ([`Goal::Rotation`]).
    pub cylinder: Option<Cylinder<T>>,
    /// The rotation range every sampled point of the cylinder reaches:
    /// the required `theta` ([`Goal::Cylinder`]) or the range found
    /// about 0 ([`Goal::Rotation`]).
    pub rotation: Option<RotationRange<T>>,
}

/// The result of [`synthesize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Synthesis<T> {
    /// The best geometry found.
    pub geometry: Geometry<T>,
    /// Its evaluation at the search's resolution.
    pub searched: Evaluation<T>,
    /// Its evaluation at the check's resolution: the reported objective.
    pub checked: Evaluation<T>,
    /// The worst conditioning over the checked cylinder at the checked
    /// rotation range's angles (the constraint values); `None` without a
    /// cylinder.
    pub worst: Option<Worst<T>>,
    /// Candidates judged.
    pub evaluations: usize,
}

impl<T: Real> SynthesisOptions<T> {
    /// A problem for `goal` with the default bounds and limits, no
    /// condition-number limit, seed 1, 400 evaluations, the coarse and
    /// the fine resolution.
    pub fn new(goal: Goal<T>) -> Self {
        SynthesisOptions {
            goal,
            bounds: Bounds::default(),
            limits: RobotLimits::default(),
            max_condition: None,
            seed: 1,
            evaluations: 400,
            search: Resolution::coarse(),
            check: Resolution::fine(),
        }
    }

    /// Checks the problem, naming the field at fault.
    pub fn validate(&self) -> Result<(), Error> {
        self.bounds.validate()?;
        self.limits.validate()?;
        self.search.validate()?;
        self.check.validate()?;
        if self.evaluations == 0 {
            return Err(Error::not_positive("evaluations"));
        }
        if let Some(k) = self.max_condition {
            if !(positive(k, "max_condition")? >= T::one()) {
                return Err(Error::out_of_range(
                    "max_condition",
                    "must be at least 1 (the best condition number)",
                ));
            }
        }
        match self.goal {
            Goal::Cylinder {
                theta,
                height,
                z_window: (lo, hi),
                radius_max,
            } => {
                finite(theta.min, "theta")?;
                finite(theta.max, "theta")?;
                if !(theta.min <= theta.max) {
                    return Err(Error::out_of_range("theta", "range must have min <= max"));
                }
                crate::real::non_negative(height, "height")?;
                finite(lo, "z_window")?;
                finite(hi, "z_window")?;
                if !(hi - lo >= height) {
                    return Err(Error::out_of_range(
                        "height",
                        "must fit in z_window (at most its top minus its bottom)",
                    ));
                }
                positive(radius_max, "radius_max")?;
            }
            Goal::Rotation { cylinder, limit } => {
                cylinder.validate()?;
                positive(limit, "limit")?;
                if !(limit <= T::pi()) {
                    return Err(Error::out_of_range("limit", "must be at most pi"));
                }
            }
        }
        Ok(())
    }
}

/// How `geometry` (with `options.limits`) does on `options.goal` at
/// resolution `res`. Fails on an invalid problem; an invalid geometry is
/// an error of [`Geometry::validate`].
pub fn evaluate<T: Real>(
    geometry: &Geometry<T>,
    options: &SynthesisOptions<T>,
    res: &Resolution<T>,
) -> Result<Evaluation<T>, Error> {
    let robot = Robot::try_new(*geometry, options.limits)?;
    let theta_tol = res.theta_step / c(64.0);
    match options.goal {
        Goal::Cylinder {
            theta,
            height,
            z_window: (lo, hi),
            radius_max,
        } => {
            let z = Axis {
                min: lo,
                max: hi,
                n: res.z_levels,
            };
            let search = CylinderSearch {
                theta,
                theta_step: res.theta_step,
                z,
                rays: res.rays,
                radius_max,
                radius_step: res.radius_step,
                tolerance: res.radius_step / c(64.0),
                max_condition: options.max_condition,
            };
            let mut profile = [None; MAX_LEVELS];
            disc_profile(&robot, &search, &mut profile)?;
            let profile = &profile[..z.n];
            match best_cylinder(&z, profile, Some(height)) {
                Some(cyl) => Ok(Evaluation {
                    score: cyl.radius,
                    feasible: true,
                    cylinder: Some(cyl),
                    rotation: Some(theta),
                }),
                None => {
                    let missing = profile.iter().filter(|r| r.is_none()).count();
                    let share = c::<T>(missing.max(1) as f64) / c::<T>(z.n as f64);
                    Ok(Evaluation {
                        score: -share,
                        feasible: false,
                        cylinder: None,
                        rotation: None,
                    })
                }
            }
        }
        Goal::Rotation { cylinder, limit } => {
            let sampling = CylinderSampling {
                levels: res.levels,
                rings: res.rings,
                rays: res.rays,
            };
            let search = RotationSearch {
                limit,
                step: res.theta_step.min(limit),
                tolerance: theta_tol,
            };
            let max_condition = options.max_condition;
            match cylinder_rotation(
                &robot,
                &cylinder,
                &sampling,
                T::zero(),
                &search,
                max_condition,
            )? {
                Some(r) => Ok(Evaluation {
                    score: r.half_width_about(T::zero()),
                    feasible: true,
                    cylinder: Some(cylinder),
                    rotation: Some(r),
                }),
                None => {
                    let level = RotationRange {
                        min: T::zero(),
                        max: T::zero(),
                    };
                    let worst =
                        cylinder_conditioning(&robot, &cylinder, &sampling, &level, T::one())?;
                    let share = c::<T>(worst.unreachable.max(1) as f64)
                        / c::<T>(worst.samples.max(1) as f64);
                    Ok(Evaluation {
                        score: -share,
                        feasible: false,
                        cylinder: Some(cylinder),
                        rotation: None,
                    })
                }
            }
        }
    }
}

/// SplitMix64: a small, seeded generator of 64-bit words.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit<T: Real>(&mut self) -> T {
        c::<T>((self.next() >> 11) as f64) / c::<T>((1u64 << 53) as f64)
    }

    /// About standard normal: the sum of four uniforms, centred and
    /// scaled to unit variance (Irwin-Hall), with no float library call.
    fn normal<T: Real>(&mut self) -> T {
        let sum = self.unit::<T>() + self.unit::<T>() + self.unit::<T>() + self.unit::<T>();
        (sum - c(2.0)) * c::<T>(SQRT_3)
    }
}

/// sqrt(3).
const SQRT_3: f64 = 1.732_050_807_568_877_2;
/// 1.5^(-1/4): the step's shrink after a miss (the 1/5 rule with growth 1.5).
const SHRINK: f64 = 0.903_602_003_609_844_9;

/// Redraws before a valid geometry is given up on.
const REDRAWS: usize = 1000;

/// Searches the geometry within `options.bounds` that maximizes
/// `options.goal` (module docs), reproducibly for `options.seed`.
///
/// Fails on an invalid problem (naming the field), or with
/// [`Error::OutOfRange`] of `bounds` when no valid geometry is found in
/// them.
pub fn synthesize<T: Real>(options: &SynthesisOptions<T>) -> Result<Synthesis<T>, Error> {
    options.validate()?;
    let (lo, hi) = (params(&options.bounds.min), params(&options.bounds.max));
    let width: [T; 7] = core::array::from_fn(|i| hi[i] - lo[i]);
    let mut rng = SplitMix(options.seed);
    let mut best: Option<([T; 7], Evaluation<T>)> = None;
    let mut count = 0;
    let judge = |p: &[T; 7]| -> Result<Option<Evaluation<T>>, Error> {
        let g = geometry(p);
        if g.validate().is_err() {
            return Ok(None);
        }
        evaluate(&g, options, &options.search).map(Some)
    };
    // Uniform draws.
    let draws = (options.evaluations / 4).max(1);
    let mut redraws = 0;
    while count < draws {
        let p: [T; 7] = core::array::from_fn(|i| lo[i] + width[i] * rng.unit::<T>());
        match judge(&p)? {
            None => {
                redraws += 1;
                if redraws > REDRAWS * draws {
                    break;
                }
            }
            Some(e) => {
                count += 1;
                if best.as_ref().is_none_or(|(_, b)| e.score >= b.score) {
                    best = Some((p, e));
                }
            }
        }
    }
    let Some((mut best_p, mut best_e)) = best else {
        return Err(Error::out_of_range(
            "bounds",
            "contain no valid geometry (l2 > l1, r2 < r1 + l1, zeta1 obtuse, zeta2 and zeta3 acute)",
        ));
    };
    // (1+1) evolution strategy.
    let initial = c::<T>(0.1);
    let (grow, shrink) = (c::<T>(1.5), c::<T>(SHRINK));
    let mut sigma = initial;
    let mut misses = 0;
    while count < options.evaluations && misses < REDRAWS {
        let p: [T; 7] = core::array::from_fn(|i| {
            let step = width[i] * sigma * rng.normal::<T>();
            (best_p[i] + step).max(lo[i]).min(hi[i])
        });
        let Some(e) = judge(&p)? else {
            misses += 1;
            sigma *= shrink;
            continue;
        };
        misses = 0;
        count += 1;
        if e.score > best_e.score {
            sigma *= grow;
        } else {
            sigma *= shrink;
        }
        if e.score >= best_e.score {
            (best_p, best_e) = (p, e);
        }
        if sigma < c(1e-3) {
            sigma = initial;
        }
        sigma = sigma.min(c(0.5));
    }
    let geometry = geometry(&best_p);
    let checked = evaluate(&geometry, options, &options.check)?;
    let worst = match (checked.cylinder, checked.rotation) {
        (Some(cyl), rotation) => {
            let robot = Robot::try_new(geometry, options.limits)?;
            let sampling = CylinderSampling {
                levels: options.check.levels,
                rings: options.check.rings,
                rays: options.check.rays,
            };
            let theta = rotation.unwrap_or(RotationRange {
                min: T::zero(),
                max: T::zero(),
            });
            Some(cylinder_conditioning(
                &robot,
                &cyl,
                &sampling,
                &theta,
                options.check.theta_step,
            )?)
        }
        (None, _) => None,
    };
    Ok(Synthesis {
        geometry,
        searched: best_e,
        checked,
        worst,
        evaluations: count,
    })
}
