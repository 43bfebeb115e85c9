//! `rrss workspace`: the core's workspace maps of the robot on a grid
//! (a horizontal plane or a vertical section), as CSV and as an SVG heat
//! map, with a summary: the reachable share, the rotation range at the
//! centre, the conditioning and the largest inscribed cylinder.

use crate::heatmap::{self, Quantity};
use crate::output::{print_report, Sink};
use crate::setup::Ctx;
use crate::show::num;
use anyhow::{anyhow, Result};
use clap::Args;
use nalgebra::Vector3;
use rrss_core::robot::workspace::{
    self as ws, Axis, Cell, Cylinder, CylinderSampling, CylinderSearch, Grid, Plane, RotationRange,
    RotationSearch,
};
use rrss_core::{Error, Reach};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// A coordinate of the grid: one value (the plane's height or section)
/// or a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    Value(f64),
    Range(f64, f64),
}

/// `V` or `MIN,MAX` (m or rad).
pub fn parse_span(s: &str) -> Result<Span, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let num = |p: &str| {
        p.parse::<f64>()
            .map_err(|_| format!("`{p}` is not a number (expected V or MIN,MAX)"))
    };
    match parts.as_slice() {
        [v] => Ok(Span::Value(num(v)?)),
        [a, b] => Ok(Span::Range(num(a)?, num(b)?)),
        _ => Err(format!("expected V or MIN,MAX, got {} values", parts.len())),
    }
}

/// `MIN,MAX` only.
pub fn parse_range(s: &str) -> Result<(f64, f64), String> {
    match parse_span(s)? {
        Span::Range(a, b) => Ok((a, b)),
        Span::Value(_) => Err("expected MIN,MAX (two values)".into()),
    }
}

/// What the heat map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Color {
    /// Which check each cell fails (reachable, joint limit, ...).
    Status,
    /// Smallest transmission index of the four chains.
    Transmission,
    /// Normalized |det J_x| (parallel-singularity index).
    Parallel,
    /// Condition number of the Jacobian.
    Condition,
    /// Width of the rotation range (needs --rotation).
    Rotation,
}

#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// x of the grid: MIN,MAX (m); default +-l2.
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub x: Option<Span>,
    /// y: V for a vertical section at y = V, or MIN,MAX for a horizontal map (m); default +-l2.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub y: Option<Span>,
    /// z: V for a horizontal map at height V, or MIN,MAX for a vertical section (m); default: the work plane.
    #[arg(long, value_name = "V|MIN,MAX", value_parser = parse_span, allow_hyphen_values = true)]
    pub z: Option<Span>,
    /// Largest spacing of the grid (m).
    #[arg(long, value_name = "M", default_value_t = 0.005)]
    pub step: f64,
    /// Platform angle of every cell, and the reference angle of the rotation ranges (rad).
    #[arg(long, value_name = "RAD", default_value_t = 0.0)]
    pub theta: f64,
    /// Also compute each cell's rotation range about --theta (columns theta_min_rad, theta_max_rad).
    #[arg(long)]
    pub rotation: bool,
    /// Largest step of the rotation search (rad): its resolution.
    #[arg(long, value_name = "RAD", default_value_t = 1f64.to_radians())]
    pub rotation_step: f64,
    /// Half-width of the rotation search about --theta (rad, at most pi).
    #[arg(long, value_name = "RAD", default_value_t = std::f64::consts::PI)]
    pub rotation_limit: f64,
    /// Platform angles every point of the inscribed cylinder must reach: MIN,MAX (rad); default: --theta.
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_range, allow_hyphen_values = true)]
    pub cylinder_theta: Option<(f64, f64)>,
    /// Heights the cylinder is searched between: MIN,MAX (m); default: the work plane -0.1 to +0.1.
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_range, allow_hyphen_values = true)]
    pub cylinder_z: Option<(f64, f64)>,
    /// Least height of the cylinder (m); default: the cylinder of largest volume.
    #[arg(long, value_name = "H")]
    pub cylinder_height: Option<f64>,
    /// Map CSV; `-` is stdout. Default: stdout unless --svg is given.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// SVG heat map.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Quantity of the heat map; default: rotation with --rotation, else status.
    #[arg(long, value_enum)]
    pub color: Option<Color>,
    /// Print the summary as JSON on stdout (the CSV then needs --out FILE or --svg alone).
    #[arg(long)]
    pub json: bool,
}

