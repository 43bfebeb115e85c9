//! The robot's dimensions and limits (paper section 2, Fig. 2).

use super::bodies::Dynamics;
use super::drive::Drive;
use crate::real::{c, finite, positive, Real};
use crate::Error;
use nalgebra::Vector3;

/// Which of the two inverse solutions of every chain the robot is built in.
///
/// Named `"elbow-out"` and `"elbow-in"` ([`Branch::NAMES`]), also by
/// serde.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Branch {
    /// Elbow out: the arm points outward and down (`cos(alpha) > 0` over
    /// the usual workspace); the minus sign of the half-angle formula.
    ElbowOut,
    /// Elbow in: the other root.
    ElbowIn,
}

impl Branch {
    /// Both branches.
    pub const ALL: [Branch; 2] = [Branch::ElbowOut, Branch::ElbowIn];
    /// Their names, in the order of [`Branch::ALL`].
    pub const NAMES: [&'static str; 2] = [Branch::ElbowOut.name(), Branch::ElbowIn.name()];

    /// The branch's name: `"elbow-out"` or `"elbow-in"`.
    pub const fn name(self) -> &'static str {
        match self {
            Branch::ElbowOut => "elbow-out",
            Branch::ElbowIn => "elbow-in",
        }
    }

    /// The branch of a name in [`Branch::NAMES`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }
}

/// Dimensions of a 4-RR(SS)2 robot in the paper's symbols (m, rad).
///
/// The prototype's dimensions are not published; [`Geometry::default`]
/// is an illustrative robot of the same type, not the paper's prototype.
///
/// With the `serde` feature it is a table of its fields; missing fields
/// take the default's values, unknown fields are errors. Values are not
/// checked on the way in: call [`Geometry::validate`] (or
/// [`Robot::try_new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct Geometry<T> {
    /// Static-platform radius R1: |a_i| (m).
    pub r1: T,
    /// Moving-platform radius R2: |p_i| (m).
    pub r2: T,
    /// Active-arm length L1 (m).
    pub l1: T,
    /// Parallelogram-rod length L2 (m).
    pub l2: T,
    /// Moving-platform structure angle zeta1: the obtuse angle between
    /// P'1P'3 and P'2P'4 (rad, in (pi/2, pi)).
    pub zeta1: T,
    /// Moving-platform offset angle zeta2 (rad, acute).
    pub zeta2: T,
    /// Static-platform offset angle zeta3 (rad, acute).
    pub zeta3: T,
}

impl<T: Real> Default for Geometry<T> {
    /// r1 = 0.17, r2 = 0.10, l1 = 0.20, l2 = 0.45 m, zeta1 = 140 deg,
    /// zeta2 = -25 deg, zeta3 = 0 (illustrative: the rounded result of the
    /// dimensional synthesis of `docs/workspace.md`, `rrss synth ... --seed
    /// 3`; see the type's docs).
    fn default() -> Self {
        Geometry {
            r1: c(0.17),
            r2: c(0.10),
            l1: c(0.20),
            l2: c(0.45),
            zeta1: c(140f64.to_radians()),
            zeta2: c((-25f64).to_radians()),
            zeta3: c(0.0),
        }
    }
}

impl<T: Real> Geometry<T> {
    /// Checks that the dimensions describe a physical robot.
    pub fn validate(&self) -> Result<(), Error> {
        for (v, n) in [
            (self.r1, "r1"),
            (self.r2, "r2"),
            (self.l1, "l1"),
            (self.l2, "l2"),
        ] {
            positive(v, n)?;
        }
        let zeta1 = finite(self.zeta1, "zeta1")?;
        if !(zeta1 > T::frac_pi_2() && zeta1 < T::pi()) {
            return Err(Error::out_of_range(
                "zeta1",
                "must be an obtuse angle in (pi/2, pi)",
            ));
        }
        for (v, n) in [(self.zeta2, "zeta2"), (self.zeta3, "zeta3")] {
            let v = finite(v, n)?;
            if !(v.abs() < T::frac_pi_2()) {
                return Err(Error::out_of_range(
                    n,
                    "must be an acute angle in (-pi/2, pi/2)",
                ));
            }
        }
        // The Jacobian's rotation column scales with r2 and its rows with
        // the lengths: a dimension below sqrt(eps) of the largest leaves
        // the robot's conditioning below the scalar's resolution.
        let largest = self.r1.max(self.r2).max(self.l1).max(self.l2);
        for (v, n) in [
            (self.r1, "r1"),
            (self.r2, "r2"),
            (self.l1, "l1"),
            (self.l2, "l2"),
        ] {
            if v < largest * T::default_epsilon().sqrt() {
                return Err(Error::out_of_range(
                    n,
                    "too small beside the other dimensions (below sqrt(epsilon) of the largest)",
                ));
            }
        }
        if !(self.l2 > self.l1) {
            return Err(Error::out_of_range("l2", "must be longer than l1"));
        }
        if !(self.r2 < self.r1 + self.l1) {
            return Err(Error::out_of_range("r2", "must be smaller than r1 + l1"));
        }
        Ok(())
    }
}

