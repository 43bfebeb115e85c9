//! From arguments to the core's inputs, and from the core's errors back
//! to the flag, key or chain they are about. The core decides what is
//! valid; this module only translates.

use crate::args::{KmixChoice, KmixRuleArgs, LawArgs, LimitArgs, MoveArgs};
use crate::show::num;
use anyhow::{anyhow, Result};
use nalgebra::Vector4;
use rrss_config::Config;
use rrss_core::error::Limit;
use rrss_core::kmix::{self, Clearance, Constraints, KMix, KMixRule, Selection, SweepRow};
use rrss_core::plan::LegLimit;
use rrss_core::{
    ArmLimits, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, LegId, LegSpec, Setpoints,
};
use std::path::Path;

/// The robot and where it came from.
pub struct Ctx {
    pub cfg: Config,
    /// `robot.toml` or `the built-in robot`.
    pub origin: String,
}

impl Ctx {
    pub fn load(path: Option<&Path>) -> Result<Ctx> {
        match path {
            None => Ok(Ctx {
                cfg: Config::default(),
                origin: "the built-in robot".into(),
            }),
            Some(p) => {
                let cfg = Config::load(p).map_err(|e| anyhow!("--robot: {e}"))?;
                Ok(Ctx {
                    cfg,
                    origin: p.display().to_string(),
                })
            }
        }
    }

    pub fn robot(&self) -> &rrss_core::Robot<f64> {
        &self.cfg.robot
    }
}

/// Formats a pose for messages.
pub fn pose_str(p: &Vector4<f64>) -> String {
    format!("({}, {}, {}, {})", num(p.x), num(p.y), num(p.z), num(p.w))
}

/// What to call each input of a move in messages (flags for `plan`,
/// `move N: from` for `moves`).
#[derive(Clone, Debug)]
pub struct MoveNames {
    pub pick: String,
    pub place: String,
    pub lift: String,
    /// What sets the traverse's length: pick and place together.
    pub traverse: String,
}

impl MoveNames {
    pub fn flags(lift_from_descent: bool) -> Self {
        MoveNames {
            pick: "--from".into(),
            place: "--to".into(),
            lift: if lift_from_descent {
                "--descent".into()
            } else {
                "--lift".into()
            },
            traverse: "--from/--to".into(),
        }
    }
}

/// The lift of a move from the lift and descent the user gave: the core
/// derives the descent as `pick.z + lift - place.z`; a given descent must
/// agree with it, and a descent alone implies the lift. Returns the lift
/// and whether it was derived from the descent; the error text names
/// `descent` and `lift` as `names` says.
pub fn resolve_lift(
    pick: &Vector4<f64>,
    place: &Vector4<f64>,
    lift: Option<f64>,
    descent: Option<f64>,
    default_lift: f64,
    names: (&str, &str),
) -> Result<(f64, bool)> {
    let (lift_name, descent_name) = names;
    match (lift, descent) {
        (Some(lift), None) => Ok((lift, false)),
        (None, None) => Ok((default_lift, false)),
        (None, Some(d)) => Ok((place.z + d - pick.z, true)),
        (Some(lift), Some(d)) => {
            let implied = GateMove {
                pick: *pick,
                place: *place,
                lift,
            }
            .descent();
            if (implied - d).abs() <= 1e-9 {
                Ok((lift, false))
            } else {
                Err(anyhow!(
                    "{descent_name} {} m disagrees with {lift_name} {} m: the descent is from.z + lift - to.z = {} m \
                     (give the lift or the descent, or both consistently)",
                    num(d),
                    num(lift),
                    num(implied)
                ))
            }
        }
    }
}

/// The gate move of `--from/--to/--lift/--descent`; the defaults are the
/// standard 25 x 300 x 25 mm gate at the robot's work plane.
pub fn build_move(ctx: &Ctx, args: &MoveArgs) -> Result<(GateMove<f64>, MoveNames)> {
    let std_move = GateMove::standard(ctx.robot().limits().work_plane_z);
    let pick = args.from.map_or(std_move.pick, Vector4::from);
    let place = args.to.map_or(std_move.place, Vector4::from);
    let (lift, derived) = resolve_lift(
        &pick,
        &place,
        args.lift,
        args.descent,
        std_move.lift,
        ("--lift", "--descent"),
    )?;
    Ok((GateMove { pick, place, lift }, MoveNames::flags(derived)))
}

