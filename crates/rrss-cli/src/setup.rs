//! From arguments to the core's inputs, and from the core's errors back
//! to the flag, key or chain they are about. The core decides what is
//! valid; this module only translates.

use crate::args::{DynamicLimitArgs, KmixChoice, KmixRuleArgs, LawArgs, LimitArgs, MoveArgs};
use crate::show::num;
use anyhow::{anyhow, Result};
use nalgebra::Vector4;
use rrss_config::Config;
use rrss_core::error::Limit;
use rrss_core::kmix::{self, Clearance, Constraints, KMix, KMixRule, Selection, SweepRow};
use rrss_core::plan::time_optimal::{Node, DEFAULT_NODES};
use rrss_core::plan::{LegLimit, MotorDuty};
use rrss_core::{
    arm_peaks, fastest_move, time_optimal, Accelerations, ArmLimits, Cycle, Error, GateLegs,
    GateMove, GatePlan, GateSpec, Law, LegId, LegSpec, Setpoints, TimeOptimal,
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

/// Where each limit came from, for messages: the flag or robot-file key
/// with its value (`--qdd-max 150 rad/s^2`, `[arm_limits] qd_max = 15
/// rad/s of robot.toml`), or the flag alone for a limit not set.
#[derive(Clone, Debug)]
pub struct LimitNames {
    pub qd: String,
    pub qdd: String,
    pub qddd: String,
    pub torque: String,
    pub rms: String,
}

impl LimitNames {
    /// The name of `limit`'s source, if it is one of these.
    pub fn of(&self, limit: Limit) -> Option<&str> {
        Some(match limit {
            Limit::ArmVelocity => &self.qd,
            Limit::ArmAcceleration => &self.qdd,
            Limit::ArmJerk => &self.qddd,
            Limit::MotorTorque => &self.torque,
            Limit::MotorRms => &self.rms,
            Limit::Clearance | Limit::ReachWindow => return None,
        })
    }
}

/// How a move is planned: by a k_mix rule of the core, or by a search of
/// the fastest move within the limits ([`rrss_core::fastest_move`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    KMix(KMix<f64>),
    Fastest(Accelerations),
}

/// The rule with its limits: the arm and motor limits in force (used by
/// the constrained rule and the fastest modes, reported for every rule),
/// the clearance, the RMS torque limit of a cycle, and the grid step.
pub struct RuleSetup {
    pub rule: Rule,
    pub arms: ArmLimits<f64>,
    pub clearance: Option<Clearance<f64>>,
    pub torque_rms_max: Option<f64>,
    pub names: LimitNames,
    pub dk: f64,
}

