//! `rrss plan`: one gate move or a whole cycle to a setpoint file.

use crate::args::{MaxSize, OutputArgs, PlanArgs, DEFAULT_DT};
use crate::output::{Sink, BUFFER};
use crate::setup::{bound_of, cycle_cause, Analysis, Ctx, Explain, Job, Span};
use crate::show::{self, num};
use crate::summary::{CycleSummary, MoveSummary, Output, Parts, Summary};
use crate::table::Table;
use anyhow::{anyhow, Result};
use indicatif::ProgressBar;
use rrss_core::stream::setpoints::MAX_SETPOINTS;
use rrss_core::{Error, Setpoints, Trajectory};
use std::io::Write;
use std::path::Path;

/// Refuses `--json` unless the setpoints go to a file.
pub fn check_json(out: &OutputArgs) -> Result<()> {
    if out.json && Sink::is_stdout(out.out.as_deref()) {
        return Err(anyhow!(
            "--json prints the summary on stdout, so the setpoints need --out FILE (not stdout{})",
            if out.out.is_some() { ", `--out -`" } else { "" }
        ));
    }
    Ok(())
}

/// Refuses a period that is not shorter than the path: its file would
/// hold only the two ends, a step command.
pub fn check_period(duration: f64, dt: f64, span: &Span) -> Result<()> {
    if dt.is_finite() && dt > 0.0 && duration > 0.0 && dt >= duration {
        return Err(anyhow!(
            "--dt {} s: not shorter than {}, which lasts {} s: the setpoints would be its two ends alone \
             (a step); give a --dt below {} s",
            num(dt),
            span.what,
            num(duration),
            num(duration)
        ));
    }
    Ok(())
}

/// The setpoints of `path` at `dt`. More than the core's 2^30 setpoints
/// is blamed on `--dt` when the path would fit at the default period,
/// else on what makes the path that long ([`Span::cause`]).
pub fn stream<'a, P: Trajectory<f64>>(
    ctx: &'a Ctx,
    path: &'a P,
    dt: f64,
    explain: &Explain,
    span: &Span,
) -> Result<Setpoints<'a, f64, P>> {
    let duration = path.duration();
    check_period(duration, dt, span)?;
    Setpoints::new(ctx.robot(), path, dt).map_err(|e| match e {
        Error::OutOfRange { param, .. } if param == "dt" => {
            let too_many = "more than 2^30 setpoints";
            if duration / DEFAULT_DT < f64::from(MAX_SETPOINTS) {
                anyhow!(
                    "--dt {} s: too small for {}, which lasts {} s: {too_many}",
                    num(dt),
                    span.what,
                    num(duration)
                )
            } else {
                anyhow!(
                    "{}: {} lasts {} s ({}): {too_many} at --dt {} s",
                    span.cause.flag,
                    span.what,
                    num(duration),
                    span.cause.how,
                    num(dt)
                )
            }
        }
        e => explain.err(e, "setpoints"),
    })
}

/// Refuses an output whose estimated size, `rows` of `row_bytes` after
/// `fixed` bytes, is above `--max-size`; the message gives the estimate
/// and what makes the path long.
#[allow(clippy::too_many_arguments)]
pub fn check_size(
    file: &str,
    rows: u32,
    row_bytes: f64,
    fixed: f64,
    max: MaxSize,
    duration: f64,
    dt: f64,
    span: &Span,
) -> Result<()> {
    let Some(limit) = max.0 else {
        return Ok(());
    };
    let size = fixed + f64::from(rows) * row_bytes;
    if size <= limit {
        return Ok(());
    }
    // Name the cause when even the default period would be too large.
    let at_default = fixed + (duration / DEFAULT_DT).ceil() * row_bytes;
    let why = if at_default > limit {
        format!(", set by {}: {}", span.cause.flag, span.cause.how)
    } else {
        String::new()
    };
    Err(anyhow!(
        "--max-size {}: the {file} would be about {} ({} rows of about {} bytes: {} lasts {} s at --dt {} s{why}); \
         give a larger --max-size (or `unlimited`) or a longer --dt",
        show::bytes(limit),
        show::bytes(size),
        rows,
        num(row_bytes.round()),
        span.what,
        num(duration),
        num(dt)
    ))
}

