//! The plans the firmware and the host reference both compute, and the
//! text report both print.
//!
//! This file is compiled twice: into the firmware (`no_std`, libm, thumb)
//! and, through `#[path]`, into `crates/rrss-core/examples/embedded_reference.rs`
//! on the host (std). Both therefore plan exactly the same moves and print
//! them in exactly the same format; `scripts/embedded.sh` compares the two
//! outputs number by number.
//!
//! Only `core` is used here.

use core::fmt::{self, LowerExp, Write};

use nalgebra::Vector4;
use rrss_core::kmix::{self, DEFAULT_DK};
use rrss_core::{
    ArmLimits, Constraints, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Positions, Real,
    Robot, Setpoint, Setpoints,
};

/// Setpoint period (s): a 2 kHz stream.
pub const DT: f64 = 0.5e-3;
/// Peak Cartesian acceleration of every leg of the standard move (m/s^2).
pub const A_MAX: f64 = 25.0;
/// The paper's overlap for the standard move.
pub const K_MIX_FIXED: f64 = 0.73;

fn c<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The legs of the paper's standard move: the 25 x 300 x 25 mm gate at
/// the robot's work plane, 345-corrected trapezoid at 25 m/s^2.
#[inline(never)]
pub fn standard_legs<T: Real>(robot: &Robot<T>) -> Result<GateLegs<T>, Error> {
    let mv = GateMove::standard(robot.limits().work_plane_z);
    GateLegs::plan(&mv, &GateSpec::uniform(Law::corrected345(), c(A_MAX)))
}

/// The standard move overlapped with the paper's fixed k_mix = 0.73.
#[inline(never)]
pub fn plan_fixed<T: Real>(robot: &Robot<T>) -> Result<GatePlan<T>, Error> {
    GatePlan::new(standard_legs(robot)?, c(K_MIX_FIXED))
}

/// The standard move with the smallest k_mix on the 0.01 grid that keeps
/// the default arm limits (rrss's default k_mix rule).
#[inline(never)]
pub fn plan_constrained<T: Real>(robot: &Robot<T>) -> Result<GatePlan<T>, Error> {
    let legs = standard_legs(robot)?;
    let constraints = Constraints {
        arms: ArmLimits::default(),
        clearance: None,
    };
    Ok(kmix::constrained(robot, &legs, &constraints, c(DEFAULT_DK))?.plan)
}

/// Speed of the belt of [`plan_belt_pick`] (m/s).
pub const BELT_SPEED: f64 = 0.5;

/// One pick from a belt, as a cell controller plans it when an item is
/// latched: the intercept of an item 0.3 m upstream on a belt along x at
/// [`BELT_SPEED`], the grip (20 ms) and the retreat to the place pose,
/// both checked against the default arm limits with the belt's tracking
/// included. Returns the approach's gate plan.
#[inline(never)]
pub fn plan_belt_pick<T: Real>(robot: &Robot<T>) -> Result<GatePlan<T>, Error> {
    use rrss_core::plan::belt::{plan_pick, Belt, Item, MoveSpec, PickSpec};
    let z = robot.limits().work_plane_z;
    let zero = T::zero();
    let belt = Belt {
        direction: [T::one(), zero],
        speed: c(BELT_SPEED),
        window_start: c(-0.1),
        window_end: c(0.1),
    };
    let item = Item {
        pose: Vector4::new(c(-0.3), c(0.02), z, zero),
        latch: zero,
    };
    let place = Vector4::new(zero, c(0.12), z, zero);
    let leg = MoveSpec {
        spec: GateSpec::uniform(Law::corrected345(), c(20.0)),
        k_mix: c(0.8),
        lift: c(0.025),
    };
    let how = PickSpec {
        approach: leg,
        retreat: leg,
        grip: c(0.02),
    };
    let pick = plan_pick(&belt, &item, &place, zero, &place, &how)?;
    for plan in [&pick.approach, &pick.retreat] {
        rrss_core::within_limits(robot, plan, &ArmLimits::default())?;
    }
    Ok(pick.approach.plan)
}

/// Rotation of the turning move (rad).
/// (The default robot's parallel-singularity margin holds along the
/// whole move up to about 0.2 rad.)
pub const TURN: f64 = 0.15;

/// The standard move turning the platform by [`TURN`] on the way. The
/// standard move keeps theta = 0, where sin and cos are nearly free; this
/// one shows what a setpoint costs when they are not.
#[inline(never)]
pub fn plan_turning<T: Real>(robot: &Robot<T>, turn: f64) -> Result<GatePlan<T>, Error> {
    let mut mv = GateMove::standard(robot.limits().work_plane_z);
    mv.place.w = c(turn);
    let legs = GateLegs::plan(&mv, &GateSpec::uniform(Law::corrected345(), c(A_MAX)))?;
    GatePlan::new(legs, c(K_MIX_FIXED))
}