/// The motion law of `--law` and `--lambda1`.
pub fn build_law(name: &str, lambda1: Option<f64>) -> Result<Law<f64>> {
    let law = Law::from_name(name).ok_or_else(|| {
        anyhow!(
            "--law: unknown law `{name}` (known: {})",
            rrss_core::motion::law::LAW_NAMES.join(", ")
        )
    })?;
    match (law, lambda1) {
        (_, None) => Ok(law),
        (Law::Corrected345 { .. }, Some(lambda1)) => Ok(Law::Corrected345 { lambda1 }),
        (_, Some(_)) => Err(anyhow!(
            "--lambda1 applies only to --law 345-corrected (got --law {name})"
        )),
    }
}

/// The gate spec of the law flags.
pub fn build_spec(args: &LawArgs) -> Result<GateSpec<f64>> {
    let law = build_law(&args.law, args.lambda1)?;
    let leg = |a: Option<f64>| LegSpec {
        law,
        a_max: a.unwrap_or(args.amax),
        v_max: args.vmax,
    };
    Ok(GateSpec {
        lift: leg(args.amax_lift),
        traverse: leg(args.amax_traverse),
        descent: leg(args.amax_descent),
        rotation_a_max: args.rotation_amax,
        rotation_v_max: args.rotation_vmax,
    })
}

/// Where each arm limit came from, for messages.
#[derive(Clone, Debug)]
pub struct LimitNames {
    pub qd: String,
    pub qdd: String,
}

/// The k_mix rule with its constraints, and the arm limits in force
/// (reported in the summary even for the entropy rules).
pub struct RuleSetup {
    pub rule: KMix<f64>,
    pub arms: ArmLimits<f64>,
    pub names: LimitNames,
    pub dk: f64,
}

pub fn build_rule(ctx: &Ctx, choice: KmixChoice, args: &LimitArgs) -> RuleSetup {
    let file = ctx.cfg.arm_limits;
    let arms = ArmLimits {
        qd_max: args.qd_max.unwrap_or(file.qd_max),
        qdd_max: args.qdd_max.unwrap_or(file.qdd_max),
        ..file
    };
    let from_file = |key: &str, v: f64, unit: &str| {
        format!("[arm_limits] {key} = {} {unit} of {}", num(v), ctx.origin)
    };
    let names = LimitNames {
        qd: match args.qd_max {
            Some(v) => format!("--qd-max {} rad/s", num(v)),
            None => from_file("qd_max", arms.qd_max, "rad/s"),
        },
        qdd: match args.qdd_max {
            Some(v) => format!("--qdd-max {} rad/s^2", num(v)),
            None => from_file("qdd_max", arms.qdd_max, "rad/s^2"),
        },
    };
    let clearance = match (args.clearance_z, args.clearance_radius) {
        (Some(z_min), Some(radius)) => Some(Clearance { z_min, radius }),
        _ => None,
    };
    let rule = match choice.rule {
        KMixRule::Constrained => KMix::Constrained(Constraints { arms, clearance }),
        KMixRule::Entropy => KMix::Entropy,
        KMixRule::EntropyLiteral => KMix::EntropyLiteral,
        // `parse_kmix` gives the fixed rule its value; NaN is the core's to refuse.
        KMixRule::Fixed => KMix::Fixed(choice.value.unwrap_or(f64::NAN)),
    };
    RuleSetup {
        rule,
        arms,
        names,
        dk: args.dk,
    }
}

/// Translates core errors into messages that name the flag, key or chain.
#[derive(Clone, Debug)]
pub struct Explain {
    pub mv: MoveNames,
    pub law: Option<LawArgs>,
    pub limits: Option<LimitNames>,
    pub clearance_z: Option<f64>,
}

