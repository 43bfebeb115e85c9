//! `rrss synth`: the core's dimensional synthesis, a seeded search of
//! the geometry within bounds for the largest inscribed cylinder or the
//! largest rotation range over a required cylinder; the result as a
//! report (text or JSON) and, with --out, as a robot file.

use crate::output::{print_report, write_text};
use crate::setup::Ctx;
use crate::show::num;
use crate::workspace::{parse_span, Span};
use anyhow::{anyhow, Result};
use clap::{Args, ValueEnum};
use rrss_core::robot::synthesis::{
    synthesize, Bounds, Evaluation, Goal, Synthesis, SynthesisOptions, PARAMETERS,
};
use rrss_core::robot::workspace::{Cylinder, RotationRange};
use rrss_core::Geometry;
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GoalKind {
    /// The largest rotation +-h about theta = 0 over a required cylinder (--radius, --z).
    Rotation,
    /// The largest cylinder radius at least --height tall within --z, reaching every angle of --theta.
    Cylinder,
}

#[derive(Debug, Args)]
pub struct SynthArgs {
    /// What to maximize.
    #[arg(long, value_enum, default_value_t = GoalKind::Rotation)]
    pub goal: GoalKind,
    /// Rotation goal: radius of the required cylinder about the z axis (m).
    #[arg(long, value_name = "R", default_value_t = 0.15)]
    pub radius: f64,
    /// Heights MIN,MAX (m): the required cylinder's faces (rotation goal; default: the work plane and
    /// 0.025 m above it, the standard move's span) or the window of the cylinder (cylinder goal;
    /// default: the work plane -0.1 to +0.1).
    #[arg(long, value_name = "MIN,MAX", value_parser = crate::workspace::parse_range, allow_hyphen_values = true)]
    pub z: Option<(f64, f64)>,
    /// Rotation goal: largest half-range searched (rad, at most pi).
    #[arg(long, value_name = "RAD", default_value_t = std::f64::consts::FRAC_PI_2)]
    pub limit: f64,
    /// Cylinder goal: platform angles every point must reach, MIN,MAX (rad).
    #[arg(long, value_name = "MIN,MAX", value_parser = crate::workspace::parse_range, allow_hyphen_values = true,
          default_value = "-0.7853981633974483,0.7853981633974483")]
    pub theta: (f64, f64),
    /// Cylinder goal: least height of the cylinder (m).
    #[arg(long, value_name = "H", default_value_t = 0.025)]
    pub height: f64,
    /// Cylinder goal: largest radius searched (m).
    #[arg(long, value_name = "R", default_value_t = 0.5)]
    pub radius_max: f64,
    /// Bounds of r1: V (fixed) or MIN,MAX (m); default 0.08,0.25.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub r1: Option<Span>,
    /// Bounds of r2 (m); default 0.03,0.12.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub r2: Option<Span>,
    /// Bounds of l1 (m); default 0.12,0.35.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub l1: Option<Span>,
    /// Bounds of l2 (m); default 0.30,0.70.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub l2: Option<Span>,
    /// Bounds of zeta1 (rad, obtuse); default 95 to 175 deg.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub zeta1: Option<Span>,
    /// Bounds of zeta2 (rad, acute); default -60 to 60 deg.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub zeta2: Option<Span>,
    /// Bounds of zeta3 (rad, acute); default -60 to 60 deg.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub zeta3: Option<Span>,
    /// Largest condition number of the Jacobian allowed at every sampled pose; default: the robot's margins alone.
    #[arg(long, value_name = "K")]
    pub max_condition: Option<f64>,
    /// Seed of the search (the same seed gives the same result).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Candidate geometries judged.
    #[arg(long, value_name = "N", default_value_t = 400)]
    pub evaluations: usize,
    /// Write the best robot as a robot file (TOML: the --robot file's, or the built-in, other tables).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