/// The setpoint stream of `plan` at period [`DT`].
pub fn stream<'a, T: Real>(
    robot: &'a Robot<T>,
    plan: &'a GatePlan<T>,
) -> Result<Setpoints<'a, T, GatePlan<T>>, Error> {
    Setpoints::new(robot, plan, c(DT))
}

/// Checksum of a stream: sums over all setpoints of q1+q2+q3+q4 and of
/// q1^2+..+q4^2, accumulated in f64 for both scalar types.
#[derive(Clone, Copy, Debug, Default)]
pub struct Checksum {
    /// Setpoints seen.
    pub n: u32,
    /// Sum of the angles (rad).
    pub sum: f64,
    /// Sum of the squared angles (rad^2).
    pub sum_sq: f64,
}

fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

struct V4<'a, T>(&'a Vector4<T>);

impl<T: Real + LowerExp> fmt::Display for V4<'_, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        write!(f, "{:e} {:e} {:e} {:e}", v[0], v[1], v[2], v[3])
    }
}

/// Prints plan `name` in scalar type `tag` ("f32" or "f64"): a header,
/// one `sp` line per setpoint of the positions-only stream (index, t,
/// pose, angles), the full state of the first, middle and last setpoints,
/// and the checksum. Floats are printed with `{:e}`: the shortest text
/// that reads back to the same value, so nothing is lost.
pub fn report<T, W>(
    w: &mut W,
    tag: &str,
    name: &str,
    robot: &Robot<T>,
    plan: &GatePlan<T>,
) -> Result<Checksum, ReportError>
where
    T: Real + LowerExp,
    W: Write,
{
    let sp = stream(robot, plan)?;
    let n = sp.count_total();
    writeln!(
        w,
        "plan {} {} n={} dt={:e} k_mix={:e} duration={:e}",
        tag,
        name,
        n,
        DT,
        plan.k_mix(),
        plan.duration()
    )?;
    let mut sum = Checksum::default();
    for i in 0..n {
        let Positions { t, pose, q } = sp.at(i)?;
        for k in 0..4 {
            let a = to_f64(q[k]);
            sum.sum += a;
            sum.sum_sq += a * a;
        }
        sum.n += 1;
        writeln!(
            w,
            "sp {} {} {} {:e} {} {}",
            tag,
            name,
            i,
            t,
            V4(&pose),
            V4(&q)
        )?;
    }
    for (which, i) in [("first", 0), ("middle", n / 2), ("last", n - 1)] {
        let s: Setpoint<T> = sp.at(i)?;
        writeln!(
            w,
            "full {} {} {} {} {:e} pose {} vel {} acc {} q {} qd {} qdd {}",
            tag,
            name,
            which,
            i,
            s.t,
            V4(&s.cartesian.pose),
            V4(&s.cartesian.velocity),
            V4(&s.cartesian.acceleration),
            V4(&s.joints.q),
            V4(&s.joints.qd),
            V4(&s.joints.qdd)
        )?;
    }
    writeln!(
        w,
        "checksum {} {} n={} sum={:e} sumsq={:e}",
        tag, name, sum.n, sum.sum, sum.sum_sq
    )?;
    Ok(sum)
}

/// Plans both standard moves in scalar type `tag` and reports them (the
/// host reference's entry point; the firmware reports plans it timed).
#[allow(dead_code)]
pub fn report_all<T, W>(w: &mut W, tag: &str) -> Result<(), ReportError>
where
    T: Real + LowerExp,
    W: Write,
{
    let robot = Robot::<T>::default();
    report(w, tag, "fixed", &robot, &plan_fixed(&robot)?)?;
    report(w, tag, "constrained", &robot, &plan_constrained(&robot)?)?;
    report(w, tag, "turning", &robot, &plan_turning(&robot, TURN)?)?;
    // The belt pick is timed, not streamed: its approach plan's duration
    // at a belt speed of BELT_SPEED (informative; not compared).
    let belt = plan_belt_pick(&robot)?;
    writeln!(
        w,
        "belt {} speed={:e} approach_duration={:e}",
        tag,
        BELT_SPEED,
        belt.duration()
    )?;
    Ok(())
}

/// Why a report stopped: the planner refused, or the output failed.
#[derive(Clone, Copy, Debug)]
pub enum ReportError {
    /// rrss-core returned an error.
    Plan(Error),
    /// Writing failed.
    Fmt,
}

impl From<Error> for ReportError {
    fn from(e: Error) -> Self {
        ReportError::Plan(e)
    }
}

impl From<fmt::Error> for ReportError {
    fn from(_: fmt::Error) -> Self {
        ReportError::Fmt
    }
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReportError::Plan(e) => write!(f, "rrss-core: {e}"),
            ReportError::Fmt => f.write_str("output failed"),
        }
    }
}