/// The rule of `choice` with the limits of the flags, else of the robot
/// file. The limits are checked by the core (`Constraints::validate`)
/// whatever the rule, so that a bad one names its flag.
pub fn build_rule(
    ctx: &Ctx,
    choice: KmixChoice,
    args: &LimitArgs,
    dynamic: &DynamicLimitArgs,
    torque_rms_max: Option<f64>,
) -> Result<RuleSetup> {
    let file = ctx.cfg.arm_limits;
    let arms = ArmLimits {
        qd_max: args.qd_max.unwrap_or(file.qd_max),
        qdd_max: args.qdd_max.unwrap_or(file.qdd_max),
        qddd_max: dynamic.jerk_max.or(file.qddd_max),
        torque_max: dynamic.torque_max.or(file.torque_max),
    };
    let name =
        |flag: &str, given: Option<f64>, key: &str, v: Option<f64>, unit: &str| match (given, v) {
            (Some(g), _) => format!("{flag} {} {unit}", num(g)),
            (None, Some(v)) => format!("[arm_limits] {key} = {} {unit} of {}", num(v), ctx.origin),
            (None, None) => flag.to_string(),
        };
    let names = LimitNames {
        qd: name(
            "--qd-max",
            args.qd_max,
            "qd_max",
            Some(arms.qd_max),
            "rad/s",
        ),
        qdd: name(
            "--qdd-max",
            args.qdd_max,
            "qdd_max",
            Some(arms.qdd_max),
            "rad/s^2",
        ),
        qddd: name(
            "--jerk-max",
            dynamic.jerk_max,
            "qddd_max",
            arms.qddd_max,
            "rad/s^3",
        ),
        torque: name(
            "--torque-max",
            dynamic.torque_max,
            "torque_max",
            arms.torque_max,
            "N m",
        ),
        rms: match torque_rms_max {
            Some(v) => format!("--torque-rms-max {} N m", num(v)),
            None => "--torque-rms-max".into(),
        },
    };
    let clearance = match (args.clearance_z, args.clearance_radius) {
        (Some(z_min), Some(radius)) => Some(Clearance { z_min, radius }),
        _ => None,
    };
    let explain = Explain {
        mv: MoveNames::flags(false),
        law: None,
        limits: Some(names.clone()),
        clearance_z: args.clearance_z,
    };
    Constraints { arms, clearance }
        .validate()
        .map_err(|e| explain.err(e, "limits"))?;
    if let Some(r) = torque_rms_max {
        // The core checks it in `Cycle::fastest`; the rules that only
        // report it are checked here, in the core's words.
        if !(r.is_finite() && r > 0.0) {
            let param = rrss_core::Param::new("torque_rms_max");
            let e = if r.is_finite() {
                Error::NotPositive { param }
            } else {
                Error::NonFinite { param }
            };
            return Err(explain.err(e, "limits"));
        }
    }
    let rule = match choice {
        KmixChoice::Fastest(a) => Rule::Fastest(a),
        KmixChoice::Rule { rule, value } => Rule::KMix(match rule {
            KMixRule::Constrained => KMix::Constrained(Constraints { arms, clearance }),
            KMixRule::Entropy => KMix::Entropy,
            KMixRule::EntropyLiteral => KMix::EntropyLiteral,
            // `parse_kmix` gives the fixed rule its value; NaN is the core's to refuse.
            KMixRule::Fixed => KMix::Fixed(value.unwrap_or(f64::NAN)),
        }),
    };
    Ok(RuleSetup {
        rule,
        arms,
        clearance,
        torque_rms_max,
        names,
        dk: args.dk,
    })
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
                Limit::Clearance => self
                    .clearance_z
                    .map(|z| format!("--clearance-z {} m", num(z))),
                _ => self
                    .limits
                    .as_ref()
                    .and_then(|l| l.of(limit))
                    .map(str::to_string),
            };
        }
        let param = e.param()?;
        // The motor limits by their source (a flag or the robot file).
        let of_limit = |limit: Limit, flag: &str| {
            self.limits
                .as_ref()
                .and_then(|l| l.of(limit))
                .unwrap_or(flag)
                .to_string()
        };
        Some(match param.name {
            "qddd_max" => of_limit(Limit::ArmJerk, "--jerk-max"),
            "torque_max" => of_limit(Limit::MotorTorque, "--torque-max"),
            "torque_rms_max" => of_limit(Limit::MotorRms, "--torque-rms-max"),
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

    /// `name: message`, or `context: message` when no name is known; the
    /// core's error stays readable behind it ([`Explained`]).
    pub fn err(&self, e: Error, context: &str) -> anyhow::Error {
        self.err_then(e, context, "")
    }

    /// [`Explain::err`] with `after` appended to the core's message.
    pub fn err_then(&self, e: Error, context: &str, after: &str) -> anyhow::Error {
        let text = match self.name_of(&e) {
            Some(name) => format!("{name}: {e}{after}"),
            None => format!("{context}: {e}{after}"),
        };
        anyhow::Error::new(Explained { text, core: e })
    }
}

/// A core error in the CLI's words: it prints as `text` alone; `core` is
/// for callers that act on what failed (`rrss compare` reports a limit
/// that no plan keeps as a result, not as an error).
#[derive(Debug)]
pub struct Explained {
    pub text: String,
    pub core: Error,
}

impl std::fmt::Display for Explained {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for Explained {}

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
    pub fn leg_cause(&self, planned: &Planned) -> Cause {
        let spec = &planned.spec;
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
        // A search sets the accelerations itself, from the flag's shape.
        let found = if planned.search.is_some() {
            " as found by the search"
        } else {
            ""
        };
        Cause {
            flag,
            how: format!(
                "its {} leg takes {} s at this limit{found}",
                id.name(),
                num(leg.duration())
            ),
        }
    }
}

/// The cause of a cycle's duration: the dwells when they are most of
/// it, else the longer move's.
pub fn cycle_cause(explain: &Explain, fwd: &Planned, back: &Planned, dwell: f64) -> Cause {
    let (tf, tb) = (fwd.sel.plan.duration(), back.sel.plan.duration());
    if 2.0 * dwell >= tf + tb {
        Cause {
            flag: format!("--dwell {} s", num(dwell)),
            how: "the rest at each end".into(),
        }
    } else {
        explain.leg_cause(if tb > tf { back } else { fwd })
    }
}

/// What a search for the fastest move found besides the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    pub accelerations: Accelerations,
    /// Factor on the traverse (and rotation) acceleration of the flags.
    pub scale: f64,
    /// The limit that binds.
    pub binding: Limit,
    /// Evaluations of `rrss_core::fastest` the search made.
    pub evaluations: usize,
}

