//! `rrss moves FILE`: a list of chained gate moves, planned one by one
//! by the core and written as one continuous setpoint file.
//!
//! The file is CSV (header `x0,y0,z0,theta0,x1,y1,z1,theta1,lift,descent,dwell`;
//! `x0..z0`, `x1..z1` required, the others optional, an empty cell takes
//! the default) or TOML (`[[move]]` tables with `from`, `to`, `lift`,
//! `descent`, `dwell`; `from` may be left out after the first move).
//! Every move must start where the previous one ended (to
//! [`rrss_core::stream::join_tolerance`]); the plans run one after another
//! as the core's [`Sequence`].

use crate::args::MovesArgs;
use crate::plan::{check_json, report, write_setpoints};
use crate::setup::{
    build_rule, build_spec, plan_move, resolve_lift, Analysis, Cause, Ctx, Explain, MoveNames, Span,
};
use crate::show::num;
use crate::summary::{MoveSummary, Parts, Summary};
use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::Vector4;
use rrss_core::plan::MotorDuty;
use rrss_core::stream::join_tolerance;
use rrss_core::{GateMove, Move, Sequence, Trajectory};
use serde::Deserialize;
use std::io::IsTerminal;
use std::path::Path;
use toml::Spanned;

/// One move as written in the file; `line` is for messages.
#[derive(Clone, Debug)]
pub struct MoveSpec {
    pub from: Option<[f64; 4]>,
    pub to: [f64; 4],
    pub lift: Option<f64>,
    pub descent: Option<f64>,
    pub dwell: Option<f64>,
    /// `move N (line L)`.
    pub label: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlFile {
    #[serde(rename = "move", default)]
    moves: Vec<Spanned<TomlMove>>,
}

/// A `[[move]]` table; the spans give the lines for messages.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlMove {
    from: Option<Spanned<Vec<f64>>>,
    to: Spanned<Vec<f64>>,
    lift: Option<f64>,
    descent: Option<f64>,
    dwell: Option<f64>,
}

const CSV_COLUMNS: [&str; 11] = [
    "x0", "y0", "z0", "theta0", "x1", "y1", "z1", "theta1", "lift", "descent", "dwell",
];
const CSV_REQUIRED: [&str; 6] = ["x0", "y0", "z0", "x1", "y1", "z1"];

fn pose(v: &[f64], what: &str) -> Result<[f64; 4]> {
    match v.len() {
        3 => Ok([v[0], v[1], v[2], 0.0]),
        4 => Ok([v[0], v[1], v[2], v[3]]),
        n => Err(anyhow!(
            "{what}: expected [x, y, z] or [x, y, z, theta] (m, rad), got {n} value(s)"
        )),
    }
}

/// The line (1-based) of byte `at` of `text`.
fn line_of(text: &str, at: usize) -> usize {
    text.get(..at).unwrap_or(text).matches('\n').count() + 1
}

/// Parses a TOML list of moves. Errors give `file:line`; a move's label
/// (for the messages of planning it) gives the line of its `[[move]]`.
pub fn parse_toml(text: &str, origin: &str) -> Result<Vec<MoveSpec>> {
    let file: TomlFile = toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map_or(String::new(), |s| format!(":{}", line_of(text, s.start)));
        anyhow!("{origin}{at}: {}", e.message().trim())
    })?;
    let mut out = Vec::with_capacity(file.moves.len());
    for (i, m) in file.moves.into_iter().enumerate() {
        let line = header_line(text, line_of(text, m.span().start));
        let label = format!("{origin}: move {} (line {line})", i + 1);
        let m = m.into_inner();
        let field = |v: &Spanned<Vec<f64>>, key: &str| {
            let line = line_of(text, v.span().start);
            pose(
                v.get_ref(),
                &format!("{origin}:{line}: move {}: {key}", i + 1),
            )
        };
        out.push(MoveSpec {
            from: m.from.as_ref().map(|v| field(v, "from")).transpose()?,
            to: field(&m.to, "to")?,
            lift: m.lift,
            descent: m.descent,
            dwell: m.dwell,
            label,
        });
    }
    Ok(out)
}

