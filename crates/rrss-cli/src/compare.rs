//! `rrss compare`: one move planned five ways, as a table on stdout or
//! as JSON.
//!
//! * a: the paper's method: the law flags (by default the 345-corrected
//!   trapezoid at 25 m/s^2 on every leg), k_mix by `entropy`; reported
//!   against the limits, which it does not use;
//! * b: the same law and accelerations, k_mix by `constrained` within the
//!   limits;
//! * c: the fastest move with one common acceleration
//!   (`fastest_move`, `Accelerations::Common`);
//! * d: the fastest move with per-leg accelerations (`PerLeg`);
//! * e: the time-optimal bound of d's path (`time_optimal`): bang-bang in
//!   the path acceleration, not jerk-limited; its peaks are sampled.
//!
//! Rows a-d are planned by the code of `rrss plan` (`plan_move` with the
//! rule of `--kmix entropy`, `constrained`, `fastest`, `fastest-per-leg`),
//! so each equals a separate `rrss plan` run with the same limits. A row
//! whose limits no plan keeps (say the jerk limit under `constrained` at a
//! fixed acceleration) reports why instead of numbers.

use crate::args::{CompareArgs, DynamicLimitArgs, KmixChoice};
use crate::output::print_report;
use crate::setup::{
    bound_of, build_move, build_rule, build_spec, plan_move, pose_str, Analysis, Ctx, Explain,
    Explained, Planned, RuleSetup,
};
use crate::show::num;
use anyhow::{anyhow, Result};
use rrss_core::{Accelerations, KMixRule, Limit, Setpoint, Setpoints, Trajectory};
use serde::Serialize;

/// The comparison's arm jerk limit when neither a flag nor the robot
/// file sets one (rad/s^3).
pub const DEFAULT_JERK: f64 = 20_000.0;
/// Sampling period of the bound's peaks and RMS torque (s).
const BOUND_SAMPLING: f64 = 1e-5;

#[derive(Debug, Serialize)]
struct Row {
    row: &'static str,
    method: String,
    /// Total time of the move (s); `null` when no plan keeps the limits.
    duration_s: Option<f64>,
    k_mix: Option<f64>,
    /// Lift, traverse, descent peak accelerations (m/s^2); `null` for the bound.
    a_max_m_s2: Option<[f64; 3]>,
    peak_qd_rad_s: Option<f64>,
    peak_qdd_rad_s2: Option<f64>,
    /// `null` for the bound: its jerk is unbounded.
    peak_qddd_rad_s3: Option<f64>,
    /// Peak motor-shaft torque over the motors (N m).
    #[serde(rename = "peak_torque_Nm")]
    peak_torque_nm: Option<f64>,
    /// RMS motor torque over the move, of the most loaded motor (N m).
    #[serde(rename = "rms_torque_Nm")]
    rms_torque_nm: Option<f64>,
    /// The limit that binds (a search's), by its parameter.
    binding: Option<&'static str>,
    /// The limits the plan exceeds, by their parameters.
    exceeded: Vec<&'static str>,
    /// How much each exceeded limit is exceeded by (text only).
    #[serde(skip)]
    excess: Vec<String>,
    /// Time-optimal bound of the row's own path (s).
    bound_s: Option<f64>,
    jerk_limited: bool,
    /// Why the row has no plan.
    infeasible: Option<String>,
}

impl Row {
    fn empty(row: &'static str, method: String) -> Row {
        Row {
            row,
            method,
            duration_s: None,
            k_mix: None,
            a_max_m_s2: None,
            peak_qd_rad_s: None,
            peak_qdd_rad_s2: None,
            peak_qddd_rad_s3: None,
            peak_torque_nm: None,
            rms_torque_nm: None,
            binding: None,
            exceeded: Vec::new(),
            excess: Vec::new(),
            bound_s: None,
            jerk_limited: true,
            infeasible: None,
        }
    }

