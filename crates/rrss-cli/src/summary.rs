//! The run summary: printed to stderr, or as JSON on stdout.
//!
//! Every number is the core's: the peaks of `arm_peaks` (or of the rule
//! or search that chose the plan), the motors' duty of `MotorDuty`, the
//! bound of `time_optimal`, the limits exceeded of `ArmLimits::exceeded`
//! and the clearance height of `kmix::clearance_z`. This module only
//! gathers them over the moves of a file and writes them out.

use crate::args::fastest_name;
use crate::setup::{Analysis, LimitNames, Planned, RuleSetup};
use crate::show::num;
use rrss_core::plan::time_optimal::DEFAULT_NODES;
use rrss_core::plan::{MotorDuty, Peak};
use rrss_core::{ArmPeaks, GateSpec, Limit, Motor};
use serde::Serialize;

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Peaks {
    pub qd_rad_s: f64,
    pub qd_chain: u8,
    pub qd_time_s: f64,
    pub qdd_rad_s2: f64,
    pub qdd_chain: u8,
    pub qdd_time_s: f64,
    /// Peak arm angular jerk (rad/s^3), chain and time.
    pub qddd_rad_s3: Option<f64>,
    pub qddd_chain: Option<u8>,
    pub qddd_time_s: Option<f64>,
    /// Peak motor-shaft torque over the four motors (N m), its motor
    /// (the chain's) and time.
    #[serde(rename = "torque_Nm")]
    pub torque_nm: Option<f64>,
    pub torque_chain: Option<u8>,
    pub torque_time_s: Option<f64>,
}

impl Peaks {
    /// Peaks of a move that starts at `t0` in the written file.
    pub fn from_core(p: &ArmPeaks<f64>, t0: f64) -> Self {
        let part = |p: Option<Peak<f64>>| p.map(|p| (p.value, p.chain, t0 + p.time));
        let (jerk, torque) = (part(p.qddd), part(p.torque));
        Peaks {
            qd_rad_s: p.qd,
            qd_chain: p.qd_chain,
            qd_time_s: t0 + p.qd_time,
            qdd_rad_s2: p.qdd,
            qdd_chain: p.qdd_chain,
            qdd_time_s: t0 + p.qdd_time,
            qddd_rad_s3: jerk.map(|j| j.0),
            qddd_chain: jerk.map(|j| j.1),
            qddd_time_s: jerk.map(|j| j.2),
            torque_nm: torque.map(|t| t.0),
            torque_chain: torque.map(|t| t.1),
            torque_time_s: torque.map(|t| t.2),
        }
    }

    /// The larger peak of each kind.
    pub fn max(self, o: Peaks) -> Peaks {
        let mut m = self;
        if o.qd_rad_s > m.qd_rad_s {
            (m.qd_rad_s, m.qd_chain, m.qd_time_s) = (o.qd_rad_s, o.qd_chain, o.qd_time_s);
        }
        if o.qdd_rad_s2 > m.qdd_rad_s2 {
            (m.qdd_rad_s2, m.qdd_chain, m.qdd_time_s) = (o.qdd_rad_s2, o.qdd_chain, o.qdd_time_s);
        }
        let beats = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => a > b,
            (Some(_), None) => true,
            _ => false,
        };
        if beats(o.qddd_rad_s3, m.qddd_rad_s3) {
            (m.qddd_rad_s3, m.qddd_chain, m.qddd_time_s) =
                (o.qddd_rad_s3, o.qddd_chain, o.qddd_time_s);
        }
        if beats(o.torque_nm, m.torque_nm) {
            (m.torque_nm, m.torque_chain, m.torque_time_s) =
                (o.torque_nm, o.torque_chain, o.torque_time_s);
        }
        m
    }
}

/// The limits in their report order, which is `ArmLimits::exceeded`'s
/// with the RMS torque and the clearance after.
const LIMIT_ORDER: [Limit; 6] = [
    Limit::ArmVelocity,
    Limit::ArmAcceleration,
    Limit::ArmJerk,
    Limit::MotorTorque,
    Limit::MotorRms,
    Limit::Clearance,
];

