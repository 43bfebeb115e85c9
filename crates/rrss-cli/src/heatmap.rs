//! The SVG heat map of `rrss workspace`: one coloured rectangle per run
//! of equally coloured cells of a map row, axes in m, a key (statuses)
//! or a colour bar (continuous quantities, in 16 bands), and the
//! inscribed cylinder's circle on a horizontal map.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use rrss_core::robot::workspace::{Cell, Cylinder, Grid, Plane, RotationRange};
use rrss_core::Reach;
use std::path::Path;

/// What the colours show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Status,
    Transmission,
    Parallel,
    Condition,
    Rotation,
}

/// Colours of the statuses, in the order of [`Reach::NAMES`].
const STATUS_COLORS: [RGBColor; 5] = [
    RGBColor(0x3b, 0x9e, 0x5a),
    RGBColor(0xe6, 0xe6, 0xe6),
    RGBColor(0xf2, 0xa1, 0x3a),
    RGBColor(0x7f, 0x8c, 0xa8),
    RGBColor(0xd6, 0x27, 0x28),
];
/// Cells without a value (not reachable, or no range).
const EMPTY: RGBColor = RGBColor(0xe6, 0xe6, 0xe6);
/// Bands of a continuous colour scale.
const BANDS: usize = 16;

/// Viridis at a few stops, interpolated linearly: `t` in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (0x44, 0x01, 0x54),
        (0x41, 0x44, 0x87),
        (0x2a, 0x78, 0x8e),
        (0x22, 0xa8, 0x84),
        (0x7a, 0xd1, 0x51),
        (0xfd, 0xe7, 0x25),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The value a continuous map shows at cell `k` (NaN: none); the
/// rotation is the half-range about the grid's angle `theta0`.
fn value(q: Quantity, c: &Cell<f64>, range: Option<&RotationRange<f64>>, theta0: f64) -> f64 {
    if !c.reach.is_ok() {
        return f64::NAN;
    }
    match q {
        Quantity::Status => f64::NAN,
        Quantity::Transmission => c.transmission,
        Quantity::Parallel => c.parallel,
        Quantity::Condition => c.condition,
        Quantity::Rotation => range.map_or(f64::NAN, |r| r.half_width_about(theta0).to_degrees()),
    }
}

/// Four significant digits.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return crate::show::num(x);
    }
    let digits = 3 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    crate::show::num((x * scale).round() / scale)
}

/// The name and unit of a quantity, for the colour bar.
fn label(q: Quantity) -> &'static str {
    match q {
        Quantity::Status => "status",
        Quantity::Transmission => "smallest transmission index",
        Quantity::Parallel => "parallel index (normalized |det Jx|)",
        Quantity::Condition => "condition number of J",
        Quantity::Rotation => "rotation +-h about theta (h, deg)",
    }
}

/// Refuses an output file name with another extension than `.svg`.
pub fn check_extension(out: &Path) -> Result<()> {
    match out.extension() {
        Some(ext) if !ext.eq_ignore_ascii_case("svg") => Err(anyhow!(
            "--svg {}: the heat map is SVG; name the file *.svg",
            out.display()
        )),
        _ => Ok(()),
    }
}

fn e<E: std::fmt::Display>(err: E) -> anyhow::Error {
    anyhow!("drawing the heat map: {err}")
}