/// The map's grid from the flags.
fn build_grid(ctx: &Ctx, a: &WorkspaceArgs) -> Result<Grid<f64>> {
    let g = ctx.robot().geometry();
    let work = ctx.robot().limits().work_plane_z;
    let side = (-g.l2, g.l2);
    let depth = (-1.1 * (g.l1 + g.l2), 0.0);
    let range = |s: Option<Span>, default: (f64, f64), flag: &str| -> Result<(f64, f64)> {
        match s {
            None => Ok(default),
            Some(Span::Range(a, b)) => Ok((a, b)),
            Some(Span::Value(_)) => Err(anyhow!(
                "--{flag}: give MIN,MAX here (the maps are horizontal, at one --z, or vertical sections, at one --y)"
            )),
        }
    };
    let vertical = matches!(a.z, Some(Span::Range(..))) || matches!(a.y, Some(Span::Value(_)));
    let (plane, urange, vrange, names) = if vertical {
        let y = match a.y {
            None => 0.0,
            Some(Span::Value(v)) => v,
            Some(Span::Range(..)) => {
                return Err(anyhow!(
                    "--y: a vertical section (--z MIN,MAX) is at one y: give --y V"
                ))
            }
        };
        (
            Plane::Xz { y },
            range(a.x, side, "x")?,
            range(a.z, depth, "z")?,
            ("--x", "--z"),
        )
    } else {
        let z = match a.z {
            None => work,
            Some(Span::Value(v)) => v,
            Some(Span::Range(..)) => unreachable!("a range of z is a vertical section"),
        };
        (
            Plane::Xy { z },
            range(a.x, side, "x")?,
            range(a.y, side, "y")?,
            ("--x", "--y"),
        )
    };
    let step_flag = |e: Error, axis: &str| match e.param() {
        Some(p) if p == "step" => anyhow!("--step {}: {e}", num(a.step)),
        _ => anyhow!("{axis}: {e}"),
    };
    let (_, vname, _) = plane.names();
    let u = Axis::with_step(urange.0, urange.1, a.step, "x").map_err(|e| step_flag(e, names.0))?;
    let v =
        Axis::with_step(vrange.0, vrange.1, a.step, vname).map_err(|e| step_flag(e, names.1))?;
    let grid = Grid {
        plane,
        u,
        v,
        theta: a.theta,
    };
    grid.validate().map_err(|e| match e.param() {
        Some(p) if p == "theta" => anyhow!("--theta: {e}"),
        Some(p) if p == "y" || p == "z" => anyhow!("--{}: {e}", p.name),
        _ => anyhow!("grid: {e} (give a larger --step or smaller ranges)"),
    })?;
    Ok(grid)
}

#[derive(Debug, Serialize)]
struct Extremes {
    min: Option<f64>,
    max: Option<f64>,
}

fn extremes(v: impl Iterator<Item = f64>) -> Extremes {
    let (mut lo, mut hi) = (None::<f64>, None::<f64>);
    for x in v.filter(|x| x.is_finite()) {
        lo = Some(lo.map_or(x, |l| l.min(x)));
        hi = Some(hi.map_or(x, |h| h.max(x)));
    }
    Extremes { min: lo, max: hi }
}

#[derive(Debug, Serialize)]
struct RangeOut {
    theta_min_rad: f64,
    theta_max_rad: f64,
}