/// The line of the `[[move]]` header of a table whose span starts on
/// `line`: that line, or the closest one above it that is a header (the
/// span of an array-of-tables entry may start at its first key).
fn header_line(text: &str, line: usize) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    (1..=line.min(lines.len()))
        .rev()
        .find(|&l| lines[l - 1].trim_start().starts_with("[[move]]"))
        .unwrap_or(line)
}

/// Parses a CSV list of moves (columns by header name).
pub fn parse_csv(text: &str, origin: &str) -> Result<Vec<MoveSpec>> {
    if text.trim().is_empty() {
        return Err(anyhow!(
            "{origin}: the file is empty (a moves CSV starts with a header row naming its columns, at least {})",
            CSV_REQUIRED.join(",")
        ));
    }
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = r
        .headers()
        .with_context(|| format!("{origin}: header"))?
        .clone();
    let mut index = [None; 11];
    for (j, name) in header.iter().enumerate() {
        let k = CSV_COLUMNS.iter().position(|c| *c == name).ok_or_else(|| {
            anyhow!(
                "{origin}: unknown column `{name}` (known: {})",
                CSV_COLUMNS.join(",")
            )
        })?;
        if index[k].replace(j).is_some() {
            return Err(anyhow!("{origin}: column `{name}` appears twice"));
        }
    }
    for req in CSV_REQUIRED {
        let k = CSV_COLUMNS.iter().position(|c| *c == req).unwrap_or(0);
        if index[k].is_none() {
            return Err(anyhow!(
                "{origin}: missing column `{req}` (required: {})",
                CSV_REQUIRED.join(",")
            ));
        }
    }
    let mut out = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{origin}: row {}", i + 1))?;
        let line = rec.position().map_or(i as u64 + 2, |p| p.line());
        let label = format!("{origin}: move {} (line {line})", i + 1);
        let mut v = [None; 11];
        for (k, slot) in v.iter_mut().enumerate() {
            let Some(cell) = index[k].and_then(|j| rec.get(j)).filter(|c| !c.is_empty()) else {
                continue;
            };
            *slot = Some(cell.parse::<f64>().map_err(|_| {
                anyhow!(
                    "{label}: column `{}`: `{cell}` is not a number",
                    CSV_COLUMNS[k]
                )
            })?);
        }
        for req in CSV_REQUIRED {
            let k = CSV_COLUMNS.iter().position(|c| *c == req).unwrap_or(0);
            if v[k].is_none() {
                return Err(anyhow!("{label}: column `{req}` is empty"));
            }
        }
        let g = |k: usize| v[k].unwrap_or(0.0);
        out.push(MoveSpec {
            from: Some([g(0), g(1), g(2), g(3)]),
            to: [g(4), g(5), g(6), g(7)],
            lift: v[8],
            descent: v[9],
            dwell: v[10],
            label,
        });
    }
    Ok(out)
}

/// Reads a moves file: TOML for `.toml`, CSV otherwise.
pub fn read(path: &Path) -> Result<Vec<MoveSpec>> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow!("{origin}: cannot read the moves file: {e}"))?;
    let moves = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("toml") => parse_toml(&text, &origin)?,
        _ => parse_csv(&text, &origin)?,
    };
    if moves.is_empty() {
        return Err(anyhow!(
            "{origin}: no moves in the file{}",
            if text.trim().is_empty() {
                " (it is empty)"
            } else {
                ""
            }
        ));
    }
    Ok(moves)
}