/// Validated robot: geometry, assembly branch, joint limits and
/// singularity margins, its dynamic model and drives, with the constant
/// vectors of eq. (1) and the robot's constants of eq. (4) cached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot<T> {
    geometry: Geometry<T>,
    limits: RobotLimits<T>,
    dynamics: Dynamics<T>,
    drive: Drive<T>,
    /// x and y of a_i, O to A'_i (m; z is 0), one entry per chain.
    pub(crate) anchor_x: [T; 4],
    pub(crate) anchor_y: [T; 4],
    /// x and y of p_i at theta = 0, O' to P'_i in the platform frame (m).
    pub(crate) platform_x: [T; 4],
    pub(crate) platform_y: [T; 4],
    /// The constants of eq. (4) that depend on the robot alone.
    pub(crate) closure: ClosureConstants<T>,
}

/// The constants of eq. (4) (robot/inverse.rs) that depend on the robot
/// alone, cached in it (the same bits as computed at each pose).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ClosureConstants<T> {
    /// 2 l1 (m).
    pub(crate) two_l1: T,
    /// l1^2 - l2^2 (m^2), the part of C common to every pose.
    pub(crate) l1l1_l2l2: T,
    /// Branch sign s: -1 elbow out, +1 elbow in.
    pub(crate) sign: T,
    /// The serial-singularity margin on `D^2` (m^4): transmission
    /// `D / (2 l1 l2) >= min_transmission`, squared.
    pub(crate) margin2: T,
}

impl<T: Real> ClosureConstants<T> {
    pub(crate) fn new(g: &Geometry<T>, limits: &RobotLimits<T>) -> Self {
        let two_l1 = g.l1 + g.l1;
        let margin = limits.min_transmission * two_l1 * g.l2;
        ClosureConstants {
            two_l1,
            l1l1_l2l2: g.l1 * g.l1 - g.l2 * g.l2,
            sign: match limits.branch {
                Branch::ElbowOut => -T::one(),
                Branch::ElbowIn => T::one(),
            },
            margin2: margin * margin,
        }
    }
}

/// Joint limits, branch and singularity margins of a robot.
///
/// With the `serde` feature it is a table of its fields (the branch by
/// its name); missing fields take the default's values, unknown fields
/// are errors. Values are not checked on the way in: call
/// [`RobotLimits::validate`] (or [`Robot::try_new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct RobotLimits<T> {
    /// Lowest allowed arm angle alpha_i (rad; 0 is horizontal, positive down).
    pub alpha_min: T,
    /// Highest allowed arm angle alpha_i (rad).
    pub alpha_max: T,
    /// Least transmission index `|w_i . (v_i x u_i)|` in [0, 1] (the sine
    /// of the arm-rod transmission angle); below it a chain is reported
    /// as serially singular.
    pub min_transmission: T,
    /// Least normalized determinant of `J_x` (rows scaled to unit length,
    /// rotation column divided by r2) in [0, 1]; below it the pose is
    /// reported as parallel-singular.
    pub min_parallel: T,
    /// Height of the work plane (m, negative: below the static platform);
    /// the default pick and place height and the forward-kinematics seed.
    pub work_plane_z: T,
    /// Assembly branch of every chain.
    pub branch: Branch,
}

impl<T: Real> Default for RobotLimits<T> {
    /// Elbow out, alpha in [-60, 85] deg (so cos(alpha) > 0: elbow out), transmission >= 0.1,
    /// parallel measure >= 0.08, work plane at z = -0.45 m.
    fn default() -> Self {
        RobotLimits {
            alpha_min: c((-60f64).to_radians()),
            alpha_max: c(85f64.to_radians()),
            min_transmission: c(0.1),
            min_parallel: c(0.08),
            work_plane_z: c(-0.45),
            branch: Branch::ElbowOut,
        }
    }
}