#[derive(Debug, Serialize)]
struct CylinderOut {
    radius_m: f64,
    z_bottom_m: f64,
    z_top_m: f64,
    height_m: f64,
    theta_min_rad: f64,
    theta_max_rad: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    command: &'static str,
    robot: String,
    plane: &'static str,
    /// The plane's fixed coordinate (z of a horizontal map, y of a section), m.
    at_m: f64,
    theta_rad: f64,
    u_m: [f64; 2],
    v_m: [f64; 2],
    cells: [usize; 2],
    step_m: [f64; 2],
    /// Cells per status, in the order of the status names.
    status_names: [&'static str; 5],
    status_counts: [usize; 5],
    reachable_share: f64,
    /// Reachable area of the map (cells times cell area), m^2.
    reachable_area_m2: f64,
    /// Over the reachable cells.
    transmission: Extremes,
    parallel: Extremes,
    condition: Extremes,
    /// Rotation range about theta at (0, 0, work plane).
    centre_rotation: Option<RangeOut>,
    /// Rotation range about theta that every sampled point of the
    /// standard move's span reaches: the cylinder of radius 0.15 m (the
    /// 300 mm gate in any direction through the centre) from the work
    /// plane to 0.025 m above it.
    span_rotation: Option<RangeOut>,
    rotation_step_rad: f64,
    cylinder: Option<CylinderOut>,
}

impl Report {
    fn text(&self) -> String {
        let mut s = format!(
            "rrss workspace: {} map at {} = {} m, theta {} rad, robot: {}\n",
            self.plane,
            if self.plane == "xy" { "z" } else { "y" },
            num(self.at_m),
            num(self.theta_rad),
            self.robot
        );
        let (un, vn) = if self.plane == "xy" {
            ("x", "y")
        } else {
            ("x", "z")
        };
        s += &format!(
            "  grid             {un} {}..{} m, {vn} {}..{} m, {} x {} cells ({} x {} m)\n",
            num(self.u_m[0]),
            num(self.u_m[1]),
            num(self.v_m[0]),
            num(self.v_m[1]),
            self.cells[0],
            self.cells[1],
            num(self.step_m[0]),
            num(self.step_m[1])
        );
        s += &format!(
            "  reachable        {:.1} % of the cells, {} m^2\n",
            100.0 * self.reachable_share,
            num(self.reachable_area_m2)
        );
        let counts: Vec<String> = self
            .status_names
            .iter()
            .zip(self.status_counts)
            .map(|(n, c)| format!("{n} {c}"))
            .collect();
        s += &format!("  cells            {}\n", counts.join(", "));
        let ext = |e: &Extremes| match (e.min, e.max) {
            (Some(a), Some(b)) => format!("{}..{}", num(a), num(b)),
            _ => "-".into(),
        };
        s += &format!(
            "  conditioning     transmission {}, parallel {}, condition number {} (reachable cells)\n",
            ext(&self.transmission),
            ext(&self.parallel),
            ext(&self.condition)
        );
        s += &match &self.centre_rotation {
            Some(r) => format!(
                "  rotation at (0, 0, work plane)  {}..{} rad ({:.1}..{:.1} deg; steps of {} rad)\n",
                num(r.theta_min_rad),
                num(r.theta_max_rad),
                r.theta_min_rad.to_degrees(),
                r.theta_max_rad.to_degrees(),
                num(self.rotation_step_rad)
            ),
            None => "  rotation at (0, 0, work plane)  none: not reachable at theta\n".into(),
        };
        s += &match &self.span_rotation {
            Some(r) => format!(
                "  rotation over the standard span (radius 0.15 m, work plane to +0.025 m)  {}..{} rad ({:.1}..{:.1} deg)\n",
                num(r.theta_min_rad),
                num(r.theta_max_rad),
                r.theta_min_rad.to_degrees(),
                r.theta_max_rad.to_degrees()
            ),
            None => "  rotation over the standard span (radius 0.15 m, work plane to +0.025 m)  none: not every point is reachable at theta\n".into(),
        };
        s += &match &self.cylinder {
            Some(c) => format!(
                "  cylinder         radius {} m, z {}..{} m (height {} m), for theta {}..{} rad\n",
                num(c.radius_m),
                num(c.z_bottom_m),
                num(c.z_top_m),
                num(c.height_m),
                num(c.theta_min_rad),
                num(c.theta_max_rad)
            ),
            None => {
                "  cylinder         none: the axis is not reachable at every height of the window\n"
                    .into()
            }
        };
        s
    }
}

/// A float for CSV: shortest round-trip form, empty for NaN.
fn field(x: f64) -> String {
    if x.is_finite() {
        ryu::Buffer::new().format(x).to_string()
    } else {
        String::new()
    }
}

/// The CSV header (units in the names).
fn header(rotation: bool) -> String {
    let mut h = String::from("x_m,y_m,z_m,theta_rad,status,chain,transmission,parallel,condition");
    if rotation {
        h += ",theta_min_rad,theta_max_rad";
    }
    h + "\n"
}

fn write_csv(
    out: Option<&std::path::Path>,
    grid: &Grid<f64>,
    cells: &[Cell<f64>],
    ranges: Option<&[Option<RotationRange<f64>>]>,
) -> Result<()> {
    let mut sink = Sink::open(out, "--out")?;
    sink.write_all(header(ranges.is_some()).as_bytes())?;
    for (k, c) in cells.iter().enumerate() {
        let x = grid.pose(k);
        let mut row = format!(
            "{},{},{},{},{},{},{},{},{}",
            field(x.x),
            field(x.y),
            field(x.z),
            field(x.w),
            c.reach.name(),
            c.reach.chain().unwrap_or(0),
            field(c.transmission),
            field(c.parallel),
            field(c.condition)
        );
        if let Some(r) = ranges {
            let (lo, hi) = r[k].map_or((f64::NAN, f64::NAN), |r| (r.min, r.max));
            row += &format!(",{},{}", field(lo), field(hi));
        }
        row.push('\n');
        sink.write_all(row.as_bytes())?;
    }
    sink.finish()
}

pub fn run(ctx: &Ctx, a: &WorkspaceArgs) -> Result<()> {
    let robot = ctx.robot();
    let grid = build_grid(ctx, a)?;
    let csv_to_stdout =
        a.out.is_none() && a.svg.is_none() || Sink::is_stdout(a.out.as_deref()) && a.out.is_some();
    if a.json && csv_to_stdout {
        return Err(anyhow!(
            "--json prints the summary on stdout, so the map needs --out FILE (or --svg alone)"
        ));
    }
    let color = a.color.unwrap_or(if a.rotation {
        Color::Rotation
    } else {
        Color::Status
    });
    if color == Color::Rotation && !a.rotation {
        return Err(anyhow!("--color rotation: needs --rotation"));
    }
    if let Some(svg) = &a.svg {
        heatmap::check_extension(svg)?;
    }
    let search = RotationSearch {
        limit: a.rotation_limit,
        step: a.rotation_step,
        ..RotationSearch::default()
    };
    search.validate().map_err(|e| match e.param() {
        Some(p) if p == "limit" => anyhow!("--rotation-limit {}: {e}", num(a.rotation_limit)),
        _ => anyhow!("--rotation-step {}: {e}", num(a.rotation_step)),
    })?;
    let mut cells = vec![Cell::default(); grid.len()];
    ws::map(robot, &grid, &mut cells).map_err(|e| anyhow!("map: {e}"))?;
    let ranges = if a.rotation {
        let mut r = vec![None; grid.len()];
        ws::rotation_map(robot, &grid, &search, &mut r)
            .map_err(|e| anyhow!("rotation map: {e}"))?;
        Some(r)
    } else {
        None
    };
    let work = robot.limits().work_plane_z;
    let centre = ws::rotation_range(robot, &Vector3::new(0.0, 0.0, work), a.theta, &search)
        .map_err(|e| anyhow!("--theta: {e}"))?;
    let span = Cylinder {
        radius: 0.15,
        z_bottom: work,
        z_top: work + 0.025,
    };
    let span = ws::cylinder_rotation(
        robot,
        &span,
        &CylinderSampling::default(),
        a.theta,
        &search,
        None,
    )
    .map_err(|e| anyhow!("--theta: {e}"))?;
    let cylinder = cylinder(ctx, a)?;
    let mut report = summarize(ctx, &grid, &cells, centre, &search, cylinder, a);
    report.span_rotation = span.map(|r| RangeOut {
        theta_min_rad: r.min,
        theta_max_rad: r.max,
    });
    if csv_to_stdout || a.out.is_some() {
        write_csv(a.out.as_deref(), &grid, &cells, ranges.as_deref())?;
    }
    if let Some(svg) = &a.svg {
        let picture = heatmap::render(
            &grid,
            &cells,
            ranges.as_deref(),
            match color {
                Color::Status => Quantity::Status,
                Color::Transmission => Quantity::Transmission,
                Color::Parallel => Quantity::Parallel,
                Color::Condition => Quantity::Condition,
                Color::Rotation => Quantity::Rotation,
            },
            cylinder
                .map(|(c, _)| c)
                .filter(|_| matches!(grid.plane, Plane::Xy { .. })),
            &format!(
                "rrss workspace: {} at {} = {} m, theta {} rad ({})",
                report.plane,
                if report.plane == "xy" { "z" } else { "y" },
                num(report.at_m),
                num(a.theta),
                ctx.origin
            ),
        )?;
        crate::output::write_text(Some(svg), "--svg", &picture)?;
    }
    if a.json {
        print_report(&report, true, |_| String::new())
    } else {
        let _ = std::io::stderr().write_all(report.text().as_bytes());
        Ok(())
    }
}

/// The largest inscribed cylinder of the flags, with its angle range.
fn cylinder(ctx: &Ctx, a: &WorkspaceArgs) -> Result<Option<(Cylinder<f64>, RotationRange<f64>)>> {
    let robot = ctx.robot();
    let work = robot.limits().work_plane_z;
    let (tmin, tmax) = a.cylinder_theta.unwrap_or((a.theta, a.theta));
    let theta = RotationRange {
        min: tmin,
        max: tmax,
    };
    let (zlo, zhi) = a.cylinder_z.unwrap_or((work - 0.1, work + 0.1));
    let z = Axis::with_step(zlo, zhi, 0.01, "z").map_err(|e| anyhow!("--cylinder-z: {e}"))?;
    let g = robot.geometry();
    let search = CylinderSearch::new(theta, z, g.l1 + g.l2);
    search
        .validate()
        .map_err(|e| anyhow!("--cylinder-theta: {e}"))?;
    let mut profile = vec![None; z.n];
    let found = ws::largest_cylinder(robot, &search, a.cylinder_height, &mut profile)
        .map_err(|e| anyhow!("--cylinder-height: {e}"))?;
    Ok(found.map(|c| (c, theta)))
}

fn summarize(
    ctx: &Ctx,
    grid: &Grid<f64>,
    cells: &[Cell<f64>],
    centre: Option<RotationRange<f64>>,
    search: &RotationSearch<f64>,
    cylinder: Option<(Cylinder<f64>, RotationRange<f64>)>,
    a: &WorkspaceArgs,
) -> Report {
    let mut counts = [0usize; 5];
    for c in cells {
        counts[c.reach.code() as usize] += 1;
    }
    let ok = || cells.iter().filter(|c| c.reach.is_ok());
    let (plane, at) = match grid.plane {
        Plane::Xy { z } => ("xy", z),
        Plane::Xz { y } => ("xz", y),
    };
    let cell_area = grid.u.step().max(0.0) * grid.v.step().max(0.0);
    Report {
        command: "workspace",
        robot: ctx.origin.clone(),
        plane,
        at_m: at,
        theta_rad: a.theta,
        u_m: [grid.u.min, grid.u.max],
        v_m: [grid.v.min, grid.v.max],
        cells: [grid.u.n, grid.v.n],
        step_m: [grid.u.step(), grid.v.step()],
        status_names: Reach::NAMES,
        status_counts: counts,
        reachable_share: counts[0] as f64 / cells.len().max(1) as f64,
        reachable_area_m2: counts[0] as f64 * cell_area,
        transmission: extremes(ok().map(|c| c.transmission)),
        parallel: extremes(ok().map(|c| c.parallel)),
        condition: extremes(ok().map(|c| c.condition)),
        centre_rotation: centre.map(|r| RangeOut {
            theta_min_rad: r.min,
            theta_max_rad: r.max,
        }),
        span_rotation: None,
        rotation_step_rad: search.step,
        cylinder: cylinder.map(|(c, t)| CylinderOut {
            radius_m: c.radius,
            z_bottom_m: c.z_bottom,
            z_top_m: c.z_top,
            height_m: c.height(),
            theta_min_rad: t.min,
            theta_max_rad: t.max,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_parse() {
        assert_eq!(parse_span("-0.45"), Ok(Span::Value(-0.45)));
        assert_eq!(parse_span("-0.3, 0.3"), Ok(Span::Range(-0.3, 0.3)));
        assert!(parse_span("1,2,3").is_err());
        assert!(parse_span("a").is_err());
        assert!(parse_range("1").is_err());
        assert_eq!(field(f64::NAN), "");
        assert_eq!(field(0.25), "0.25");
    }
}