pub fn run(ctx: &Ctx, args: &MovesArgs) -> Result<()> {
    check_json(&args.output)?;
    let specs = read(&args.file)?;
    let spec = build_spec(&args.law)?;
    let k = &args.kmix;
    let rule = build_rule(ctx, k.kmix, &k.limits, &k.dynamic, k.torque_rms_max)?;
    if !(args.dwell.is_finite() && args.dwell >= 0.0) {
        return Err(anyhow!(
            "--dwell: must be a finite time >= 0 s (got {})",
            num(args.dwell)
        ));
    }
    let default_lift = GateMove::standard(ctx.robot().limits().work_plane_z).lift;
    let mut prev: Option<Vector4<f64>> = None;
    let mut moves = Vec::with_capacity(specs.len());
    let mut summaries = Vec::with_capacity(specs.len());
    // The motors' duty over the file: every move, and holding the robot
    // at each move's place pose through its dwell.
    let mut duty: Option<MotorDuty<f64>> = None;
    let mut t = 0.0;
    // What makes the sequence long: the longest move, or the longest
    // dwell when the dwells are most of it.
    let (mut move_time, mut dwell_time) = (0.0, 0.0);
    let mut longest_move: Option<(f64, Cause)> = None;
    let mut longest_dwell: Option<(f64, String)> = None;
    for m in &specs {
        let place = Vector4::from(m.to);
        let pick = match (m.from, prev) {
            (Some(f), Some(p)) => {
                let f = Vector4::from(f);
                if (f - p).abs().max() > join_tolerance::<f64>() {
                    return Err(anyhow!(
                        "{}: from {} is not where the previous move ends, {}: the setpoints would jump",
                        m.label,
                        crate::setup::pose_str(&f),
                        crate::setup::pose_str(&p)
                    ));
                }
                p
            }
            (Some(f), None) => Vector4::from(f),
            (None, Some(p)) => p,
            (None, None) => return Err(anyhow!("{}: the first move needs `from`", m.label)),
        };
        let names = (
            format!("{}: lift", m.label),
            format!("{}: descent", m.label),
        );
        let (lift, derived) = resolve_lift(
            &pick,
            &place,
            m.lift,
            m.descent,
            default_lift,
            (&names.0, &names.1),
        )?;
        let dwell = m.dwell.unwrap_or(args.dwell);
        if !(dwell.is_finite() && dwell >= 0.0) {
            return Err(anyhow!(
                "{}: dwell must be a finite time >= 0 s (got {})",
                m.label,
                num(dwell)
            ));
        }
        let explain = Explain {
            mv: MoveNames {
                pick: format!("{}: from", m.label),
                place: format!("{}: to", m.label),
                lift: if derived {
                    names.1.clone()
                } else {
                    names.0.clone()
                },
                traverse: format!("{}: from/to", m.label),
            },
            law: Some(args.law.clone()),
            limits: Some(rule.names.clone()),
            clearance_z: args.kmix.limits.clearance_z,
        };
        let planned = plan_move(ctx, &GateMove { pick, place, lift }, &spec, &rule, &explain)
            .map_err(|e| {
                if e.to_string().starts_with(&m.label) {
                    e
                } else {
                    anyhow!("{}: {e:#}", m.label)
                }
            })?;
        let label = |e: anyhow::Error| anyhow!("{}: {e:#}", m.label);
        let analysis = Analysis::of(ctx, &planned, &rule, &explain).map_err(label)?;
        let zero = Vector4::zeros();
        let hold = ctx
            .robot()
            .inverse_dynamics(&place, &zero, &zero)
            .map_err(|e| label(explain.err(e, "holding at the place pose")))?;
        let this = analysis.duty.then(&MotorDuty::rest(hold.motor, dwell));
        duty = Some(duty.map_or(this, |d| d.then(&this)));
        let d = planned.sel.plan.duration();
        if longest_move.as_ref().is_none_or(|(best, _)| d > *best) {
            let mut cause = explain.leg_cause(&planned);
            cause.how = format!("{}: {}", m.label, cause.how);
            longest_move = Some((d, cause));
        }
        if longest_dwell.as_ref().is_none_or(|(best, _)| dwell > *best) {
            let flag = match m.dwell {
                Some(_) => format!("{}: dwell {} s", m.label, num(dwell)),
                None => format!("--dwell {} s", num(dwell)),
            };
            longest_dwell = Some((dwell, flag));
        }
        (move_time, dwell_time) = (move_time + d, dwell_time + dwell);
        summaries.push(MoveSummary::new(&planned, &analysis, &rule, t, dwell));
        t += planned.sel.plan.duration() + dwell;
        moves.push(Move::new(planned.sel.plan, dwell));
        prev = Some(place);
    }
    let sequence =
        Sequence::new(&mut moves).map_err(|(i, e)| anyhow!("{}: {e}", specs[i].label))?;
    let progress = if std::io::stderr().is_terminal() {
        let pb = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} setpoints {eta}") {
            pb.set_style(style);
        }
        pb
    } else {
        ProgressBar::hidden()
    };
    let explain = Explain {
        mv: MoveNames::flags(false),
        law: Some(args.law.clone()),
        limits: Some(rule.names.clone()),
        clearance_z: args.kmix.limits.clearance_z,
    };
    let cause = match (longest_move, longest_dwell) {
        (_, Some((_, flag))) if dwell_time >= move_time => Cause {
            flag,
            how: "the rest after the moves".into(),
        },
        (Some((_, cause)), _) => cause,
        _ => Cause {
            flag: "--dwell".into(),
            how: "the rest after the moves".into(),
        },
    };
    let span = Span {
        what: match specs.len() {
            1 => "the move".into(),
            n => format!("the {n} moves"),
        },
        cause,
    };
    let output = write_setpoints(
        ctx,
        &sequence,
        &args.output,
        args.output.out.as_deref(),
        "--out",
        &explain,
        &span,
        &progress,
    )?
    .finish()?;
    progress.finish_and_clear();
    let summary = Summary::new(
        Parts {
            command: "moves",
            robot: &ctx.origin,
            spec: &spec,
            rule: &rule,
            rule_name: args.kmix.kmix.name(),
            duration: sequence.duration(),
            cycle: None,
            // `read` refuses a file without moves.
            duty: duty.unwrap_or(MotorDuty::rest(Vector4::zeros(), 0.0)),
            motor: ctx.robot().dynamics().motor,
            output,
            bound_output: None,
        },
        summaries,
    );
    report(&summary, args.output.json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_columns_in_any_order_with_defaults() {
        let m = parse_csv(
            "z1,x0,y0,z0,x1,y1,dwell\n-0.44,-0.1,0,-0.45,0.1,0,\n",
            "m.csv",
        )
        .unwrap();
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].from, Some([-0.1, 0.0, -0.45, 0.0]));
        assert_eq!(m[0].to, [0.1, 0.0, -0.44, 0.0]);
        assert_eq!((m[0].lift, m[0].descent, m[0].dwell), (None, None, None));
        assert_eq!(m[0].label, "m.csv: move 1 (line 2)");
        assert!(parse_csv("x0,y0,z0,x1,y1\n", "m.csv")
            .unwrap_err()
            .to_string()
            .contains("`z1`"));
        assert!(parse_csv("x0,x0,y0,z0,x1,y1,z1\n", "m.csv")
            .unwrap_err()
            .to_string()
            .contains("twice"));
    }

    #[test]
    fn toml_from_is_optional_and_poses_take_three_or_four_values() {
        let m = parse_toml("[[move]]\nfrom = [0, 0, -0.45]\nto = [0.1, 0, -0.45, 0.2]\n[[move]]\nto = [0, 0, -0.45]\n", "m.toml")
            .unwrap();
        assert_eq!(m[1].from, None);
        assert_eq!(m[0].to, [0.1, 0.0, -0.45, 0.2]);
        assert_eq!(m[0].label, "m.toml: move 1 (line 1)");
        assert_eq!(m[1].label, "m.toml: move 2 (line 4)");
        let e = parse_toml("[[move]]\nto = [0, 0]\n", "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.toml:2: move 1: to") && e.contains("2 value(s)"),
            "{e}"
        );
    }
}