fn bounds(a: &SynthArgs) -> Bounds<f64> {
    let mut b = Bounds::default();
    let set = |s: Option<Span>, lo: &mut f64, hi: &mut f64| match s {
        None => {}
        Some(Span::Value(v)) => (*lo, *hi) = (v, v),
        Some(Span::Range(l, h)) => (*lo, *hi) = (l, h),
    };
    let (mn, mx) = (&mut b.min, &mut b.max);
    set(a.r1, &mut mn.r1, &mut mx.r1);
    set(a.r2, &mut mn.r2, &mut mx.r2);
    set(a.l1, &mut mn.l1, &mut mx.l1);
    set(a.l2, &mut mn.l2, &mut mx.l2);
    set(a.zeta1, &mut mn.zeta1, &mut mx.zeta1);
    set(a.zeta2, &mut mn.zeta2, &mut mx.zeta2);
    set(a.zeta3, &mut mn.zeta3, &mut mx.zeta3);
    b
}

#[derive(Debug, Serialize)]
struct GeometryOut {
    r1_m: f64,
    r2_m: f64,
    l1_m: f64,
    l2_m: f64,
    zeta1_rad: f64,
    zeta2_rad: f64,
    zeta3_rad: f64,
}

impl From<&Geometry<f64>> for GeometryOut {
    fn from(g: &Geometry<f64>) -> Self {
        GeometryOut {
            r1_m: g.r1,
            r2_m: g.r2,
            l1_m: g.l1,
            l2_m: g.l2,
            zeta1_rad: g.zeta1,
            zeta2_rad: g.zeta2,
            zeta3_rad: g.zeta3,
        }
    }
}

#[derive(Debug, Serialize)]
struct EvalOut {
    /// The goal's value: cylinder radius (m) or rotation half-range (rad);
    /// negative: infeasible (minus the share of failing samples).
    objective: f64,
    feasible: bool,
    cylinder: Option<[f64; 3]>,
    rotation_rad: Option<[f64; 2]>,
}

impl From<&Evaluation<f64>> for EvalOut {
    fn from(e: &Evaluation<f64>) -> Self {
        EvalOut {
            objective: e.score,
            feasible: e.feasible,
            cylinder: e.cylinder.map(|c| [c.radius, c.z_bottom, c.z_top]),
            rotation_rad: e.rotation.map(|r| [r.min, r.max]),
        }
    }
}

#[derive(Debug, Serialize)]
struct Constraints {
    max_condition: Option<f64>,
    min_transmission: f64,
    min_parallel: f64,
    worst_transmission: Option<f64>,
    worst_parallel: Option<f64>,
    worst_condition: Option<f64>,
    samples: Option<usize>,
    unreachable_samples: Option<usize>,
}