/// One planned move: legs and the chosen k_mix with its plan and peaks
/// (all of them: velocity, acceleration, jerk and motor torque), the spec
/// it was planned with (the flags', or the one a search found) and what
/// the search found.
#[derive(Clone, Copy, Debug)]
pub struct Planned {
    pub legs: GateLegs<f64>,
    pub sel: Selection<f64>,
    pub spec: GateSpec<f64>,
    pub search: Option<Search>,
}

impl Planned {
    /// `plan` with all its peaks ([`arm_peaks`]).
    fn of_plan(
        ctx: &Ctx,
        plan: GatePlan<f64>,
        spec: GateSpec<f64>,
        search: Option<Search>,
        explain: &Explain,
    ) -> Result<Planned> {
        let peaks = arm_peaks(ctx.robot(), &plan).map_err(|e| explain.err(e, "arm peaks"))?;
        Ok(Planned {
            legs: *plan.legs(),
            sel: Selection { plan, peaks },
            spec,
            search,
        })
    }
}

/// Plans the legs of `mv` and chooses k_mix (or searches the fastest
/// move), checking first that the pick and place poses are reachable so
/// that such errors name them.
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
    // A limit the constrained rule cannot keep is broken at every grid
    // point: say so.
    let grid = |e: &Error, kmix: &KMix<f64>| match (e, kmix) {
        (Error::Infeasible { .. }, KMix::Constrained(_)) => " for every k_mix of the grid, up to 1",
        _ => "",
    };
    let failed = |e: Error, context: &str, after: &str| match first_failure(robot, &legs) {
        Some(place) => anyhow!("{context}: {e}{after}; {place}"),
        None => explain.err_then(e, context, after),
    };
    let kmix = match rule.rule {
        Rule::KMix(k) => k,
        Rule::Fastest(a) => {
            let found = fastest_move(robot, mv, spec, &rule.arms, rule.clearance.as_ref(), a)
                .map_err(|e| failed(e, "searching the fastest move", ""))?;
            let f = found.fastest;
            let search = Search {
                accelerations: a,
                scale: f.scale,
                binding: f.binding,
                evaluations: found.evaluations,
            };
            return Ok(Planned {
                legs: *f.plan.legs(),
                sel: Selection {
                    plan: f.plan,
                    peaks: f.peaks,
                },
                spec: f.spec,
                search: Some(search),
            });
        }
    };
    let mut rows = Vec::new();
    if matches!(kmix, KMix::Entropy | KMix::EntropyLiteral) {
        let n = kmix::grid_len(&legs, rule.dk).map_err(|e| explain.err(e, "k_mix grid"))?;
        rows = vec![SweepRow::default(); n];
    }
    let sel = kmix::select(robot, &legs, &kmix, rule.dk, &mut rows).map_err(|e| {
        let after = grid(&e, &kmix);
        failed(e, "choosing k_mix (the path between pick and place)", after)
    })?;
    if sel.peaks.qddd.is_none() || sel.peaks.torque.is_none() {
        // The constrained rule follows only the peaks it has limits for.
        return Planned::of_plan(ctx, sel.plan, *spec, None, explain);
    }
    Ok(Planned {
        legs,
        sel,
        spec: *spec,
        search: None,
    })
}

/// What the summary reports of a planned move besides its peaks: the
/// motors' duty, the time-optimal bound of its path and its height in
/// the clearance's guarded region.
pub struct Analysis {
    pub duty: MotorDuty<f64>,
    /// Time-optimal duration of the plan's path under the same limits (s).
    pub bound: f64,
    /// Lowest z in the guarded region of `--clearance-z` (m), when there
    /// is one ([`kmix::clearance_z`]).
    pub lowest_z: Option<f64>,
}

