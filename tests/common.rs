//! Helpers shared by the tests: a seeded random generator and the number
//! of cases of the property sweeps (`RRSS_CASES`, default 100 000).

/// xorshift64* generator: small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    /// A generator with a fixed seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Log-uniform in [lo, hi).
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

/// Cases of a property sweep: `RRSS_CASES` or `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("RRSS_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

use rrss_core::{GateLegs, GateMove, GatePlan, GateSpec, Law, Robot};

/// The paper's standard case: the default robot and the legs of the
/// 25 x 300 x 25 mm gate at 25 m/s^2 with the 345-corrected trapezoid.
pub fn standard_legs() -> (Robot<f64>, GateLegs<f64>) {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    (robot, legs)
}

/// Largest |arm velocity| and |arm acceleration| over samples of `plan`
/// every `dt` (s), from the analytic joint state at each sample.
pub fn sampled_peaks(robot: &Robot<f64>, plan: &GatePlan<f64>, dt: f64) -> (f64, f64) {
    let n = (plan.duration() / dt).ceil() as usize;
    let (mut qd, mut qdd) = (0.0f64, 0.0f64);
    for i in 0..=n {
        let s = plan.state((i as f64 * dt).min(plan.duration()));
        let j = robot
            .joint_state(&s.pose, &s.velocity, &s.acceleration)
            .unwrap();
        qd = qd.max(j.qd.amax());
        qdd = qdd.max(j.qdd.amax());
    }
    (qd, qdd)
}

/// Largest |arm velocity|, |arm acceleration|, |arm jerk| and |motor
/// torque| of `plan`, sampled ten times finer than [`rrss_core::arm_peaks`]
/// samples it in every piece between breakpoints (at least 40 intervals
/// each, 640 over the plan), with both one-sided limits at every
/// breakpoint.
pub fn fine_peaks(robot: &Robot<f64>, plan: &GatePlan<f64>) -> [f64; 4] {
    let total = plan.duration();
    let mut ends = vec![0.0, total];
    plan.for_each_breakpoint(|t| {
        if t > 0.0 && t < total {
            ends.push(t)
        }
    });
    ends.sort_by(f64::total_cmp);
    let mut peaks = [0.0f64; 4];
    let mut at = |t: f64| {
        let (s, jerk) = plan.state_with_jerk(t);
        let m = robot
            .arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)
            .unwrap();
        let values = [m.joints.qd, m.joints.qdd, m.qddd, m.torques.motor];
        for (p, v) in peaks.iter_mut().zip(values) {
            *p = p.max(v.amax());
        }
    };
    for w in ends.windows(2) {
        let len = w[1] - w[0];
        let n = ((640.0 * len / total).ceil() as usize).max(40);
        at(w[0] + len * 1e-10);
        for i in 1..n {
            at(w[0] + len * i as f64 / n as f64);
        }
        at(w[1] - len * 1e-10);
    }
    at(total);
    peaks
}

/// The README's Rust example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
pub struct ReadmeExamples;

/// Three gate moves that follow each other on the default robot: the
/// standard move A to B, then B to C (across and up, turning 0.1 rad)
/// and C back to A, each at 25 m/s^2 with the 345-corrected trapezoid
/// and k_mix 0.73, in the scalar type `T`.
pub fn three_moves<T: rrss_core::Real>() -> Vec<GatePlan<T>> {
    let c = |x: f64| -> T { nalgebra::convert(x) };
    let p = |x: f64, y: f64, z: f64, th: f64| nalgebra::Vector4::new(c(x), c(y), c(z), c(th));
    let (a, b) = (p(-0.15, 0.0, -0.45, 0.0), p(0.15, 0.0, -0.45, 0.0));
    let cc = p(0.05, 0.1, -0.43, 0.1);
    let spec = GateSpec::uniform(Law::corrected345(), c(25.0));
    [(a, b, 0.025), (b, cc, 0.03), (cc, a, 0.01)]
        .into_iter()
        .map(|(pick, place, lift)| {
            let gate = GateMove {
                pick,
                place,
                lift: c(lift),
            };
            GatePlan::new(GateLegs::plan(&gate, &spec).unwrap(), c(0.73)).unwrap()
        })
        .collect()
}

/// [`fine_peaks`] of a plan in any scalar type, sampled in that type
/// (the one-sided limits a few units in the last place of the time off
/// the breakpoints, where 1e-10 of a piece is below it), as f64.
pub fn fine_peaks_in<T: rrss_core::Real>(robot: &Robot<T>, plan: &GatePlan<T>) -> [f64; 4] {
    let f = |x: T| -> f64 { nalgebra::try_convert(x).unwrap() };
    let c = |x: f64| -> T { nalgebra::convert(x) };
    let total = plan.duration();
    let mut ends = vec![T::zero(), total];
    plan.for_each_breakpoint(|t| {
        if t > T::zero() && t < total {
            ends.push(t)
        }
    });
    ends.sort_by(|a, b| f(*a).total_cmp(&f(*b)));
    let mut peaks = [0.0f64; 4];
    let mut at = |t: T| {
        let (s, jerk) = plan.state_with_jerk(t);
        let m = robot
            .arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)
            .unwrap();
        let values = [m.joints.qd, m.joints.qdd, m.qddd, m.torques.motor];
        for (p, v) in peaks.iter_mut().zip(values) {
            *p = p.max(f(v.amax()));
        }
    };
    for w in ends.windows(2) {
        let len = w[1] - w[0];
        if len <= T::zero() {
            continue;
        }
        let n = ((640.0 * f(len) / f(total)).ceil() as usize).max(40);
        let edge = (len * c(1e-10))
            .max(w[1].abs() * T::default_epsilon() * c(16.0))
            .min(len * c(0.25));
        at(w[0] + edge);
        for i in 1..n {
            at(w[0] + len * c(i as f64 / n as f64));
        }
        at(w[1] - edge);
    }
    at(total);
    peaks
}