/// The obstacle of `--clearance-z` and `--clearance-radius` and how the
/// path keeps it.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ClearanceSummary {
    pub z_min_m: f64,
    pub radius_m: f64,
    /// Lowest z of the path in the guarded region (the lowest over the
    /// moves); `null` when no move has one (its traverse is not longer
    /// than twice the radius).
    pub lowest_z_m: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct Limits {
    pub qd_max_rad_s: f64,
    pub qdd_max_rad_s2: f64,
    pub qddd_max_rad_s3: Option<f64>,
    #[serde(rename = "torque_max_Nm")]
    pub torque_max_nm: Option<f64>,
    #[serde(rename = "torque_rms_max_Nm")]
    pub torque_rms_max_nm: Option<f64>,
    pub clearance: Option<ClearanceSummary>,
    /// The limits the plan exceeds, by the parameter that sets each:
    /// `qd_max`, `qdd_max`, `qddd_max`, `torque_max`, `torque_rms_max`,
    /// `z_min` (the clearance).
    pub exceeded: Vec<&'static str>,
    /// No limit exceeded.
    pub within: bool,
    /// What each exceeded limit is and where it came from (text only).
    #[serde(skip)]
    exceeded_text: Vec<String>,
}

/// One motor's duty over the file: peaks and RMS, and their shares of
/// the motor's ratings.
#[derive(Debug, Serialize)]
pub struct MotorRow {
    pub motor: u8,
    #[serde(rename = "peak_torque_Nm")]
    pub peak_torque_nm: f64,
    pub peak_torque_time_s: f64,
    #[serde(rename = "rms_torque_Nm")]
    pub rms_torque_nm: f64,
    pub peak_speed_rad_s: f64,
    /// Peak torque over the motor's peak torque rating.
    pub peak_torque_use: f64,
    /// RMS torque over the motor's rated torque.
    pub rms_torque_use: f64,
    /// Peak speed over the motor's highest speed.
    pub speed_use: f64,
}

/// The motors' ratings and their duty over the written file.
#[derive(Debug, Serialize)]
pub struct Motors {
    #[serde(rename = "peak_torque_Nm")]
    pub peak_torque_nm: f64,
    #[serde(rename = "rated_torque_Nm")]
    pub rated_torque_nm: f64,
    pub max_speed_rad_s: f64,
    /// The time the duty covers (s): the move, the cycle with its
    /// dwells, or all moves with theirs.
    pub duration_s: f64,
    pub per_motor: Vec<MotorRow>,
}

impl Motors {
    pub fn new(duty: &MotorDuty<f64>, motor: &Motor<f64>) -> Self {
        let rms = duty.rms_torque();
        let share = duty.use_of(motor);
        Motors {
            peak_torque_nm: motor.peak_torque,
            rated_torque_nm: motor.rated_torque,
            max_speed_rad_s: motor.max_speed,
            duration_s: duty.duration,
            per_motor: (0..4)
                .map(|i| MotorRow {
                    motor: i as u8 + 1,
                    peak_torque_nm: duty.peak_torque[i],
                    peak_torque_time_s: duty.peak_torque_time[i],
                    rms_torque_nm: rms[i],
                    peak_speed_rad_s: duty.peak_speed[i],
                    peak_torque_use: share.peak_torque[i],
                    rms_torque_use: share.rms_torque[i],
                    speed_use: share.speed[i],
                })
                .collect(),
        }
    }
}

/// What a search for the fastest move found.
#[derive(Clone, Debug, Serialize)]
pub struct SearchSummary {
    /// `fastest` or `fastest-per-leg`.
    pub mode: &'static str,
    /// Factor on the traverse (and rotation) acceleration of the flags.
    pub scale: f64,
    /// The limit that binds, by its parameter (`qdd_max`, `torque_max`, ..).
    pub binding: &'static str,
    /// The accelerations found: lift, traverse, descent (m/s^2).
    pub a_max_m_s2: [f64; 3],
    /// Evaluations of `rrss_core::fastest` the search made.
    pub evaluations: usize,
    /// The binding limit and its source (text only).
    #[serde(skip)]
    binding_text: String,
}