/// The time-optimal traversal of `plan`'s path under `rule`'s limits,
/// on `nodes` ([`DEFAULT_NODES`] of them), with errors that name the
/// limit's flag.
pub fn bound_of<'a>(
    ctx: &Ctx,
    plan: &'a GatePlan<f64>,
    rule: &RuleSetup,
    explain: &Explain,
    nodes: &'a mut Vec<Node<f64>>,
) -> Result<TimeOptimal<'a, f64>> {
    nodes.clear();
    nodes.resize(DEFAULT_NODES, Node::default());
    time_optimal(ctx.robot(), plan, &rule.arms, nodes).map_err(|e| match e.limit() {
        Some(Limit::MotorTorque) => anyhow!(
            "{}: the time-optimal bound: no timing of the path keeps the motor torque limit \
             (holding the robot against gravity alone exceeds it somewhere on the path)",
            rule.names.torque
        ),
        Some(limit) => anyhow!(
            "{}: the time-optimal bound: no timing of the path was found within the {limit} \
             (the path's scales may be beyond the bound's numerics)",
            rule.names.of(limit).unwrap_or("the limits")
        ),
        None => explain.err(e, "the time-optimal bound"),
    })
}

impl Analysis {
    /// The duty, bound and clearance height of `p`.
    pub fn of(ctx: &Ctx, p: &Planned, rule: &RuleSetup, explain: &Explain) -> Result<Analysis> {
        let plan = &p.sel.plan;
        let duty = MotorDuty::of_plan(ctx.robot(), plan)
            .map_err(|e| explain.err(e, "the motors' duty"))?;
        let mut nodes = Vec::new();
        let bound = bound_of(ctx, plan, rule, explain, &mut nodes)?.duration();
        let lowest_z = rule
            .clearance
            .as_ref()
            .and_then(|cl| kmix::clearance_z(plan, cl));
        Ok(Analysis {
            duty,
            bound,
            lowest_z,
        })
    }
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

/// A cycle: the move, the way back, and the cycle of the two.
pub struct CyclePlan {
    pub fwd: Planned,
    pub back: Planned,
    pub cycle: Cycle<f64>,
}

impl Job {
    pub fn plan(ctx: &Ctx, mv: &MoveArgs, law: &LawArgs, kmix: &KmixRuleArgs) -> Result<Self> {
        let (mv, names) = build_move(ctx, mv)?;
        let spec = build_spec(law)?;
        let rule = build_rule(
            ctx,
            kmix.kmix,
            &kmix.limits,
            &kmix.dynamic,
            kmix.torque_rms_max,
        )?;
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
        plan_move(
            ctx,
            &self.mv.reversed(),
            &self.spec,
            &self.rule,
            &self.back_explain(),
        )
    }

    fn back_explain(&self) -> Explain {
        let mut back = self.explain.clone();
        back.mv.pick = format!(
            "{} (the way back starts at the place pose)",
            self.explain.mv.place
        );
        back.mv.place = format!(
            "{} (the way back ends at the pick pose)",
            self.explain.mv.pick
        );
        back
    }

    /// The whole cycle with `dwell` (s) at each end. A k_mix rule plans
    /// the way back as the move; a search runs both ways with the k_mix
    /// and the accelerations' shape it found for the move, scaled by the
    /// largest factor that both ways and, with `--torque-rms-max`, the
    /// RMS torque over the cycle allow ([`Cycle::fastest`]).
    pub fn cycle(&self, ctx: &Ctx, dwell: f64) -> Result<CyclePlan> {
        let explain = &self.explain;
        let Some(search) = self.fwd.search else {
            let back = self.plan_back(ctx)?;
            let cycle = Cycle::try_new(self.fwd.sel.plan, back.sel.plan, dwell)
                .map_err(|e| explain.err(e, "cycle"))?;
            return Ok(CyclePlan {
                fwd: self.fwd,
                back,
                cycle,
            });
        };
        let shape = self.fwd.spec;
        let k = self.fwd.sel.plan.k_mix();
        let found = Cycle::fastest(
            ctx.robot(),
            &self.mv,
            &shape,
            k,
            dwell,
            &self.rule.arms,
            self.rule.torque_rms_max,
        )
        .map_err(|e| explain.err(e, "the fastest cycle"))?;
        let spec = shape.scaled(found.scale);
        let search = Search {
            scale: search.scale * found.scale,
            binding: found.binding,
            ..search
        };
        let cycle = found.cycle;
        let fwd = Planned::of_plan(ctx, cycle.forward, spec, Some(search), explain)?;
        let back = Planned::of_plan(ctx, cycle.back, spec, Some(search), &self.back_explain())?;
        Ok(CyclePlan { fwd, back, cycle })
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
