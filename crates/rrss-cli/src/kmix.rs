//! `rrss kmix`: the core's k_mix sweep for one move and the choice of a
//! rule, as a table on stdout or as JSON.

use crate::args::{DynamicLimitArgs, KmixArgs, KmixChoice};
use crate::output::print_report;
use crate::setup::{build_move, build_rule, build_spec, plan_move, Ctx, Explain};
use anyhow::Result;
use rrss_core::kmix::{self, SweepRow};
use rrss_core::GateLegs;
use serde::Serialize;

#[derive(Debug, Serialize)]
struct Row {
    k_mix: f64,
    duration_s: f64,
    peak_qdd_rad_s2: f64,
    peak_qd_rad_s: f64,
    score: f64,
    /// Both peaks within the arm limits in force.
    within_limits: bool,
}

#[derive(Debug, Serialize)]
struct Choice {
    k_mix: f64,
    duration_s: f64,
    peak_qd_rad_s: f64,
    peak_qdd_rad_s2: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    rule: &'static str,
    law: &'static str,
    k_mix_min: f64,
    dk: f64,
    qd_max_rad_s: f64,
    qdd_max_rad_s2: f64,
    chosen: Choice,
    sweep: Vec<Row>,
}

pub fn run(ctx: &Ctx, args: &KmixArgs) -> Result<()> {
    let (mv, names) = build_move(ctx, &args.mv)?;
    let spec = build_spec(&args.law)?;
    let choice = KmixChoice::Rule {
        rule: args.rule,
        value: None,
    };
    let rule = build_rule(
        ctx,
        choice,
        &args.limits,
        &DynamicLimitArgs::default(),
        None,
    )?;
    let explain = Explain {
        mv: names,
        law: Some(args.law.clone()),
        limits: Some(rule.names.clone()),
        clearance_z: args.limits.clearance_z,
    };
    let chosen = plan_move(ctx, &mv, &spec, &rule, &explain)?;
    let legs: &GateLegs<f64> = &chosen.legs;
    let n = kmix::grid_len(legs, rule.dk).map_err(|e| explain.err(e, "k_mix grid"))?;
    let mut rows: Vec<SweepRow<f64>> = vec![SweepRow::default(); n];
    let n = kmix::sweep(ctx.robot(), legs, rule.dk, &mut rows).map_err(|e| {
        explain.err(
            e,
            "sweeping k_mix (some grid point's path leaves the workspace)",
        )
    })?;
    let arms = rule.arms;
    let report = Report {
        rule: args.rule.name(),
        law: spec.lift.law.name(),
        k_mix_min: legs.k_mix_min(),
        dk: rule.dk,
        qd_max_rad_s: arms.qd_max,
        qdd_max_rad_s2: arms.qdd_max,
        chosen: Choice {
            k_mix: chosen.sel.plan.k_mix(),
            duration_s: chosen.sel.plan.duration(),
            peak_qd_rad_s: chosen.sel.peaks.qd,
            peak_qdd_rad_s2: chosen.sel.peaks.qdd,
        },
        sweep: rows[..n]
            .iter()
            .map(|r| Row {
                k_mix: r.k_mix,
                duration_s: r.duration,
                peak_qdd_rad_s2: r.peak_qdd,
                peak_qd_rad_s: r.peak_qd,
                score: r.score,
                within_limits: r.peak_qd <= arms.qd_max && r.peak_qdd <= arms.qdd_max,
            })
            .collect(),
    };
    print_report(&report, args.json, text)
}

fn text(r: &Report) -> String {
    let mut s = format!(
        "# k_mix sweep: {} law, k_mix_min {:.6}, dk {}, limits {} rad/s, {} rad/s^2\n",
        r.law, r.k_mix_min, r.dk, r.qd_max_rad_s, r.qdd_max_rad_s2
    );
    s += &format!(
        "{:>8}  {:>12}  {:>16}  {:>14}  {:>10}  {:>6}\n",
        "k_mix", "duration_s", "peak_qdd_rad_s2", "peak_qd_rad_s", "score", "within"
    );
    for row in &r.sweep {
        let mark = if (row.k_mix - r.chosen.k_mix).abs() < 1e-12 {
            "  <- chosen"
        } else {
            ""
        };
        s += &format!(
            "{:>8.4}  {:>12.6}  {:>16.3}  {:>14.4}  {:>10.6}  {:>6}{mark}\n",
            row.k_mix,
            row.duration_s,
            row.peak_qdd_rad_s2,
            row.peak_qd_rad_s,
            row.score,
            if row.within_limits { "yes" } else { "no" }
        );
    }
    s += &format!(
        "chosen ({}): k_mix = {:.4}, duration {:.6} s, peak arm velocity {:.4} rad/s, peak arm acceleration {:.3} rad/s^2\n",
        r.rule, r.chosen.k_mix, r.chosen.duration_s, r.chosen.peak_qd_rad_s, r.chosen.peak_qdd_rad_s2
    );
    s
}