/// The time-optimal bound of the written path: the same curve of poses
/// traversed as fast as the arm velocity and acceleration and the motor
/// torque limits allow (the jerk limit is not one of its constraints).
#[derive(Debug, Serialize)]
pub struct Bound {
    /// The bound of the file's time: every move's bound and every dwell (s).
    pub duration_s: f64,
    /// The file's time over the bound.
    pub ratio: f64,
    /// Always false: the bound's path acceleration is bang-bang.
    pub jerk_limited: bool,
    /// Grid nodes of each move's bound.
    pub nodes: usize,
    /// The bound's own setpoints (`plan --bound FILE`).
    pub output: Option<Output>,
}

#[derive(Debug, Serialize)]
pub struct MoveSummary {
    pub from: [f64; 4],
    pub to: [f64; 4],
    pub lift_m: f64,
    pub descent_m: f64,
    /// Start of the move in the written file (s).
    pub start_s: f64,
    pub k_mix: f64,
    pub k_mix_min: f64,
    /// Lift, traverse and descent durations T1, T2, T3 before overlapping (s).
    pub leg_durations_s: [f64; 3],
    pub duration_s: f64,
    /// Rest after the move (s).
    pub dwell_s: f64,
    pub peaks: Peaks,
    /// Peak Cartesian acceleration of lift, traverse and descent (m/s^2).
    pub a_max_m_s2: [f64; 3],
    /// Time-optimal bound of the move's path (s).
    pub bound_s: f64,
    /// Lowest z in the clearance's guarded region (m), if any.
    pub lowest_z_m: Option<f64>,
    /// The limits the move exceeds (as [`Limits::exceeded`], without the
    /// RMS torque, which is the file's).
    pub exceeded: Vec<&'static str>,
    pub search: Option<SearchSummary>,
    #[serde(skip)]
    exceeded_limits: Vec<Limit>,
}

fn a_max_of(spec: &GateSpec<f64>) -> [f64; 3] {
    [spec.lift.a_max, spec.traverse.a_max, spec.descent.a_max]
}

impl MoveSummary {
    pub fn new(p: &Planned, a: &Analysis, rule: &RuleSetup, start: f64, dwell: f64) -> Self {
        let g = &p.legs.gate;
        let mut exceeded: Vec<Limit> = rule.arms.exceeded(&p.sel.peaks).collect();
        if let (Some(cl), Some(z)) = (&rule.clearance, a.lowest_z) {
            if z < cl.z_min {
                exceeded.push(Limit::Clearance);
            }
        }
        let search = p.search.map(|s| SearchSummary {
            mode: fastest_name(s.accelerations),
            scale: s.scale,
            binding: s.binding.param().name,
            a_max_m_s2: a_max_of(&p.spec),
            evaluations: s.evaluations,
            binding_text: limit_text(s.binding, &rule.names),
        });
        MoveSummary {
            from: g.pick.into(),
            to: g.place.into(),
            lift_m: g.lift,
            descent_m: g.descent(),
            start_s: start,
            k_mix: p.sel.plan.k_mix(),
            k_mix_min: p.legs.k_mix_min(),
            leg_durations_s: p.legs.durations(),
            duration_s: p.sel.plan.duration(),
            dwell_s: dwell,
            peaks: Peaks::from_core(&p.sel.peaks, start),
            a_max_m_s2: a_max_of(&p.spec),
            bound_s: a.bound,
            lowest_z_m: a.lowest_z,
            exceeded: exceeded.iter().map(|l| l.param().name).collect(),
            search,
            exceeded_limits: exceeded,
        }
    }
}

/// A limit and where it came from: `arm angular jerk limit (--jerk-max
/// 20000 rad/s^3)`.
fn limit_text(limit: Limit, names: &LimitNames) -> String {
    match names.of(limit) {
        Some(name) => format!("{limit} ({name})"),
        None => limit.to_string(),
    }
}

#[derive(Debug, Serialize)]
pub struct CycleSummary {
    pub dwell_s: f64,
    pub cycle_time_s: f64,
    pub cycles_per_minute: f64,
}

#[derive(Debug, Serialize)]
pub struct Output {
    /// The setpoint file, or `-` for stdout.
    pub out: String,
    pub dt_s: f64,
    pub rows: u64,
    pub columns: Vec<String>,
}