#[derive(Debug, Serialize)]
struct Report {
    command: &'static str,
    robot: String,
    goal: &'static str,
    objective_unit: &'static str,
    seed: u64,
    evaluations: usize,
    /// Lower and upper bound of each parameter, in the order of `parameters`.
    parameters: [&'static str; 7],
    bounds: [[f64; 2]; 7],
    geometry: GeometryOut,
    searched: EvalOut,
    checked: EvalOut,
    constraints: Constraints,
}

fn text(r: &Report) -> String {
    let g = &r.geometry;
    let mut s = format!(
        "rrss synth: {} goal, seed {}, {} evaluations, limits of {}\n",
        r.goal, r.seed, r.evaluations, r.robot
    );
    s += &format!(
        "  geometry     r1 {} m, r2 {} m, l1 {} m, l2 {} m, zeta1 {:.2} deg, zeta2 {:.2} deg, zeta3 {:.2} deg\n",
        num(g.r1_m),
        num(g.r2_m),
        num(g.l1_m),
        num(g.l2_m),
        g.zeta1_rad.to_degrees(),
        g.zeta2_rad.to_degrees(),
        g.zeta3_rad.to_degrees()
    );
    let eval = |e: &EvalOut| {
        let value = if r.goal == "rotation" && e.feasible {
            format!(
                "{} rad ({:.2} deg)",
                num(e.objective),
                e.objective.to_degrees()
            )
        } else {
            format!("{} {}", num(e.objective), r.objective_unit)
        };
        let mut t = format!("{value}{}", if e.feasible { "" } else { " (infeasible)" });
        if let Some([rad, lo, hi]) = e.cylinder {
            t += &format!(
                ", cylinder radius {} m, z {}..{} m",
                num(rad),
                num(lo),
                num(hi)
            );
        }
        if let Some([lo, hi]) = e.rotation_rad {
            t += &format!(", theta {:.2}..{:.2} deg", lo.to_degrees(), hi.to_degrees());
        }
        t
    };
    s += &format!("  searched     {}\n", eval(&r.searched));
    s += &format!("  checked      {}\n", eval(&r.checked));
    let c = &r.constraints;
    let opt = |v: Option<f64>| v.map_or("-".into(), num);
    s += &format!(
        "  constraints  transmission >= {} (worst {}), parallel >= {} (worst {}), condition <= {} (worst {}), {} of {} samples unreachable\n",
        num(c.min_transmission),
        opt(c.worst_transmission),
        num(c.min_parallel),
        opt(c.worst_parallel),
        c.max_condition.map_or("-".into(), num),
        opt(c.worst_condition),
        c.unreachable_samples.map_or("-".into(), |n| n.to_string()),
        c.samples.map_or("-".into(), |n| n.to_string()),
    );
    s
}

pub fn run(ctx: &Ctx, a: &SynthArgs) -> Result<()> {
    let limits = *ctx.robot().limits();
    let work = limits.work_plane_z;
    let goal = match a.goal {
        GoalKind::Rotation => {
            let (lo, hi) = a.z.unwrap_or((work, work + 0.025));
            Goal::Rotation {
                cylinder: Cylinder {
                    radius: a.radius,
                    z_bottom: lo,
                    z_top: hi,
                },
                limit: a.limit,
            }
        }
        GoalKind::Cylinder => Goal::Cylinder {
            theta: RotationRange {
                min: a.theta.0,
                max: a.theta.1,
            },
            height: a.height,
            z_window: a.z.unwrap_or((work - 0.1, work + 0.1)),
            radius_max: a.radius_max,
        },
    };
    let mut options = SynthesisOptions::new(goal);
    options.bounds = bounds(a);
    options.limits = limits;
    options.max_condition = a.max_condition;
    options.seed = a.seed;
    options.evaluations = a.evaluations;
    let found: Synthesis<f64> = synthesize(&options).map_err(|e| {
        let flag = match e.param().map(|p| p.name) {
            Some(n) if PARAMETERS.contains(&n) => format!("--{n}"),
            Some("radius") => "--radius".into(),
            Some("z_bottom" | "z_top" | "z_window") => "--z".into(),
            Some("limit") => "--limit".into(),
            Some("theta") => "--theta".into(),
            Some("height") => "--height".into(),
            Some("radius_max") => "--radius-max".into(),
            Some("max_condition") => "--max-condition".into(),
            Some("evaluations") => "--evaluations".into(),
            Some("bounds") => "--r1 .. --zeta3".into(),
            _ => "synthesis".into(),
        };
        anyhow!("{flag}: {e}")
    })?;
    let lo = options.bounds.min;
    let hi = options.bounds.max;
    let pairs = |g: &Geometry<f64>| [g.r1, g.r2, g.l1, g.l2, g.zeta1, g.zeta2, g.zeta3];
    let (pl, ph) = (pairs(&lo), pairs(&hi));
    let worst = found.worst;
    let report = Report {
        command: "synth",
        robot: ctx.origin.clone(),
        goal: match a.goal {
            GoalKind::Rotation => "rotation",
            GoalKind::Cylinder => "cylinder",
        },
        objective_unit: match a.goal {
            GoalKind::Rotation => "rad",
            GoalKind::Cylinder => "m",
        },
        seed: a.seed,
        evaluations: found.evaluations,
        parameters: PARAMETERS,
        bounds: std::array::from_fn(|i| [pl[i], ph[i]]),
        geometry: GeometryOut::from(&found.geometry),
        searched: EvalOut::from(&found.searched),
        checked: EvalOut::from(&found.checked),
        constraints: Constraints {
            max_condition: a.max_condition,
            min_transmission: limits.min_transmission,
            min_parallel: limits.min_parallel,
            worst_transmission: worst.map(|w| w.transmission),
            worst_parallel: worst.map(|w| w.parallel),
            worst_condition: worst.map(|w| w.condition),
            samples: worst.map(|w| w.samples),
            unreachable_samples: worst.map(|w| w.unreachable),
        },
    };
    if let Some(out) = &a.out {
        let mut file = ctx.cfg.file;
        file.geometry = found.geometry;
        let config = file
            .build(&out.display().to_string())
            .map_err(|e| anyhow!("--out: {e}"))?;
        write_text(Some(out), "--out", &config.file.to_toml())?;
    }
    print_report(&report, a.json, text)
}