/// A setpoint file written but not yet in place: [`Pending::finish`]
/// renames it onto its path (or flushes stdout); dropped, it leaves
/// nothing.
pub struct Pending {
    sink: Sink,
    output: Output,
}

impl Pending {
    pub fn finish(self) -> Result<Output> {
        self.sink.finish()?;
        Ok(self.output)
    }
}

/// Writes the setpoints of `path` as CSV to `dest` (stdout for `None`;
/// `flag` names it in messages) in the columns of `out`, after checking
/// the period and the size ([`stream`], [`check_size`]).
#[allow(clippy::too_many_arguments)]
pub fn write_setpoints<P: Trajectory<f64>>(
    ctx: &Ctx,
    path: &P,
    out: &OutputArgs,
    dest: Option<&Path>,
    flag: &'static str,
    explain: &Explain,
    span: &Span,
    progress: &ProgressBar,
) -> Result<Pending> {
    let stream = stream(ctx, path, out.dt, explain, span)?;
    let rows = stream.count_total();
    let rated = ctx.robot().dynamics().motor.rated_torque;
    let mut table = Table::new(
        out.units,
        out.state,
        out.torques,
        ctx.cfg.drive,
        rated,
        out.dt,
    );
    let header = table.header();
    let columns = header.len() as f64;
    // Rows that fail are written nowhere: the run fails on them.
    let row_bytes = table.row_bytes(&stream, 64).unwrap_or(20.0 * columns);
    let header_bytes = header.iter().map(|h| h.len() + 1).sum::<usize>() as f64;
    check_size(
        "setpoint file",
        rows,
        row_bytes,
        header_bytes,
        out.max_size,
        path.duration(),
        out.dt,
        span,
    )?;
    progress.set_length(u64::from(rows));
    let sink = Sink::open(dest, flag)?;
    let mut w = csv::WriterBuilder::new()
        .buffer_capacity(BUFFER)
        .from_writer(sink);
    table.write_header(&mut w)?;
    let rows = table.write_path(&mut w, &stream, progress)?;
    w.flush()?;
    let sink = w.into_inner().map_err(|e| anyhow!("{}", e.error()))?;
    Ok(Pending {
        sink,
        output: Output {
            out: match dest {
                Some(p) => p.display().to_string(),
                None => "-".into(),
            },
            dt_s: out.dt,
            rows,
            columns: header,
        },
    })
}

/// Prints the summary: JSON on stdout, or text on stderr.
pub fn report(summary: &Summary, json: bool) -> Result<()> {
    if json {
        let mut out = std::io::stdout().lock();
        out.write_all(serde_json::to_string_pretty(summary)?.as_bytes())?;
        out.write_all(b"\n")?;
        out.flush()?;
    } else {
        let _ = std::io::stderr().write_all(summary.text().as_bytes());
    }
    Ok(())
}

/// Refuses a `--bound` path that is stdout or the `--out` path.
fn check_bound(args: &PlanArgs) -> Result<()> {
    let Some(b) = &args.bound else {
        return Ok(());
    };
    if Sink::is_stdout(Some(b)) {
        return Err(anyhow!(
            "--bound {}: needs a file (stdout is for the setpoints or the --json summary)",
            b.display()
        ));
    }
    if args.output.out.as_deref() == Some(b.as_path()) {
        return Err(anyhow!(
            "--bound {}: is the --out file too; give the bound's setpoints a file of their own",
            b.display()
        ));
    }
    Ok(())
}