impl Explain {
    /// The flag (or other name) a core error is about, if known: from
    /// the parameter, the leg and the limit the error carries.
    fn name_of(&self, e: &Error) -> Option<String> {
        if let Some(limit) = e.limit() {
            return match limit {
                Limit::ArmVelocity => self.limits.as_ref().map(|l| l.qd.clone()),
                Limit::ArmAcceleration => self.limits.as_ref().map(|l| l.qdd.clone()),
                Limit::Clearance => self
                    .clearance_z
                    .map(|z| format!("--clearance-z {} m", num(z))),
                Limit::ArmJerk | Limit::MotorTorque | Limit::MotorRms | Limit::ReachWindow => None,
            };
        }
        let param = e.param()?;
        Some(match param.name {
            "pick" => self.mv.pick.clone(),
            "place" => self.mv.place.clone(),
            "lift" => self.mv.lift.clone(),
            // The length of a leg: the lift, or pick and place (the
            // descent follows from the lift).
            "distance" => match param.leg {
                Some(LegId::Lift | LegId::Descent) => self.mv.lift.clone(),
                Some(LegId::Traverse) => self.mv.traverse.clone(),
                None => return None,
            },
            // A leg's own flag when given (`--amax-traverse`), else the
            // one of every leg.
            "a_max" => match (param.leg, &self.law) {
                (Some(leg), Some(law)) if law.amax_of(leg).is_some() => {
                    format!("--amax-{}", leg.name())
                }
                _ => "--amax".into(),
            },
            name => match name {
                "v_max" => "--vmax",
                "rotation_a_max" => "--rotation-amax",
                "rotation_v_max" => "--rotation-vmax",
                "lambda1" => "--lambda1",
                "dt" => "--dt",
                "dwell" => "--dwell",
                "k_mix" => "--kmix",
                "dk" => "--dk",
                "qd_max" => "--qd-max",
                "qdd_max" => "--qdd-max",
                "z_min" => "--clearance-z",
                "radius" => "--clearance-radius",
                // Not a flag (the path's own velocity, a chain's angle):
                // the context says where it failed.
                _ => return None,
            }
            .into(),
        })
    }

    /// `name: message`, or `context: message` when no name is known.
    pub fn err(&self, e: Error, context: &str) -> anyhow::Error {
        match self.name_of(&e) {
            Some(name) => anyhow!("{name}: {e}"),
            None => anyhow!("{context}: {e}"),
        }
    }
}

/// What sets most of a path's duration, for the messages that refuse a
/// period or an output size: a flag with its value (`--amax 1e-300
/// m/s^2`, `--dwell 1e+09 s`) and how it does (`its traverse leg takes
/// 6.3e+148 s at this limit`).
#[derive(Clone, Debug)]
pub struct Cause {
    pub flag: String,
    pub how: String,
}

/// What a setpoint file or plot covers (`the move`, `the cycle`, `the 3
/// moves`) and what makes it as long as it is.
#[derive(Clone, Debug)]
pub struct Span {
    pub what: String,
    pub cause: Cause,
}

impl Explain {
    /// The limit that sets the time of the longest leg of `planned`
    /// (the core's [`LegLimit`] of that leg), as the
    /// flag that gave it.
    pub fn leg_cause(&self, planned: &Planned, spec: &GateSpec<f64>) -> Cause {
        let legs = &planned.legs.legs;
        let (k, leg) = legs.iter().enumerate().fold((0, &legs[0]), |best, (k, l)| {
            if l.duration() > best.1.duration() {
                (k, l)
            } else {
                best
            }
        });
        let id = LegId::ALL[k];
        let amax_flag = match &self.law {
            Some(law) if law.amax_of(id).is_some() => format!("--amax-{}", id.name()),
            _ => "--amax".into(),
        };
        let flag = match leg.binding {
            LegLimit::TranslationAcceleration => {
                format!("{amax_flag} {} m/s^2", num(spec.leg(id).a_max))
            }
            LegLimit::TranslationVelocity => {
                format!("--vmax {} m/s", num(spec.leg(id).v_max.unwrap_or(f64::NAN)))
            }
            LegLimit::RotationAcceleration => {
                format!("--rotation-amax {} rad/s^2", num(spec.rotation_a_max))
            }
            LegLimit::RotationVelocity => format!(
                "--rotation-vmax {} rad/s",
                num(spec.rotation_v_max.unwrap_or(f64::NAN))
            ),
        };
        Cause {
            flag,
            how: format!(
                "its {} leg takes {} s at this limit",
                id.name(),
                num(leg.duration())
            ),
        }
    }
}

/// The cause of a cycle's duration: the dwells when they are most of
/// it, else the longer move's.
pub fn cycle_cause(
    explain: &Explain,
    fwd: &Planned,
    back: &Planned,
    dwell: f64,
    spec: &GateSpec<f64>,
) -> Cause {
    let (tf, tb) = (fwd.sel.plan.duration(), back.sel.plan.duration());
    if 2.0 * dwell >= tf + tb {
        Cause {
            flag: format!("--dwell {} s", num(dwell)),
            how: "the rest at each end".into(),
        }
    } else {
        explain.leg_cause(if tb > tf { back } else { fwd }, spec)
    }
}