#[derive(Debug, Serialize)]
pub struct Summary {
    pub command: &'static str,
    pub robot: String,
    pub law: String,
    pub lambda1: Option<f64>,
    /// Peak Cartesian acceleration of lift, traverse and descent (m/s^2)
    /// of the (first) move: the flags', or what a search found.
    pub a_max_m_s2: [f64; 3],
    pub v_max_m_s: Option<f64>,
    pub k_mix_rule: String,
    /// k_mix of the (first) move.
    pub k_mix: f64,
    /// Total time of the written file (s): the move, the cycle or all moves.
    pub duration_s: f64,
    pub peaks: Peaks,
    pub limits: Limits,
    pub bound: Bound,
    pub motors: Motors,
    /// What the search found for the (first) move (`--kmix fastest`,
    /// `fastest-per-leg`), else `null`.
    pub search: Option<SearchSummary>,
    pub cycle: Option<CycleSummary>,
    pub moves: Vec<MoveSummary>,
    pub output: Output,
}

/// What a summary is made of besides the moves.
pub struct Parts<'a> {
    pub command: &'static str,
    pub robot: &'a str,
    pub spec: &'a GateSpec<f64>,
    pub rule: &'a RuleSetup,
    pub rule_name: String,
    pub duration: f64,
    pub cycle: Option<CycleSummary>,
    /// The motors' duty over the whole file.
    pub duty: MotorDuty<f64>,
    pub motor: Motor<f64>,
    pub output: Output,
    pub bound_output: Option<Output>,
}

impl Summary {
    pub fn new(parts: Parts<'_>, moves: Vec<MoveSummary>) -> Self {
        let Parts {
            command,
            robot,
            spec,
            rule,
            rule_name,
            duration,
            cycle,
            duty,
            motor,
            output,
            bound_output,
        } = parts;
        let peaks = moves
            .iter()
            .map(|m| m.peaks)
            .reduce(Peaks::max)
            .unwrap_or(Peaks::from_core(&zero_peaks(), 0.0));
        let lambda1 = match spec.lift.law {
            rrss_core::Law::Corrected345 { lambda1 } => Some(lambda1),
            _ => None,
        };
        let rms_over = rule
            .torque_rms_max
            .is_some_and(|r| duty.rms_torque().max() > r);
        let exceeded: Vec<Limit> = LIMIT_ORDER
            .into_iter()
            .filter(|l| {
                moves.iter().any(|m| m.exceeded_limits.contains(l))
                    || (*l == Limit::MotorRms && rms_over)
            })
            .collect();
        let lowest_z = moves.iter().filter_map(|m| m.lowest_z_m).reduce(f64::min);
        let bound = moves.iter().map(|m| m.bound_s + m.dwell_s).sum::<f64>();
        Summary {
            command,
            robot: robot.to_string(),
            law: spec.lift.law.name().to_string(),
            lambda1,
            a_max_m_s2: moves.first().map_or(a_max_of(spec), |m| m.a_max_m_s2),
            v_max_m_s: spec.lift.v_max,
            k_mix_rule: rule_name,
            k_mix: moves.first().map_or(1.0, |m| m.k_mix),
            duration_s: duration,
            limits: Limits {
                qd_max_rad_s: rule.arms.qd_max,
                qdd_max_rad_s2: rule.arms.qdd_max,
                qddd_max_rad_s3: rule.arms.qddd_max,
                torque_max_nm: rule.arms.torque_max,
                torque_rms_max_nm: rule.torque_rms_max,
                clearance: rule.clearance.map(|cl| ClearanceSummary {
                    z_min_m: cl.z_min,
                    radius_m: cl.radius,
                    lowest_z_m: lowest_z,
                }),
                within: exceeded.is_empty(),
                exceeded: exceeded.iter().map(|l| l.param().name).collect(),
                exceeded_text: exceeded
                    .iter()
                    .map(|&l| {
                        let what = match (l, rule.clearance) {
                            (Limit::Clearance, Some(cl)) => {
                                format!("{l} (--clearance-z {} m)", num(cl.z_min))
                            }
                            _ => limit_text(l, &rule.names),
                        };
                        // By how much: the peak (the lowest z) and its
                        // excess over the limit.
                        let arms = &rule.arms;
                        let by = match l {
                            Limit::ArmVelocity => Some((peaks.qd_rad_s, arms.qd_max, "rad/s")),
                            Limit::ArmAcceleration => {
                                Some((peaks.qdd_rad_s2, arms.qdd_max, "rad/s^2"))
                            }
                            Limit::ArmJerk => peaks
                                .qddd_rad_s3
                                .zip(arms.qddd_max)
                                .map(|(p, m)| (p, m, "rad/s^3")),
                            Limit::MotorTorque => peaks
                                .torque_nm
                                .zip(arms.torque_max)
                                .map(|(p, m)| (p, m, "N m")),
                            Limit::MotorRms => rule
                                .torque_rms_max
                                .map(|m| (duty.rms_torque().max(), m, "N m RMS")),
                            Limit::Clearance | Limit::ReachWindow => None,
                        };
                        match (l, by, lowest_z) {
                            (_, Some((peak, max, unit)), _) => format!(
                                "{what}: at {} {unit}, {} % over",
                                num(peak),
                                num(100.0 * (peak / max - 1.0))
                            ),
                            (Limit::Clearance, _, Some(z)) => {
                                format!("{what}: lowest z {} m", num(z))
                            }
                            _ => what,
                        }
                    })
                    .collect(),
            },
            bound: Bound {
                duration_s: bound,
                ratio: duration / bound,
                jerk_limited: false,
                nodes: DEFAULT_NODES,
                output: bound_output,
            },
            motors: Motors::new(&duty, &motor),
            search: moves.first().and_then(|m| m.search.clone()),
            peaks,
            cycle,
            moves,
            output,
        }
    }

