//! `rrss plot`: the move as SVG (the paper's Fig. 6 and 10): the end
//! effector's path in side (x-z) and top (x-y) view, and the four arms'
//! angle, angular velocity and angular acceleration against time.
//!
//! Every curve is one `<polyline>`: two path views and 3 x 4 arm curves.
//! The samples are the core's setpoints at `--dt`.

use crate::args::{PlotArgs, PlotUnits};
use crate::output::write_text;
use crate::plan::{check_size, stream};
use crate::setup::{cycle_cause, Ctx, Explain, Job, Span};
use anyhow::{anyhow, Result};
use plotters::prelude::*;
use rrss_core::Trajectory;
use std::path::Path;

/// Colours of chains 1..4.
const CHAIN_COLORS: [RGBColor; 4] = [
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
];

/// Sampled curves of a move.
struct Samples {
    t: Vec<f64>,
    /// (x, y, z) of the end effector.
    xyz: Vec<[f64; 3]>,
    /// Arm angle, velocity, acceleration per sample, chains 1..4.
    arms: [Vec<[f64; 4]>; 3],
}

/// Estimated SVG bytes per sample: a point (`123,456 `) in each of the
/// 14 curves.
const SVG_SAMPLE_BYTES: f64 = 14.0 * 8.0;
/// Estimated SVG bytes besides the curves: axes, labels, titles.
const SVG_FIXED_BYTES: f64 = 200_000.0;

fn sample<P: Trajectory<f64>>(
    ctx: &Ctx,
    path: &P,
    args: &PlotArgs,
    scale: f64,
    explain: &Explain,
    span: &Span,
) -> Result<Samples> {
    let stream = stream(ctx, path, args.dt, explain, span)?;
    check_size(
        "SVG file",
        stream.count_total(),
        SVG_SAMPLE_BYTES,
        SVG_FIXED_BYTES,
        args.max_size,
        path.duration(),
        args.dt,
        span,
    )?;
    let n = stream.count_total() as usize;
    let mut s = Samples {
        t: Vec::with_capacity(n),
        xyz: Vec::with_capacity(n),
        arms: [
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        ],
    };
    for sp in stream {
        let sp = sp.map_err(|e| anyhow!("setpoint: {e} (the path leaves the workspace)"))?;
        let p = sp.cartesian.pose;
        s.t.push(sp.t);
        s.xyz.push([p.x, p.y, p.z]);
        let j = sp.joints;
        s.arms[0].push(std::array::from_fn(|i| j.q[i] * scale));
        s.arms[1].push(std::array::from_fn(|i| j.qd[i] * scale));
        s.arms[2].push(std::array::from_fn(|i| j.qdd[i] * scale));
    }
    Ok(s)
}

/// `[lo, hi]` of `v`, widened so the range is never empty.
fn range(v: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    let pad = ((hi - lo) * 0.05).max(1e-3 * (hi.abs().max(lo.abs()).max(1.0)));
    (lo - pad)..(hi + pad)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn draw_path(area: &Area, title: &str, pts: Vec<(f64, f64)>, labels: (&str, &str)) -> Result<()> {
    let xr = range(pts.iter().map(|p| p.0));
    let yr = range(pts.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(xr, yr)
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))
        .map_err(|e| anyhow!("{e}"))?;
    Ok(())
}

fn draw_arms(area: &Area, title: &str, t: &[f64], v: &[[f64; 4]], unit: &str) -> Result<()> {
    let tr = range(t.iter().copied());
    let yr = range(v.iter().flat_map(|r| r.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(tr, yr)
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(unit)
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    for (i, color) in CHAIN_COLORS.iter().enumerate() {
        let pts = t.iter().zip(v).map(|(&t, r)| (t, r[i]));
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?;
    }
    Ok(())
}

fn render(s: &Samples, units: PlotUnits, title: &str) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 1300)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| anyhow!("{e}"))?;
        let (top, bottom) = root.split_vertically(360);
        let views = top.split_evenly((1, 2));
        let side = s.xyz.iter().map(|p| (p[0], p[2])).collect();
        draw_path(&views[0], "side view (x-z)", side, ("x (m)", "z (m)"))?;
        let plan = s.xyz.iter().map(|p| (p[0], p[1])).collect();
        draw_path(&views[1], "top view (x-y)", plan, ("x (m)", "y (m)"))?;
        let rows = bottom.split_evenly((3, 1));
        let u = match units {
            PlotUnits::Deg => "deg",
            PlotUnits::Rad => "rad",
        };
        let key = "chains 1-4: red, blue, green, purple";
        let panels = [
            (format!("arm angle ({key})"), u.to_string()),
            ("arm angular velocity".to_string(), format!("{u}/s")),
            ("arm angular acceleration".to_string(), format!("{u}/s^2")),
        ];
        for (k, (name, unit)) in panels.iter().enumerate() {
            draw_arms(&rows[k], name, &s.t, &s.arms[k], unit)?;
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    Ok(svg)
}

/// Refuses an output file name with another extension than `.svg` (a
/// name without one, such as `-` or `/dev/stdout`, is taken as it is).
fn check_extension(out: &Path) -> Result<()> {
    match out.extension() {
        Some(ext) if !ext.eq_ignore_ascii_case("svg") => Err(anyhow!(
            "--out {}: rrss plot writes SVG only; name the file *.svg (convert it to {} with another tool)",
            out.display(),
            ext.to_string_lossy().to_uppercase()
        )),
        _ => Ok(()),
    }
}

pub fn run(ctx: &Ctx, args: &PlotArgs) -> Result<()> {
    check_extension(&args.out)?;
    if let (Some(r), false) = (args.kmix.torque_rms_max, args.cycle) {
        return Err(anyhow!(
            "--torque-rms-max {} N m: the RMS torque limit is over a whole cycle, dwells included: it needs --cycle",
            crate::show::num(r)
        ));
    }
    let job = Job::plan(ctx, &args.mv, &args.law, &args.kmix)?;
    let (fwd, explain, spec) = (&job.fwd, &job.explain, &job.spec);
    let scale = match args.units {
        PlotUnits::Deg => 1f64.to_degrees(),
        PlotUnits::Rad => 1.0,
    };
    let k = fwd.sel.plan.k_mix();
    let (samples, title) = if args.cycle {
        let dwell = args.dwell.unwrap_or(0.0);
        let cp = job.cycle(ctx, dwell)?;
        let (fwd, back, cyc) = (&cp.fwd, &cp.back, &cp.cycle);
        let title = format!(
            "rrss: {} cycle, k_mix {:.2}/{:.2}, {:.4} s",
            spec.lift.law.name(),
            fwd.sel.plan.k_mix(),
            back.sel.plan.k_mix(),
            Trajectory::duration(cyc)
        );
        let span = Span {
            what: "the cycle".into(),
            cause: cycle_cause(explain, fwd, back, dwell),
        };
        (sample(ctx, cyc, args, scale, explain, &span)?, title)
    } else {
        let title = format!(
            "rrss: {} gate move, k_mix {k:.2}, {:.4} s",
            spec.lift.law.name(),
            fwd.sel.plan.duration()
        );
        let span = Span {
            what: "the move".into(),
            cause: explain.leg_cause(fwd),
        };
        (
            sample(ctx, &fwd.sel.plan, args, scale, explain, &span)?,
            title,
        )
    };
    let svg = render(&samples, args.units, &title)?;
    write_text(Some(&args.out), "--out", &svg)
}
