//! The cell file (docs/cell-example.toml): its tables as written, the
//! line and column of a key for messages, and the checked [`Setup`] the
//! simulator runs.

use super::items::read_items;
use super::{CellArgs, BUILTIN};
use crate::setup::{pose_str, Ctx};
use crate::show::num;
use anyhow::{anyhow, Result};
use nalgebra::Vector4;
use rrss_config::spans::{key_of_span, line_col, offset_of};
use rrss_core::plan::arrivals::{Arrivals, Spacing};
use rrss_core::plan::belt::{Belt, Item, MoveSpec, PickSpec};
use rrss_core::plan::cell::Cell;
use rrss_core::{ArmLimits, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, LegSpec};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::de::DeTable;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct CellFile {
    #[serde(default)]
    belt: BeltKeys,
    #[serde(default)]
    items: ItemKeys,
    #[serde(default)]
    cell: CellKeys,
    #[serde(default)]
    approach: MoveKeys,
    #[serde(default)]
    retreat: MoveKeys,
    #[serde(default)]
    limits: LimitKeys,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct BeltKeys {
    direction: Option<Vec<f64>>,
    speed: Option<f64>,
    z: Option<f64>,
    window: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ItemKeys {
    rate: Option<f64>,
    count: Option<u32>,
    seed: Option<u64>,
    spacing: Option<String>,
    latch_at: Option<f64>,
    center: Option<f64>,
    width: Option<f64>,
    theta: Option<f64>,
    csv: Option<PathBuf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct CellKeys {
    home: Option<Vec<f64>>,
    places: Option<Vec<Vec<f64>>>,
    grip: Option<f64>,
    release: Option<f64>,
    policy: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct MoveKeys {
    law: Option<String>,
    lambda1: Option<f64>,
    a_max: Option<f64>,
    v_max: Option<f64>,
    rotation_a_max: Option<f64>,
    rotation_v_max: Option<f64>,
    k_mix: Option<f64>,
    lift: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitKeys {
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
    qddd_max: Option<f64>,
    torque_max: Option<f64>,
}

/// A cell file's text with its parse tree, for messages that give the
/// line and column of a key: `cell.toml:12:1: key `belt.speed`: ...`.
struct Located<'t> {
    origin: String,
    text: &'t str,
    doc: DeTable<'t>,
}

impl<'t> Located<'t> {
    /// `origin:line:col: ` of key `table.key` (of the table's header when
    /// the key is not written, nothing when neither is).
    fn at(&self, table: &str, key: &str) -> String {
        match offset_of(&self.doc, table, key) {
            Some(o) => {
                let (l, c) = line_col(self.text, o);
                format!("{}:{l}:{c}", self.origin)
            }
            None => self.origin.clone(),
        }
    }

    /// The two values of key `table.key`, `default` where it is not
    /// written; any other count is an error that says `expected`.
    fn pair(
        &self,
        table: &str,
        key: &str,
        values: Option<&[f64]>,
        default: [f64; 2],
        expected: &str,
    ) -> Result<[f64; 2]> {
        match values {
            None => Ok(default),
            Some(&[a, b]) => Ok([a, b]),
            Some(v) => Err(self.key(
                table,
                key,
                format!("expected {expected}, got {} value(s)", v.len()),
            )),
        }
    }

    /// The one-line error of key `table.key`.
    fn key(&self, table: &str, key: &str, why: impl std::fmt::Display) -> anyhow::Error {
        anyhow!("{}: key `{table}.{key}`: {why}", self.at(table, key))
    }

    /// A core error about table `table`: its parameter names the key
    /// (`names` translates the core's parameter names that differ).
    fn core(&self, table: &str, e: Error, names: &[(&str, &str)]) -> anyhow::Error {
        let param = e.param().map(|p| p.name).unwrap_or("");
        let key = names
            .iter()
            .find(|(p, _)| *p == param)
            .map_or(param, |(_, k)| k);
        if key.is_empty() {
            anyhow!("{}: [{table}]: {e}", self.at(table, ""))
        } else {
            self.key(table, key, e)
        }
    }
}

/// Parses the cell file's text (keys and types; values later).
fn parse<'t>(text: &'t str, origin: &str) -> Result<(CellFile, DeTable<'t>)> {
    let (doc, errors) = DeTable::parse_recoverable(text);
    let doc = doc.into_inner();
    let fail = |e: &toml::de::Error, doc: &DeTable<'_>| {
        let at = e.span().map(|s| s.start);
        let mut where_ = origin.to_string();
        if let Some(at) = at {
            let (l, c) = line_col(text, at);
            where_ = format!("{origin}:{l}:{c}");
            if let Some(key) = key_of_span(doc, at) {
                where_ = format!("{where_}: key `{key}`");
            }
        }
        anyhow!("{where_}: {}", e.message().trim())
    };
    if let Some(e) = errors.first() {
        return Err(fail(e, &doc));
    }
    let file = CellFile::deserialize(toml::de::Deserializer::from(toml::Spanned::new(
        0..text.len(),
        doc.clone(),
    )))
    .map_err(|e| fail(&e, &doc))?;
    Ok((file, doc))
}

/// Where the items come from.
#[derive(Clone, Debug)]
pub(super) enum Source {
    Random(Arrivals<f64>),
    Csv(PathBuf),
}

/// A cell ready for the core: everything checked, with its items.
pub(super) struct Setup {
    pub(super) origin: String,
    pub(super) belt: Belt<f64>,
    pub(super) z: f64,
    pub(super) home: Vector4<f64>,
    pub(super) places: Vec<Vector4<f64>>,
    pub(super) pick: PickSpec<f64>,
    pub(super) release: f64,
    pub(super) limits: ArmLimits<f64>,
    pub(super) source: Source,
    pub(super) items: Vec<Item<f64>>,
    /// `law name, a_max m/s^2, k_mix` of the approach and the retreat.
    pub(super) motion: [String; 2],
}

/// A pose of 2, 3 or 4 values (z defaults to `z`, theta to 0).
fn pose(v: &[f64], z: f64) -> Option<Vector4<f64>> {
    match *v {
        [x, y] => Some(Vector4::new(x, y, z, 0.0)),
        [x, y, zz] => Some(Vector4::new(x, y, zz, 0.0)),
        [x, y, zz, t] => Some(Vector4::new(x, y, zz, t)),
        _ => None,
    }
}

const POSE: &str = "expected [x, y], [x, y, z] or [x, y, z, theta] (m, rad)";

/// The move spec of an `[approach]` or `[retreat]` table.
fn move_spec(
    loc: &Located<'_>,
    table: &str,
    k: &MoveKeys,
    trial: (&Vector4<f64>, &Vector4<f64>),
) -> Result<(MoveSpec<f64>, String)> {
    let name = k.law.as_deref().unwrap_or("345-corrected");
    let mut law = Law::from_name(name).ok_or_else(|| {
        loc.key(
            table,
            "law",
            format!(
                "unknown law `{name}` (known: {})",
                rrss_core::motion::law::LAW_NAMES.join(", ")
            ),
        )
    })?;
    match (&mut law, k.lambda1) {
        (_, None) => {}
        (Law::Corrected345 { lambda1 }, Some(l)) => *lambda1 = l,
        (_, Some(_)) => {
            return Err(loc.key(table, "lambda1", "applies only to law = \"345-corrected\""))
        }
    }
    let a_max = k.a_max.unwrap_or(20.0);
    let leg = LegSpec {
        law,
        a_max,
        v_max: k.v_max,
    };
    let spec = GateSpec {
        lift: leg,
        traverse: leg,
        descent: leg,
        rotation_a_max: k.rotation_a_max.unwrap_or(100.0),
        rotation_v_max: k.rotation_v_max,
    };
    let how = MoveSpec {
        spec,
        k_mix: k.k_mix.unwrap_or(0.8),
        lift: k.lift.unwrap_or(0.025),
    };
    // The core checks the spec on a trial move (to or from the window):
    // its errors name the key.
    let names = [("pick", ""), ("place", "")];
    let gate = GateMove {
        pick: *trial.0,
        place: *trial.1,
        lift: how.lift,
    };
    GateLegs::plan(&gate, &how.spec)
        .and_then(|legs| GatePlan::new(legs, how.k_mix))
        .map_err(|e| loc.core(table, e, &names))?;
    let text = format!("{name}, {} m/s^2, k_mix {}", num(a_max), num(how.k_mix));
    Ok((how, text))
}

impl Setup {
    pub(super) fn load(ctx: &Ctx, args: &CellArgs) -> Result<Setup> {
        let (text, origin, dir) = match &args.file {
            None => (BUILTIN.to_string(), "the built-in cell".to_string(), None),
            Some(p) => (
                std::fs::read_to_string(p)
                    .map_err(|e| anyhow!("{}: cannot read the cell file: {e}", p.display()))?,
                p.display().to_string(),
                p.parent().map(Path::to_path_buf),
            ),
        };
        let (file, doc) = parse(&text, &origin)?;
        let loc = Located {
            origin: origin.clone(),
            text: &text,
            doc,
        };
        let robot = ctx.robot();
        // [belt]
        let b = &file.belt;
        let z = b.z.unwrap_or(robot.limits().work_plane_z);
        if !z.is_finite() {
            return Err(loc.key("belt", "z", "must be finite"));
        }
        let direction = loc.pair(
            "belt",
            "direction",
            b.direction.as_deref(),
            [1.0, 0.0],
            "[x, y]",
        )?;
        let window = loc.pair(
            "belt",
            "window",
            b.window.as_deref(),
            [-0.1, 0.1],
            "[start, end] (m)",
        )?;
        let speed_key = if args.speed.is_some() {
            None
        } else {
            Some("speed")
        };
        let belt = Belt {
            direction,
            speed: args.speed.or(b.speed).unwrap_or(0.3),
            window_start: window[0],
            window_end: window[1],
        };
        belt.validate()
            .map_err(|e| match (e.param().map(|p| p.name), speed_key) {
                (Some("speed"), None) => anyhow!("--speed: {e}"),
                _ => loc.core(
                    "belt",
                    e,
                    &[("window_start", "window"), ("window_end", "window")],
                ),
            })?;
        // [cell]
        let c = &file.cell;
        let home = match c.home.as_deref() {
            None => Vector4::new(0.0, 0.12, z, 0.0),
            Some(v) => pose(v, z).ok_or_else(|| loc.key("cell", "home", POSE))?,
        };
        let places = match &c.places {
            None => vec![
                Vector4::new(0.0, 0.12, z, 0.0),
                Vector4::new(0.05, 0.12, z, 0.0),
            ],
            Some(list) => list
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    pose(v, z).ok_or_else(|| {
                        loc.key("cell", "places", format!("place {}: {POSE}", i + 1))
                    })
                })
                .collect::<Result<_>>()?,
        };
        if places.is_empty() {
            return Err(loc.key("cell", "places", "a cell needs a place pose"));
        }
        let zero = Vector4::zeros();
        let reach = |p: &Vector4<f64>, key: &str, what: String| {
            robot.joint_state(p, &zero, &zero).map(|_| ()).map_err(|e| {
                loc.key(
                    "cell",
                    key,
                    format!("{what}{}: {e} (robot: {})", pose_str(p), ctx.origin),
                )
            })
        };
        reach(&home, "home", String::new())?;
        for (i, p) in places.iter().enumerate() {
            reach(p, "places", format!("place {} ", i + 1))?;
        }
        match c.policy.as_deref() {
            None | Some("fifo") => {}
            Some(p) => {
                return Err(loc.key(
                    "cell",
                    "policy",
                    format!(
                    "unknown policy `{p}` (known: fifo; docs/cli.md describes the alternatives)"
                ),
                ))
            }
        }
        let grip = c.grip.unwrap_or(0.02);
        let release = c.release.unwrap_or(0.02);
        for (v, key) in [(grip, "grip"), (release, "release")] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(loc.key(
                    "cell",
                    key,
                    format!("must be a finite time >= 0 s (got {})", num(v)),
                ));
            }
        }
        // [approach], [retreat]
        // A trial target for the specs' checks: the middle of the window.
        let mid = 0.5 * (belt.window_start + belt.window_end);
        let on_belt = Vector4::new(direction[0] * mid, direction[1] * mid, z, 0.0);
        let (approach, a_text) = move_spec(&loc, "approach", &file.approach, (&home, &on_belt))?;
        let (retreat, r_text) = move_spec(&loc, "retreat", &file.retreat, (&on_belt, &places[0]))?;
        // [limits]
        let l = &file.limits;
        let arm = ctx.cfg.arm_limits;
        let limits = ArmLimits {
            qd_max: l.qd_max.unwrap_or(arm.qd_max),
            qdd_max: l.qdd_max.unwrap_or(arm.qdd_max),
            qddd_max: l.qddd_max.or(arm.qddd_max),
            torque_max: l.torque_max.or(arm.torque_max),
        };
        limits.validate().map_err(|e| loc.core("limits", e, &[]))?;
        // [items]
        let i = &file.items;
        let source = match (&args.items_from, &i.csv) {
            (Some(p), _) => Source::Csv(p.clone()),
            (None, Some(p)) => Source::Csv(match &dir {
                Some(d) if p.is_relative() => d.join(p),
                _ => p.clone(),
            }),
            (None, None) => {
                let spacing = match i.spacing.as_deref() {
                    None => Spacing::Poisson,
                    Some(s) => Spacing::from_name(s).ok_or_else(|| {
                        loc.key(
                            "items",
                            "spacing",
                            format!("unknown spacing `{s}` (known: poisson, regular)"),
                        )
                    })?,
                };
                let count = i.count.unwrap_or(200);
                if count > 10_000_000 {
                    return Err(loc.key(
                        "items",
                        "count",
                        format!("{count} items: at most 10000000"),
                    ));
                }
                let a = Arrivals {
                    rate: i.rate.unwrap_or(100.0),
                    count: count as usize,
                    seed: i.seed.unwrap_or(1),
                    spacing,
                    start: 0.0,
                    latch_at: i.latch_at.unwrap_or(-0.35),
                    center: i.center.unwrap_or(0.0),
                    width: i.width.unwrap_or(0.08),
                    z,
                    theta: i.theta.unwrap_or(0.0),
                };
                a.validate().map_err(|e| loc.core("items", e, &[]))?;
                Source::Random(a)
            }
        };
        let items = match &source {
            Source::Random(a) => a
                .items(&belt)
                .map_err(|e| loc.core("items", e, &[]))?
                .collect(),
            Source::Csv(p) => read_items(p, z, i.theta.unwrap_or(0.0))?,
        };
        if items.is_empty() {
            return Err(match &source {
                Source::Csv(p) => anyhow!("{}: no items in the file", p.display()),
                Source::Random(_) => loc.key("items", "count", "no items offered (count = 0)"),
            });
        }
        Ok(Setup {
            origin,
            belt,
            z,
            home,
            places,
            pick: PickSpec {
                approach,
                retreat,
                grip,
            },
            release,
            limits,
            source,
            items,
            motion: [a_text, r_text],
        })
    }

    pub(super) fn cell(&self, speed: f64) -> Cell<'_, f64> {
        Cell {
            belt: Belt { speed, ..self.belt },
            home: self.home,
            places: &self.places,
            pick: self.pick,
            release: self.release,
            limits: self.limits,
        }
    }

    pub(super) fn source_text(&self) -> String {
        match &self.source {
            Source::Random(a) => format!(
                "{} {} items at {} per minute (seed {}), latched at {} m, {} m wide about {} m",
                a.count,
                a.spacing.name(),
                num(a.rate),
                a.seed,
                num(a.latch_at),
                num(a.width),
                num(a.center)
            ),
            Source::Csv(p) => format!("{} items from {}", self.items.len(), p.display()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::BUILTIN;

    #[test]
    fn the_builtin_cell_parses_and_keys_are_located() {
        let (file, _) = parse(BUILTIN, "builtin").unwrap();
        assert_eq!(file.belt.speed, Some(0.3));
        let e = parse("[belt]\nspeed = 0.3\nsped = 1\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("c.toml:3:1: key `belt.sped`: unknown field"),
            "{e}"
        );
        let e = parse("[belt]\nspeed = \"fast\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.toml:2:9: key `belt.speed`"), "{e}");
    }
}