    fn of_plan(
        row: &'static str,
        method: String,
        p: &Planned,
        a: &Analysis,
        rule: &RuleSetup,
    ) -> Row {
        let peaks = &p.sel.peaks;
        let arms = &rule.arms;
        let mut exceeded = Vec::new();
        let mut excess = Vec::new();
        for limit in arms.exceeded(peaks) {
            let (peak, max) = match limit {
                Limit::ArmVelocity => (Some(peaks.qd), Some(arms.qd_max)),
                Limit::ArmAcceleration => (Some(peaks.qdd), Some(arms.qdd_max)),
                Limit::ArmJerk => (peaks.qddd.map(|j| j.value), arms.qddd_max),
                _ => (peaks.torque.map(|t| t.value), arms.torque_max),
            };
            exceeded.push(limit.param().name);
            excess.push(match peak.zip(max) {
                Some((p, m)) => format!("{} by {} %", limit.param(), num(100.0 * (p / m - 1.0))),
                None => limit.param().to_string(),
            });
        }
        if let (Some(cl), Some(z)) = (&rule.clearance, a.lowest_z) {
            if z < cl.z_min {
                exceeded.push("z_min");
                excess.push(format!("z_min (lowest z {} m)", num(z)));
            }
        }
        Row {
            duration_s: Some(p.sel.plan.duration()),
            k_mix: Some(p.sel.plan.k_mix()),
            a_max_m_s2: Some([
                p.spec.lift.a_max,
                p.spec.traverse.a_max,
                p.spec.descent.a_max,
            ]),
            peak_qd_rad_s: Some(peaks.qd),
            peak_qdd_rad_s2: Some(peaks.qdd),
            peak_qddd_rad_s3: peaks.qddd.map(|j| j.value),
            peak_torque_nm: peaks.torque.map(|t| t.value),
            rms_torque_nm: Some(a.duty.rms_torque().max()),
            binding: p.search.map(|s| s.binding.param().name),
            exceeded,
            excess,
            bound_s: Some(a.bound),
            ..Row::empty(row, method)
        }
    }
}

