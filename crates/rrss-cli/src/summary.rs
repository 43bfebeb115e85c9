//! The run summary: printed to stderr, or as JSON on stdout.

use crate::setup::{Planned, RuleSetup};
use rrss_core::{ArmPeaks, GateSpec};
use serde::Serialize;

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Peaks {
    pub qd_rad_s: f64,
    pub qd_chain: u8,
    pub qd_time_s: f64,
    pub qdd_rad_s2: f64,
    pub qdd_chain: u8,
    pub qdd_time_s: f64,
}

impl Peaks {
    /// Peaks of a move that starts at `t0` in the written file.
    pub fn from_core(p: &ArmPeaks<f64>, t0: f64) -> Self {
        Peaks {
            qd_rad_s: p.qd,
            qd_chain: p.qd_chain,
            qd_time_s: t0 + p.qd_time,
            qdd_rad_s2: p.qdd,
            qdd_chain: p.qdd_chain,
            qdd_time_s: t0 + p.qdd_time,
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
        m
    }
}

#[derive(Debug, Serialize)]
pub struct Limits {
    pub qd_max_rad_s: f64,
    pub qdd_max_rad_s2: f64,
    /// Both peaks within the limits.
    pub within: bool,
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
}

impl MoveSummary {
    pub fn new(p: &Planned, start: f64, dwell: f64) -> Self {
        let g = &p.legs.gate;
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
        }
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
    /// Peak Cartesian acceleration of lift, traverse and descent (m/s^2).
    pub a_max_m_s2: [f64; 3],
    pub v_max_m_s: Option<f64>,
    pub k_mix_rule: String,
    /// k_mix of the (first) move.
    pub k_mix: f64,
    /// Total time of the written file (s): the move, the cycle or all moves.
    pub duration_s: f64,
    pub peaks: Peaks,
    pub limits: Limits,
    pub cycle: Option<CycleSummary>,
    pub moves: Vec<MoveSummary>,
    pub output: Output,
}

impl Summary {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        command: &'static str,
        robot: &str,
        spec: &GateSpec<f64>,
        rule: &RuleSetup,
        rule_name: String,
        moves: Vec<MoveSummary>,
        duration: f64,
        cycle: Option<CycleSummary>,
        output: Output,
    ) -> Self {
        let peaks = moves
            .iter()
            .map(|m| m.peaks)
            .reduce(Peaks::max)
            .unwrap_or(Peaks::from_core(&zero_peaks(), 0.0));
        let lambda1 = match spec.lift.law {
            rrss_core::Law::Corrected345 { lambda1 } => Some(lambda1),
            _ => None,
        };
        Summary {
            command,
            robot: robot.to_string(),
            law: spec.lift.law.name().to_string(),
            lambda1,
            a_max_m_s2: [spec.lift.a_max, spec.traverse.a_max, spec.descent.a_max],
            v_max_m_s: spec.lift.v_max,
            k_mix_rule: rule_name,
            k_mix: moves.first().map_or(1.0, |m| m.k_mix),
            duration_s: duration,
            limits: Limits {
                qd_max_rad_s: rule.arms.qd_max,
                qdd_max_rad_s2: rule.arms.qdd_max,
                within: peaks.qd_rad_s <= rule.arms.qd_max && peaks.qdd_rad_s2 <= rule.arms.qdd_max,
            },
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
            format!("{} m/s^2", a[0])
        } else {
            format!("{}/{}/{} m/s^2 (lift/traverse/descent)", a[0], a[1], a[2])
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
        s += &format!("  total time       {:.6} s\n", self.duration_s);
        let p = &self.peaks;
        let l = &self.limits;
        s += &format!(
            "  peak arm vel     {:.4} rad/s (chain {}, t = {:.6} s), limit {} rad/s\n",
            p.qd_rad_s, p.qd_chain, p.qd_time_s, l.qd_max_rad_s
        );
        s += &format!(
            "  peak arm acc     {:.4} rad/s^2 (chain {}, t = {:.6} s), limit {} rad/s^2{}\n",
            p.qdd_rad_s2,
            p.qdd_chain,
            p.qdd_time_s,
            l.qdd_max_rad_s2,
            if l.within {
                ""
            } else {
                "  ** LIMIT EXCEEDED **"
            }
        );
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