pub fn run(ctx: &Ctx, args: &PlanArgs) -> Result<()> {
    check_json(&args.output)?;
    check_bound(args)?;
    if let (Some(r), false) = (args.kmix.torque_rms_max, args.cycle) {
        return Err(anyhow!(
            "--torque-rms-max {} N m: the RMS torque limit is over a whole cycle, dwells included: it needs --cycle",
            num(r)
        ));
    }
    let job = Job::plan(ctx, &args.mv, &args.law, &args.kmix)?;
    let explain = &job.explain;
    let rule = &job.rule;
    let robot = ctx.robot();
    let hidden = ProgressBar::hidden();
    let dest = args.output.out.as_deref();
    let (moves, duration, cycle, duty, output, bound_output) = if args.cycle {
        let dwell = args.dwell.unwrap_or(0.0);
        let cp = job.cycle(ctx, dwell)?;
        let (fwd, back) = (&cp.fwd, &cp.back);
        let span = Span {
            what: "the cycle".into(),
            cause: cycle_cause(explain, fwd, back, dwell),
        };
        // The period first: its messages name what makes the path long.
        stream(ctx, &cp.cycle, args.output.dt, explain, &span)?;
        let a_fwd = Analysis::of(ctx, fwd, rule, explain)?;
        let a_back = Analysis::of(ctx, back, rule, explain)?;
        let duty = cp
            .cycle
            .motor_duty(robot)
            .map_err(|e| explain.err(e, "the motors' duty over the cycle"))?;
        let output = write_setpoints(
            ctx,
            &cp.cycle,
            &args.output,
            dest,
            "--out",
            explain,
            &span,
            &hidden,
        )?
        .finish()?;
        let t_back = fwd.sel.plan.duration() + dwell;
        let moves = vec![
            MoveSummary::new(fwd, &a_fwd, rule, 0.0, dwell),
            MoveSummary::new(back, &a_back, rule, t_back, dwell),
        ];
        let total = Trajectory::duration(&cp.cycle);
        let c = CycleSummary {
            dwell_s: dwell,
            cycle_time_s: total,
            cycles_per_minute: cp.cycle.cycles_per_minute(),
        };
        (moves, total, Some(c), duty, output, None)
    } else {
        let fwd = &job.fwd;
        let span = Span {
            what: "the move".into(),
            cause: explain.leg_cause(fwd),
        };
        let plan = &fwd.sel.plan;
        stream(ctx, plan, args.output.dt, explain, &span)?;
        let analysis = Analysis::of(ctx, fwd, rule, explain)?;
        let main = write_setpoints(
            ctx,
            plan,
            &args.output,
            dest,
            "--out",
            explain,
            &span,
            &hidden,
        )?;
        // The bound's own setpoints, in the same columns; both files are
        // put in place only when both are written.
        let bound = match &args.bound {
            Some(path) => {
                let mut nodes = Vec::new();
                let bound = bound_of(ctx, plan, rule, explain, &mut nodes)?;
                let span = Span {
                    what: "the time-optimal bound".into(),
                    cause: span.cause.clone(),
                };
                let out = Some(path.as_path());
                Some(write_setpoints(
                    ctx,
                    &bound,
                    &args.output,
                    out,
                    "--bound",
                    explain,
                    &span,
                    &hidden,
                )?)
            }
            None => None,
        };
        let bound_output = bound.map(Pending::finish).transpose()?;
        let output = main.finish()?;
        let total = plan.duration();
        let moves = vec![MoveSummary::new(fwd, &analysis, rule, 0.0, 0.0)];
        (moves, total, None, analysis.duty, output, bound_output)
    };
    let summary = Summary::new(
        Parts {
            command: "plan",
            robot: &ctx.origin,
            spec: &job.spec,
            rule,
            rule_name: args.kmix.kmix.name(),
            duration,
            cycle,
            duty,
            motor: robot.dynamics().motor,
            output,
            bound_output,
        },
        moves,
    );
    report(&summary, args.output.json)
}