    /// The human-readable form (for stderr).
    pub fn text(&self) -> String {
        let mut s = String::new();
        let a = self.a_max_m_s2;
        let amax = if a[0] == a[1] && a[1] == a[2] {
            format!("{} m/s^2", num(a[0]))
        } else {
            format!(
                "{}/{}/{} m/s^2 (lift/traverse/descent)",
                num(a[0]),
                num(a[1]),
                num(a[2])
            )
        };
        s += &format!(
            "rrss {}: {} law, a_max {amax}, robot: {}\n",
            self.command, self.law, self.robot
        );
        if let Some(m) = self.moves.first() {
            if self.command == "plan" {
                s += &format!(
                    "  move             ({}, {}, {}, {}) -> ({}, {}, {}, {}), lift {:.6} m, descent {:.6} m\n",
                    m.from[0], m.from[1], m.from[2], m.from[3], m.to[0], m.to[1], m.to[2], m.to[3], m.lift_m, m.descent_m
                );
                s += &format!(
                    "  k_mix            {:.4} ({}; lower bound {:.4})\n",
                    m.k_mix, self.k_mix_rule, m.k_mix_min
                );
            } else {
                s += &format!(
                    "  moves            {} (k_mix rule {})\n",
                    self.moves.len(),
                    self.k_mix_rule
                );
            }
        }
        if let Some(f) = &self.search {
            let a = f.a_max_m_s2;
            s += &format!(
                "  search           {}: a_max {:.4}/{:.4}/{:.4} m/s^2 (lift/traverse/descent), binding {}, {} evaluations{}\n",
                f.mode,
                a[0],
                a[1],
                a[2],
                f.binding_text,
                f.evaluations,
                if self.moves.len() > 1 && self.command == "moves" {
                    " (first move)"
                } else {
                    ""
                }
            );
        }
        s += &format!("  total time       {:.6} s\n", self.duration_s);
        let b = &self.bound;
        let l = &self.limits;
        s += &format!(
            "  time-optimal     {:.6} s on the same path within {} rad/s, {} rad/s^2{} (bang-bang: not \
             jerk-limited); total/bound = {:.4}\n",
            b.duration_s,
            num(l.qd_max_rad_s),
            num(l.qdd_max_rad_s2),
            l.torque_max_nm
                .map_or(String::new(), |t| format!(", {} N m", num(t))),
            b.ratio
        );
        let p = &self.peaks;
        s += &format!(
            "  peak arm vel     {:.4} rad/s (chain {}, t = {:.6} s), limit {} rad/s\n",
            p.qd_rad_s, p.qd_chain, p.qd_time_s, l.qd_max_rad_s
        );
        s += &format!(
            "  peak arm acc     {:.4} rad/s^2 (chain {}, t = {:.6} s), limit {} rad/s^2\n",
            p.qdd_rad_s2, p.qdd_chain, p.qdd_time_s, l.qdd_max_rad_s2
        );
        let limit = |v: Option<f64>, unit: &str| v.map_or("none".into(), |v| format!("{v} {unit}"));
        if let (Some(j), Some(c), Some(t)) = (p.qddd_rad_s3, p.qddd_chain, p.qddd_time_s) {
            s += &format!(
                "  peak arm jerk    {j:.1} rad/s^3 (chain {c}, t = {t:.6} s), limit {}\n",
                limit(l.qddd_max_rad_s3, "rad/s^3")
            );
        }
        if let (Some(tau), Some(c), Some(t)) = (p.torque_nm, p.torque_chain, p.torque_time_s) {
            s += &format!(
                "  peak motor tau   {tau:.4} N m (motor {c}, t = {t:.6} s), limit {}\n",
                limit(l.torque_max_nm, "N m")
            );
        }
        if let Some(cl) = &l.clearance {
            s += &format!(
                "  clearance        lowest z {} beyond {} m of pick and place, limit z >= {} m\n",
                cl.lowest_z_m
                    .map_or("- (no guarded region)".into(), |z| format!("{z:.6} m")),
                cl.radius_m,
                cl.z_min_m
            );
        }
        let m = &self.motors;
        s += &format!(
            "  motors           {:<26} {:<26} {:<13} over {:.6} s\n",
            "peak torque", "RMS torque", "peak speed", m.duration_s
        );
        let ratings = [
            format!("{} N m peak", num(m.peak_torque_nm)),
            format!(
                "{} N m rated{}",
                num(m.rated_torque_nm),
                l.torque_rms_max_nm
                    .map_or(String::new(), |r| format!(", {} max", num(r)))
            ),
            format!("{} rad/s", num(m.max_speed_rad_s)),
        ];
        s += &format!(
            "    ratings        {:<26} {:<26} {}\n",
            ratings[0], ratings[1], ratings[2]
        );
        for r in &m.per_motor {
            let cells = [
                format!(
                    "{:.4} N m {:5.1} %",
                    r.peak_torque_nm,
                    100.0 * r.peak_torque_use
                ),
                format!(
                    "{:.4} N m {:5.1} %",
                    r.rms_torque_nm,
                    100.0 * r.rms_torque_use
                ),
                format!(
                    "{:.3} rad/s {:5.1} %",
                    r.peak_speed_rad_s,
                    100.0 * r.speed_use
                ),
            ];
            s += &format!(
                "    motor {}        {:<26} {:<26} {}\n",
                r.motor, cells[0], cells[1], cells[2]
            );
        }
        if l.within {
            s += "  limits           within\n";
        } else {
            s += &format!(
                "  limits           ** LIMIT EXCEEDED: {} **\n",
                l.exceeded_text.join("; ")
            );
        }
        if let Some(c) = &self.cycle {
            s += &format!(
                "  cycle            {:.6} s with {} s dwells: {:.2} cycles/min\n",
                c.cycle_time_s, c.dwell_s, c.cycles_per_minute
            );
        }
        let o = &self.output;
        s += &format!(
            "  setpoints        {} rows at dt = {} s -> {}\n",
            o.rows, o.dt_s, o.out
        );
        if let Some(o) = &b.output {
            s += &format!(
                "  bound setpoints  {} rows at dt = {} s -> {} (time-optimal: bang-bang, NOT jerk-limited, not for the drives as is)\n",
                o.rows, o.dt_s, o.out
            );
        }
        s
    }
}

fn zero_peaks() -> ArmPeaks<f64> {
    ArmPeaks {
        qd: 0.0,
        qd_chain: 1,
        qd_time: 0.0,
        qdd: 0.0,
        qdd_chain: 1,
        qdd_time: 0.0,
        qddd: None,
        torque: None,
    }
}