#[derive(Debug, Serialize)]
struct Limits {
    qd_max_rad_s: f64,
    qdd_max_rad_s2: f64,
    qddd_max_rad_s3: Option<f64>,
    #[serde(rename = "torque_max_Nm")]
    torque_max_nm: Option<f64>,
    clearance_z_m: Option<f64>,
    clearance_radius_m: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Report {
    robot: String,
    from: [f64; 4],
    to: [f64; 4],
    lift_m: f64,
    descent_m: f64,
    law: &'static str,
    /// The accelerations of rows a and b, the starting shape of c and d.
    a_max_m_s2: [f64; 3],
    /// The limits of rows b-e (row a is reported against them).
    limits: Limits,
    rows: Vec<Row>,
    /// Row d's time over row e's (its path's time-optimal bound).
    ratio_d_e: Option<f64>,
    /// Sampling period of row e's peaks and RMS torque (s).
    bound_sampling_s: f64,
}

/// A row's plan, or the text of a limit that no plan keeps; other errors
/// (an unreachable pose, a bad flag) end the command.
fn planned(
    ctx: &Ctx,
    mv: &rrss_core::GateMove<f64>,
    spec: &rrss_core::GateSpec<f64>,
    rule: &RuleSetup,
    explain: &Explain,
) -> Result<std::result::Result<(Planned, Analysis), String>> {
    let result = plan_move(ctx, mv, spec, rule, explain)
        .and_then(|p| Ok((p, Analysis::of(ctx, &p, rule, explain)?)));
    match result {
        Ok(found) => Ok(Ok(found)),
        Err(e) => match e.downcast_ref::<Explained>() {
            Some(x) if x.core.limit().is_some() => Ok(Err(x.text.clone())),
            _ => Err(e),
        },
    }
}

pub fn run(ctx: &Ctx, args: &CompareArgs) -> Result<()> {
    let (mv, names) = build_move(ctx, &args.mv)?;
    let spec = build_spec(&args.law)?;
    let robot = ctx.robot();
    let file = ctx.cfg.arm_limits;
    // A flag, else the robot file (build_rule), else the comparison's own
    // defaults.
    let dynamic = DynamicLimitArgs {
        jerk_max: args
            .jerk_max
            .or(file.qddd_max.is_none().then_some(DEFAULT_JERK)),
        torque_max: args.torque_max.or(file
            .torque_max
            .is_none()
            .then_some(robot.dynamics().motor.peak_torque)),
    };
    let rule = |choice| build_rule(ctx, choice, &args.limits, &dynamic, None);
    let rules = [
        (
            "a",
            KmixChoice::Rule {
                rule: KMixRule::Entropy,
                value: None,
            },
        ),
        (
            "b",
            KmixChoice::Rule {
                rule: KMixRule::Constrained,
                value: None,
            },
        ),
        ("c", KmixChoice::Fastest(Accelerations::Common)),
        ("d", KmixChoice::Fastest(Accelerations::PerLeg)),
    ];
    let first = rule(rules[0].1)?;
    let explain = Explain {
        mv: names,
        law: Some(args.law.clone()),
        limits: Some(first.names.clone()),
        clearance_z: args.limits.clearance_z,
    };
    let a = spec.traverse.a_max;
    let accelerations = if spec.lift.a_max == a && spec.descent.a_max == a {
        format!("{} m/s^2", num(a))
    } else {
        format!(
            "{}/{}/{} m/s^2",
            num(spec.lift.a_max),
            num(a),
            num(spec.descent.a_max)
        )
    };
    let law = spec.lift.law.name();
    let methods = [
        format!("paper: {law} {accelerations}, entropy"),
        format!("constrained, {law} {accelerations}"),
        "fastest, one acceleration".to_string(),
        "fastest, per-leg accelerations".to_string(),
    ];
    let mut rows = Vec::new();
    let mut per_leg = None;
    for ((id, choice), method) in rules.into_iter().zip(methods) {
        let setup = rule(choice)?;
        let row = match planned(ctx, &mv, &spec, &setup, &explain)? {
            Ok((p, an)) => {
                let row = Row::of_plan(id, method, &p, &an, &setup);
                if id == "d" {
                    per_leg = Some(p);
                }
                row
            }
            Err(why) => Row {
                infeasible: Some(why),
                ..Row::empty(id, method)
            },
        };
        rows.push(row);
    }
    let method = "time-optimal bound of d's path".to_string();
    let bound_row = match &per_leg {
        Some(p) => {
            let mut nodes = Vec::new();
            let bound = bound_of(ctx, &p.sel.plan, &first, &explain, &mut nodes)?;
            sampled(ctx, &bound, method, p.sel.plan.k_mix())?
        }
        None => Row {
            infeasible: Some("row d has no plan".into()),
            jerk_limited: false,
            ..Row::empty("e", method)
        },
    };
    let ratio = match (rows[3].duration_s, bound_row.duration_s) {
        (Some(d), Some(e)) => Some(d / e),
        _ => None,
    };
    rows.push(bound_row);
    let arms = first.arms;
    let report = Report {
        robot: ctx.origin.clone(),
        from: mv.pick.into(),
        to: mv.place.into(),
        lift_m: mv.lift,
        descent_m: mv.descent(),
        law,
        a_max_m_s2: [spec.lift.a_max, spec.traverse.a_max, spec.descent.a_max],
        limits: Limits {
            qd_max_rad_s: arms.qd_max,
            qdd_max_rad_s2: arms.qdd_max,
            qddd_max_rad_s3: arms.qddd_max,
            torque_max_nm: arms.torque_max,
            clearance_z_m: first.clearance.map(|c| c.z_min),
            clearance_radius_m: first.clearance.map(|c| c.radius),
        },
        rows,
        ratio_d_e: ratio,
        bound_sampling_s: BOUND_SAMPLING,
    };
    print_report(&report, args.json, text)
}

/// Row e: the bound's time, and its peaks and RMS torque from its
/// setpoints every [`BOUND_SAMPLING`] (its jerk is unbounded).
fn sampled<P: Trajectory<f64>>(ctx: &Ctx, bound: &P, method: String, k_mix: f64) -> Result<Row> {
    let stream = Setpoints::new(ctx.robot(), bound, BOUND_SAMPLING)
        .map_err(|e| anyhow!("sampling the time-optimal bound: {e}"))?;
    let duration = bound.duration();
    let (mut qd, mut qdd, mut tau) = (0f64, 0f64, 0f64);
    let mut squared = nalgebra::Vector4::<f64>::zeros();
    let mut previous: Option<(f64, nalgebra::Vector4<f64>)> = None;
    for i in 0..stream.count_total() {
        let s: Setpoint<f64> = stream
            .at(i)
            .map_err(|e| anyhow!("sampling the time-optimal bound: {e}"))?;
        let m = s.torques.motor;
        qd = qd.max(s.joints.qd.amax());
        qdd = qdd.max(s.joints.qdd.amax());
        tau = tau.max(m.amax());
        let t = s.t.min(duration);
        let here = m.component_mul(&m);
        if let Some((t0, before)) = previous {
            // Trapezoidal rule on the squared torque.
            squared += (before + here) * (0.5 * (t - t0));
        }
        previous = Some((t, here));
    }
    let rms = (squared / duration).map(f64::sqrt).max();
    Ok(Row {
        duration_s: Some(duration),
        k_mix: Some(k_mix),
        peak_qd_rad_s: Some(qd),
        peak_qdd_rad_s2: Some(qdd),
        peak_torque_nm: Some(tau),
        rms_torque_nm: Some(rms),
        bound_s: Some(duration),
        jerk_limited: false,
        ..Row::empty("e", method)
    })
}

fn text(r: &Report) -> String {
    let l = &r.limits;
    let opt =
        |v: Option<f64>, unit: &str| v.map_or("none".into(), |v| format!("{} {unit}", num(v)));
    let mut s = format!(
        "# rrss compare: {} -> {}, lift {} m, descent {} m; robot: {}\n",
        pose_str(&r.from.into()),
        pose_str(&r.to.into()),
        num(r.lift_m),
        num(r.descent_m),
        r.robot
    );
    s += &format!(
        "# limits of b-e (a is reported against them): arm {} rad/s, {} rad/s^2, jerk {}, motor torque {}{}\n",
        num(l.qd_max_rad_s),
        num(l.qdd_max_rad_s2),
        opt(l.qddd_max_rad_s3, "rad/s^3"),
        opt(l.torque_max_nm, "N m"),
        match (l.clearance_z_m, l.clearance_radius_m) {
            (Some(z), Some(rad)) => format!(
                "; clearance z >= {} m beyond {} m of pick and place",
                num(z),
                num(rad)
            ),
            _ => String::new(),
        }
    );
    let w = r.rows.iter().map(|row| row.method.len()).max().unwrap_or(6);
    s += &format!(
        "{:<3}  {:<w$}  {:>8}  {:>6}  {:>20}  {:>8}  {:>10}  {:>11}  {:>11}  {:>10}  {}\n",
        "row",
        "method",
        "time_s",
        "k_mix",
        "a_m_s2 (l/t/d)",
        "qd_rad_s",
        "qdd_rad_s2",
        "qddd_rad_s3",
        "tau_peak_Nm",
        "tau_rms_Nm",
        "binding; exceeded"
    );
    for row in &r.rows {
        s += &format!("{:<3}  {:<w$}  ", row.row, row.method);
        let Some(t) = row.duration_s else {
            s += &format!(
                "no plan: {}\n",
                row.infeasible.as_deref().unwrap_or("infeasible")
            );
            continue;
        };
        let f = |v: Option<f64>, d: usize| v.map_or("-".to_string(), |v| format!("{v:.d$}"));
        let a = row.a_max_m_s2.map_or("-".to_string(), |a| {
            format!("{:.3}/{:.3}/{:.3}", a[0], a[1], a[2])
        });
        let jerk = if row.jerk_limited {
            f(row.peak_qddd_rad_s3, 1)
        } else {
            "unbounded".into()
        };
        let mut binding = match (row.binding, row.jerk_limited) {
            (_, false) => format!(
                "- (bang-bang, not jerk-limited; peaks sampled every {} s)",
                num(r.bound_sampling_s)
            ),
            (Some(b), true) => b.to_string(),
            (None, true) => "-".to_string(),
        };
        if !row.excess.is_empty() {
            binding += &format!("; exceeds {}", row.excess.join(", "));
        }
        s += &format!(
            "{t:>8.5}  {:>6}  {a:>20}  {:>8}  {:>10}  {jerk:>11}  {:>11}  {:>10}  {binding}\n",
            f(row.k_mix, 4),
            f(row.peak_qd_rad_s, 4),
            f(row.peak_qdd_rad_s2, 2),
            f(row.peak_torque_nm, 4),
            f(row.rms_torque_nm, 4),
        );
    }
    if let Some(ratio) = r.ratio_d_e {
        s +=
            &format!("d / e = {ratio:.4} (row d's time over the time-optimal bound of its path)\n");
    }
    s
}
