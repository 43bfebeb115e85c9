//! `rrss laws`: every motion law for one move of length `--distance` at
//! `--amax` (the paper's Table 1, for all laws and with the coefficients
//! measured on the core's own profiles).
//!
//! The joint-space column is the peak arm acceleration of a vertical
//! move of that length and law, upward from `--at` (default: the centre
//! of the work plane), planned and measured by the core.

use crate::args::LawsArgs;
use crate::output::print_report;
use crate::setup::{build_law, pose_str, Ctx};
use anyhow::{anyhow, Result};
use nalgebra::Vector4;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::{arm_peaks, GateLegs, GateMove, GatePlan, GateSpec, Law, LegSpec, Profile};
use serde::Serialize;

#[derive(Debug, Serialize)]
struct Row {
    law: &'static str,
    duration_s: f64,
    cv: f64,
    ca: f64,
    /// `None` (JSON null) when the jerk is unbounded.
    cj: Option<f64>,
    v_peak_m_s: f64,
    a_peak_m_s2: f64,
    peak_qd_rad_s: f64,
    peak_qdd_rad_s2: f64,
    peak_qdd_deg_s2: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    distance_m: f64,
    a_max_m_s2: f64,
    v_max_m_s: Option<f64>,
    /// Start of the vertical move (x, y, z, theta).
    at: [f64; 4],
    laws: Vec<Row>,
}

fn row(ctx: &Ctx, law: Law<f64>, args: &LawsArgs, at: &Vector4<f64>) -> Result<Row> {
    let flag = |e: rrss_core::Error| {
        let name = match e.param().map(|p| p.name) {
            Some("distance") => "--distance",
            Some("a_max") => "--amax",
            Some("v_max") => "--vmax",
            Some("lambda1") => "--lambda1",
            _ => "--law",
        };
        anyhow!("{name}: {e} (law {})", law.name())
    };
    let profile =
        Profile::from_acceleration(law, args.distance, args.amax, args.vmax).map_err(flag)?;
    let coef = law.coefficients().map_err(flag)?;
    let peaks = profile.peaks();
    let leg = LegSpec {
        law,
        a_max: args.amax,
        v_max: args.vmax,
    };
    let spec = GateSpec {
        lift: leg,
        traverse: leg,
        descent: leg,
        ..GateSpec::uniform(law, args.amax)
    };
    let up = GateMove {
        pick: *at,
        place: at + Vector4::new(0.0, 0.0, args.distance, 0.0),
        lift: args.distance,
    };
    let robot = ctx.robot();
    for (p, what) in [(&up.pick, "start"), (&up.place, "end")] {
        robot.inverse_checked(p).map_err(|e| {
            anyhow!(
                "--at/--distance: the {what} of the vertical move {} is not reachable: {e} (robot: {})",
                pose_str(p),
                ctx.origin
            )
        })?;
    }
    let legs = GateLegs::plan(&up, &spec).map_err(flag)?;
    let plan = GatePlan::new(legs, 1.0).map_err(flag)?;
    let arms = arm_peaks(robot, &plan).map_err(|e| {
        anyhow!(
            "--at/--distance: the vertical move leaves the workspace: {e} (robot: {})",
            ctx.origin
        )
    })?;
    Ok(Row {
        law: law.name(),
        duration_s: profile.duration(),
        cv: coef.cv,
        ca: coef.ca,
        cj: coef.cj,
        v_peak_m_s: peaks.v,
        a_peak_m_s2: peaks.a,
        peak_qd_rad_s: arms.qd,
        peak_qdd_rad_s2: arms.qdd,
        peak_qdd_deg_s2: arms.qdd.to_degrees(),
    })
}

pub fn run(ctx: &Ctx, args: &LawsArgs) -> Result<()> {
    if !(args.distance.is_finite() && args.distance > 0.0) {
        return Err(anyhow!(
            "--distance: must be a finite length > 0 m (got {})",
            crate::show::num(args.distance)
        ));
    }
    let at = match args.at {
        Some(p) => Vector4::from(p),
        None => Vector4::new(0.0, 0.0, ctx.robot().limits().work_plane_z, 0.0),
    };
    if !at.iter().all(|v| v.is_finite()) {
        return Err(anyhow!("--at: must be finite (got {})", pose_str(&at)));
    }
    let mut laws = Vec::with_capacity(LAW_NAMES.len());
    for name in LAW_NAMES {
        let lambda1 = if name == "345-corrected" {
            args.lambda1
        } else {
            None
        };
        laws.push(row(ctx, build_law(name, lambda1)?, args, &at)?);
    }
    let report = Report {
        distance_m: args.distance,
        a_max_m_s2: args.amax,
        v_max_m_s: args.vmax,
        at: at.into(),
        laws,
    };
    print_report(&report, args.json, text)
}

fn text(r: &Report) -> String {
    let mut s = format!(
        "# motion laws for L = {} m at a_max = {} m/s^2{}; arm peaks of a vertical move up from ({}, {}, {})\n",
        r.distance_m,
        r.a_max_m_s2,
        r.v_max_m_s.map_or(String::new(), |v| format!(", v_max = {v} m/s")),
        r.at[0],
        r.at[1],
        r.at[2]
    );
    s += &format!(
        "{:<22}  {:>10}  {:>7}  {:>7}  {:>9}  {:>10}  {:>11}  {:>13}  {:>15}  {:>15}\n",
        "law",
        "duration_s",
        "Cv",
        "Ca",
        "Cj",
        "v_peak_m_s",
        "a_peak_m_s2",
        "peak_qd_rad_s",
        "peak_qdd_rad_s2",
        "peak_qdd_deg_s2"
    );
    for l in &r.laws {
        let cj = l.cj.map_or("unbounded".to_string(), |c| format!("{c:.3}"));
        s += &format!(
            "{:<22}  {:>10.6}  {:>7.4}  {:>7.4}  {:>9}  {:>10.4}  {:>11.4}  {:>13.4}  {:>15.3}  {:>15.1}\n",
            l.law,
            l.duration_s,
            l.cv,
            l.ca,
            cj,
            l.v_peak_m_s,
            l.a_peak_m_s2,
            l.peak_qd_rad_s,
            l.peak_qdd_rad_s2,
            l.peak_qdd_deg_s2
        );
    }
    s
}
