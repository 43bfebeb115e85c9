//! `rrss plan`: one gate move or a whole cycle to a setpoint file.

use crate::args::{OutputArgs, PlanArgs};
use crate::output::{Sink, BUFFER};
use crate::setup::{Ctx, Explain, Job};
use crate::summary::{CycleSummary, MoveSummary, Output, Summary};
use crate::table::Table;
use anyhow::{anyhow, Result};
use indicatif::ProgressBar;
use rrss_core::{Cycle, Setpoints, Trajectory};
use std::io::Write;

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

/// Writes the setpoints of `path` as CSV to `--out` (atomically) or stdout.
pub fn write_setpoints<P: Trajectory<f64>>(
    ctx: &Ctx,
    path: &P,
    out: &OutputArgs,
    explain: &Explain,
    progress: &ProgressBar,
) -> Result<Output> {
    let robot = ctx.robot();
    let stream = Setpoints::new(robot, path, out.dt).map_err(|e| explain.err(e, "setpoints"))?;
    progress.set_length(u64::from(stream.count_total()));
    let mut table = Table::new(out.units, out.state, ctx.cfg.drive);
    let sink = Sink::open(out.out.as_deref(), "--out")?;
    let mut w = csv::WriterBuilder::new()
        .buffer_capacity(BUFFER)
        .from_writer(sink);
    table.write_header(&mut w)?;
    let rows = table.write_path(&mut w, &stream, progress)?;
    w.flush()?;
    let sink = w.into_inner().map_err(|e| anyhow!("{}", e.error()))?;
    sink.finish()?;
    Ok(Output {
        out: match &out.out {
            Some(p) => p.display().to_string(),
            None => "-".into(),
        },
        dt_s: out.dt,
        rows,
        columns: table.header(),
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

pub fn run(ctx: &Ctx, args: &PlanArgs) -> Result<()> {
    check_json(&args.output)?;
    let job = Job::plan(ctx, &args.mv, &args.law, &args.kmix)?;
    let (fwd, explain) = (&job.fwd, &job.explain);
    let hidden = ProgressBar::hidden();
    let (moves, duration, cycle, output) = if args.cycle {
        let back = job.plan_back(ctx)?;
        let dwell = args.dwell.unwrap_or(0.0);
        let cyc = Cycle::try_new(fwd.sel.plan, back.sel.plan, dwell)
            .map_err(|e| explain.err(e, "cycle"))?;
        let output = write_setpoints(ctx, &cyc, &args.output, explain, &hidden)?;
        let t_back = fwd.sel.plan.duration() + dwell;
        let moves = vec![
            MoveSummary::new(fwd, 0.0, dwell),
            MoveSummary::new(&back, t_back, dwell),
        ];
        let total = Trajectory::duration(&cyc);
        let c = CycleSummary {
            dwell_s: dwell,
            cycle_time_s: total,
            cycles_per_minute: cyc.cycles_per_minute(),
        };
        (moves, total, Some(c), output)
    } else {
        let output = write_setpoints(ctx, &fwd.sel.plan, &args.output, explain, &hidden)?;
        let total = fwd.sel.plan.duration();
        (vec![MoveSummary::new(fwd, 0.0, 0.0)], total, None, output)
    };
    let summary = Summary::new(
        "plan",
        &ctx.origin,
        &job.spec,
        &job.rule,
        args.kmix.kmix.name(),
        moves,
        duration,
        cycle,
        output,
    );
    report(&summary, args.output.json)
}