impl<T: Real> RobotLimits<T> {
    /// Checks the limits.
    pub fn validate(&self) -> Result<(), Error> {
        let lo = finite(self.alpha_min, "alpha_min")?;
        let hi = finite(self.alpha_max, "alpha_max")?;
        if !(lo < hi) {
            return Err(Error::out_of_range(
                "alpha_max",
                "must be greater than alpha_min",
            ));
        }
        for (v, n) in [
            (self.min_transmission, "min_transmission"),
            (self.min_parallel, "min_parallel"),
        ] {
            let v = finite(v, n)?;
            if !(v >= T::zero() && v < T::one()) {
                return Err(Error::out_of_range(n, "must lie in [0, 1)"));
            }
        }
        if !(finite(self.work_plane_z, "work_plane_z")? < T::zero()) {
            return Err(Error::out_of_range(
                "work_plane_z",
                "must be below the static platform (< 0)",
            ));
        }
        Ok(())
    }
}

impl<T: Real> Default for Robot<T> {
    /// The illustrative default robot ([`Geometry::default`],
    /// [`RobotLimits::default`]).
    fn default() -> Self {
        Self::build(Geometry::default(), RobotLimits::default())
    }
}

impl<T: Real> Robot<T> {
    /// Validates geometry and limits and caches the constant vectors; the
    /// dynamic model is the illustrative [`Dynamics::default`] and the
    /// drives [`Drive::default`] (see [`Robot::with_dynamics`] and
    /// [`Robot::with_drive`]).
    pub fn try_new(geometry: Geometry<T>, limits: RobotLimits<T>) -> Result<Self, Error> {
        geometry.validate()?;
        limits.validate()?;
        Ok(Self::build(geometry, limits))
    }

    fn build(g: Geometry<T>, limits: RobotLimits<T>) -> Self {
        let z = T::zero();
        let (mut anchor_x, mut anchor_y) = ([z; 4], [z; 4]);
        let (mut platform_x, mut platform_y) = ([z; 4], [z; 4]);
        for i in 0..4 {
            // gamma_i = (i-1) pi/2; a_i = R1 (cos, sin)(gamma_i + zeta3).
            let gamma = T::frac_pi_2() * c(i as f64);
            let (s, co) = (gamma + g.zeta3).sin_cos();
            (anchor_x[i], anchor_y[i]) = (g.r1 * co, g.r1 * s);
            // beta_i - theta = (i-1-eps_i) pi/2 + eps_i zeta1 + zeta2, eps_i = 1 for chains 2, 4.
            let eps = (i % 2) as f64;
            let beta = T::frac_pi_2() * c(i as f64 - eps) + g.zeta1 * c(eps) + g.zeta2;
            let (s, co) = beta.sin_cos();
            (platform_x[i], platform_y[i]) = (g.r2 * co, g.r2 * s);
        }
        Robot {
            geometry: g,
            limits,
            dynamics: Dynamics::default(),
            drive: Drive::default(),
            anchor_x,
            anchor_y,
            platform_x,
            platform_y,
            closure: ClosureConstants::new(&g, &limits),
        }
    }

    /// a_i of chain `i` (0-based): O to A'_i (m).
    pub(crate) fn anchor(&self, i: usize) -> Vector3<T> {
        Vector3::new(self.anchor_x[i], self.anchor_y[i], T::zero())
    }

    /// p_i of chain `i` at platform angle (sin, cos) = `(st, ct)`: O' to P'_i (m).
    pub(crate) fn platform_point(&self, i: usize, st: T, ct: T) -> Vector3<T> {
        let (x, y) = (self.platform_x[i], self.platform_y[i]);
        Vector3::new(ct * x - st * y, st * x + ct * y, T::zero())
    }

    /// The robot's dimensions.
    pub fn geometry(&self) -> &Geometry<T> {
        &self.geometry
    }

    /// The robot's limits and branch.
    pub fn limits(&self) -> &RobotLimits<T> {
        &self.limits
    }

    /// The robot's masses, inertias and motors.
    pub fn dynamics(&self) -> &Dynamics<T> {
        &self.dynamics
    }

    /// The same robot with the dynamic model `dynamics`, once validated.
    pub fn with_dynamics(mut self, dynamics: Dynamics<T>) -> Result<Self, Error> {
        dynamics.validate()?;
        self.dynamics = dynamics;
        Ok(self)
    }

    /// The drives: gear, encoder and counting direction of each arm.
    pub fn drive(&self) -> &Drive<T> {
        &self.drive
    }

    /// The same robot with the drives `drive`, once validated.
    pub fn with_drive(mut self, drive: Drive<T>) -> Result<Self, Error> {
        drive.validate()?;
        self.drive = drive;
        Ok(self)
    }
}