/// One planned move: legs and the chosen k_mix with its plan and peaks.
pub struct Planned {
    pub legs: GateLegs<f64>,
    pub sel: Selection<f64>,
}

/// Plans the legs of `mv` and chooses k_mix, checking first that the
/// pick and place poses are reachable so that such errors name them.
pub fn plan_move(
    ctx: &Ctx,
    mv: &GateMove<f64>,
    spec: &GateSpec<f64>,
    rule: &RuleSetup,
    explain: &Explain,
) -> Result<Planned> {
    let robot = ctx.robot();
    let zero = Vector4::zeros();
    for (pose, name) in [(&mv.pick, &explain.mv.pick), (&mv.place, &explain.mv.place)] {
        if pose.iter().all(|v| v.is_finite()) {
            robot
                .joint_state(pose, &zero, &zero)
                .map_err(|e| anyhow!("{name} {}: {e} (robot: {})", pose_str(pose), ctx.origin))?;
        }
    }
    let legs = GateLegs::plan(mv, spec).map_err(|e| explain.err(e, "planning the move"))?;
    let mut rows = Vec::new();
    if matches!(rule.rule, KMix::Entropy | KMix::EntropyLiteral) {
        let n = kmix::grid_len(&legs, rule.dk).map_err(|e| explain.err(e, "k_mix grid"))?;
        rows = vec![SweepRow::default(); n];
    }
    let sel = kmix::select(robot, &legs, &rule.rule, rule.dk, &mut rows).map_err(|e| {
        let context = "choosing k_mix (the path between pick and place)";
        match first_failure(robot, &legs) {
            Some(place) => anyhow!("{context}: {e}; {place}"),
            None => explain.err(e, context),
        }
    })?;
    Ok(Planned { legs, sel })
}

/// Where the unblended gate (k_mix = 1, the grid's last point) first
/// leaves the workspace, from the analytic joint state every 0.1 ms, as
/// a clause for the error message; `None` when it stays inside (the
/// failure was then a limit alone).
fn first_failure(robot: &rrss_core::Robot<f64>, legs: &GateLegs<f64>) -> Option<String> {
    let plan = GatePlan::new(*legs, 1.0).ok()?;
    let f = Setpoints::new(robot, &plan, 1e-4).ok()?.first_failure()?;
    Some(format!(
        "on the unblended gate (k_mix = 1) the path first fails at t = {} s, pose {}: {}",
        num(f.t.min(plan.duration())),
        pose_str(&f.pose),
        f.error
    ))
}

/// A command's move, laws and k_mix rule from its flags, with the move
/// planned (`plan` and `plot`).
pub struct Job {
    pub mv: GateMove<f64>,
    pub spec: GateSpec<f64>,
    pub rule: RuleSetup,
    pub explain: Explain,
    pub fwd: Planned,
}

impl Job {
    pub fn plan(ctx: &Ctx, mv: &MoveArgs, law: &LawArgs, kmix: &KmixRuleArgs) -> Result<Self> {
        let (mv, names) = build_move(ctx, mv)?;
        let spec = build_spec(law)?;
        let rule = build_rule(ctx, kmix.kmix, &kmix.limits);
        let explain = Explain {
            mv: names,
            law: Some(law.clone()),
            limits: Some(rule.names.clone()),
            clearance_z: kmix.limits.clearance_z,
        };
        let fwd = plan_move(ctx, &mv, &spec, &rule, &explain)?;
        Ok(Job {
            mv,
            spec,
            rule,
            explain,
            fwd,
        })
    }

    /// The way back, place to pick, with errors that say so.
    pub fn plan_back(&self, ctx: &Ctx) -> Result<Planned> {
        let mut back = self.explain.clone();
        back.mv.pick = format!(
            "{} (the way back starts at the place pose)",
            self.explain.mv.place
        );
        back.mv.place = format!(
            "{} (the way back ends at the pick pose)",
            self.explain.mv.pick
        );
        plan_move(ctx, &self.mv.reversed(), &self.spec, &self.rule, &back)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda1_only_for_the_corrected_law() {
        assert!(matches!(
            build_law("345-corrected", Some(0.3)).unwrap(),
            Law::Corrected345 { lambda1 } if lambda1 == 0.3
        ));
        assert!(build_law("345", Some(0.3)).is_err());
        assert!(build_law("nope", None).is_err());
    }
}