/// The heat map as SVG text.
pub fn render(
    grid: &Grid<f64>,
    cells: &[Cell<f64>],
    ranges: Option<&[Option<RotationRange<f64>>]>,
    q: Quantity,
    cylinder: Option<Cylinder<f64>>,
    title: &str,
) -> Result<String> {
    let (nu, nv) = (grid.u.n, grid.v.n);
    let (du, dv) = (
        if nu > 1 { grid.u.step() } else { 0.01 },
        if nv > 1 { grid.v.step() } else { 0.01 },
    );
    let values: Vec<f64> = (0..cells.len())
        .map(|k| value(q, &cells[k], ranges.and_then(|r| r[k].as_ref()), grid.theta))
        .collect();
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let band = |v: f64| -> Option<usize> {
        v.is_finite()
            .then(|| (((v - lo) / span * BANDS as f64) as usize).min(BANDS - 1))
    };
    let band_color = |b: usize| viridis((b as f64 + 0.5) / BANDS as f64);
    let color_of = |k: usize| -> RGBColor {
        match q {
            Quantity::Status => STATUS_COLORS[cells[k].reach.code() as usize],
            _ => band(values[k]).map_or(EMPTY, band_color),
        }
    };
    let (uname, vname) = match grid.plane {
        Plane::Xy { .. } => ("x (m)", "y (m)"),
        Plane::Xz { .. } => ("x (m)", "z (m)"),
    };
    let urange = (grid.u.min - du / 2.0)..(grid.u.max + du / 2.0);
    let vrange = (grid.v.min - dv / 2.0)..(grid.v.max + dv / 2.0);
    let aspect = (vrange.end - vrange.start) / (urange.end - urange.start);
    let width = 760u32;
    let height = ((640.0 * aspect).clamp(200.0, 1200.0) as u32) + 110;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width + 240, height)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, ("sans-serif", 18)).map_err(e)?;
        let (map_area, side) = root.split_horizontally(width);
        let mut chart = ChartBuilder::on(&map_area)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(urange, vrange)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(uname)
            .y_desc(vname)
            .draw()
            .map_err(e)?;
        // Runs of one colour along each row.
        let mut rects = Vec::new();
        for j in 0..nv {
            let mut i = 0;
            while i < nu {
                let colour = color_of(grid.index(i, j));
                let mut end = i + 1;
                while end < nu && color_of(grid.index(end, j)) == colour {
                    end += 1;
                }
                let (u0, u1) = (grid.u.value(i) - du / 2.0, grid.u.value(end - 1) + du / 2.0);
                let v = grid.v.value(j);
                rects.push(Rectangle::new(
                    [(u0, v - dv / 2.0), (u1, v + dv / 2.0)],
                    colour.filled(),
                ));
                i = end;
            }
        }
        chart.draw_series(rects).map_err(e)?;
        if let Some(c) = cylinder {
            let pts: Vec<(f64, f64)> = (0..=180)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 180.0;
                    (c.radius * a.cos(), c.radius * a.sin())
                })
                .collect();
            chart
                .draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))
                .map_err(e)?;
        }
        // The key, or the colour bar.
        let font = ("sans-serif", 15).into_font();
        match q {
            Quantity::Status => {
                for (k, name) in Reach::NAMES.iter().enumerate() {
                    let y = 60 + 28 * k as i32;
                    side.draw(&Rectangle::new(
                        [(10, y), (30, y + 18)],
                        STATUS_COLORS[k].filled(),
                    ))
                    .map_err(e)?;
                    side.draw(&Text::new(name.to_string(), (38, y + 2), font.clone()))
                        .map_err(e)?;
                }
                if cylinder.is_some() {
                    let y = 60 + 28 * 5;
                    side.draw(&PathElement::new(
                        vec![(10, y + 9), (30, y + 9)],
                        BLACK.stroke_width(2),
                    ))
                    .map_err(e)?;
                    side.draw(&Text::new("cylinder", (38, y + 2), font.clone()))
                        .map_err(e)?;
                }
            }
            _ => {
                side.draw(&Text::new(label(q), (10, 40), font.clone()))
                    .map_err(e)?;
                if lo.is_finite() {
                    for b in 0..BANDS {
                        let y = 70 + 24 * (BANDS - 1 - b) as i32;
                        side.draw(&Rectangle::new(
                            [(10, y), (34, y + 24)],
                            band_color(b).filled(),
                        ))
                        .map_err(e)?;
                        let at = lo + span * b as f64 / BANDS as f64;
                        side.draw(&Text::new(
                            format!(">= {}", short(at)),
                            (42, y + 5),
                            font.clone(),
                        ))
                        .map_err(e)?;
                    }
                }
                let y = 80 + 24 * BANDS as i32;
                side.draw(&Rectangle::new([(10, y), (34, y + 18)], EMPTY.filled()))
                    .map_err(e)?;
                side.draw(&Text::new("not reachable", (42, y + 2), font.clone()))
                    .map_err(e)?;
                if cylinder.is_some() {
                    let y = y + 28;
                    side.draw(&PathElement::new(
                        vec![(10, y + 9), (34, y + 9)],
                        BLACK.stroke_width(2),
                    ))
                    .map_err(e)?;
                    side.draw(&Text::new("cylinder", (42, y + 2), font.clone()))
                        .map_err(e)?;
                }
            }
        }
        root.present().map_err(e)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::viridis;

    #[test]
    fn the_scale_runs_from_purple_to_yellow() {
        assert_eq!(viridis(0.0), super::RGBColor(0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), super::RGBColor(0xfd, 0xe7, 0x25));
        assert_eq!(viridis(2.0), viridis(1.0));
    }
}
