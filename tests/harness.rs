//! A seeded random harness of rrss-core's public API (issue 19, item 22).
//!
//! Every public entry point is called with ordinary, degenerate and
//! hostile inputs (NaN, infinities, subnormals, huge and tiny magnitudes,
//! zero, negative values), in f32 and f64, and every call is checked:
//!
//! * no panic: each call runs under `catch_unwind`, and a panic is
//!   reported with the input that caused it (run in the `harness` cargo
//!   profile, which has overflow checks and debug assertions);
//! * every `Ok` is finite;
//! * limits are kept on dense resampling: a profile's `|a| <= a_max` and
//!   `|v| <= v_max`, each axis of a leg within its own limits, the arm
//!   limits of a `constrained` choice on a 10x finer sampling;
//! * exact ends: a profile ends at its distance (continuously), a plan's
//!   and a stream's last state is the place pose at rest;
//! * the block paths equal the one-pose functions bit for bit.
//!
//! It is its own `main` (`harness = false`): `scripts/test-all.sh` runs
//! it with `cargo test --profile harness -p rrss-tests --test harness`,
//! and it prints the number of calls and the wall time. `RRSS_CASES`
//! scales it (default 100 000: about 1.5e7 calls); a failure prints the
//! case and its input, and the process exits non-zero.

use nalgebra::Vector4;
use rrss_core::kmix::{self, SweepRow};
use rrss_core::lanes::{Fused, Separate, BLOCK};
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::stream::{Columns, Positions, Setpoint};
use rrss_core::{
    arm_peaks, fastest, ArmLimits, Bodies, Branch, Clearance, Constraints, Cycle, Drive, Dynamics,
    Error, ForwardOptions, GateLegs, GateMove, GatePlan, GateSpec, KMix, Law, LegSpec, Motor, Move,
    Profile, Real, Robot, RobotLimits, Sequence, Setpoints, Trajectory,
};
use rrss_tests::{cases, Rng};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

// ---------------------------------------------------------------------------
// Scalars and values.

/// f32 or f64, with what the generator needs to know of it.
trait Scalar: Real + Into<f64> + Debug {
    const NAME: &'static str;
    /// Relative tolerance of the invariants that rounding may blur.
    const TOL: f64;
    fn of(x: f64) -> Self;
    fn big() -> f64;
    fn normal() -> f64;
    /// The smallest positive subnormal.
    fn tiniest() -> f64;
    fn bits(self) -> u64;
}

impl Scalar for f32 {
    const NAME: &'static str = "f32";
    const TOL: f64 = 1e-4;
    fn of(x: f64) -> Self {
        x as f32
    }
    fn big() -> f64 {
        f32::MAX as f64
    }
    fn normal() -> f64 {
        f32::MIN_POSITIVE as f64
    }
    fn tiniest() -> f64 {
        f32::from_bits(1) as f64
    }
    fn bits(self) -> u64 {
        self.to_bits() as u64
    }
}

impl Scalar for f64 {
    const NAME: &'static str = "f64";
    const TOL: f64 = 1e-9;
    fn of(x: f64) -> Self {
        x
    }
    fn big() -> f64 {
        f64::MAX
    }
    fn normal() -> f64 {
        f64::MIN_POSITIVE
    }
    fn tiniest() -> f64 {
        f64::from_bits(1)
    }
    fn bits(self) -> u64 {
        self.to_bits()
    }
}

fn f<T: Scalar>(x: T) -> f64 {
    x.into()
}

fn same<T: Scalar>(a: T, b: T) -> bool {
    a.bits() == b.bits()
}

fn same4<T: Scalar>(a: &Vector4<T>, b: &Vector4<T>) -> bool {
    a.iter().zip(b.iter()).all(|(&x, &y)| same(x, y))
}

fn finite4<T: Scalar>(v: &Vector4<T>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The generator: the tests' seeded xorshift with a few helpers.
struct Gen(Rng);

impl Gen {
    fn unit(&mut self) -> f64 {
        self.0.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.0.unit() * n as f64) as usize).min(n - 1)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.0.unit() < p
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.range(lo, hi)
    }
    fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.log_range(lo, hi)
    }

    /// A value of a quantity whose ordinary magnitudes are `lo..hi`
    /// (positive): mostly ordinary, sometimes far outside (1e-12 to 1e12
    /// times), and now and then hostile: zero, negative, NaN, infinite,
    /// the largest finite value, subnormal, or any magnitude the scalar
    /// has.
    fn value<T: Scalar>(&mut self, lo: f64, hi: f64, hostile: f64) -> T {
        if !self.chance(hostile) {
            return T::of(if self.chance(0.85) {
                self.log_range(lo, hi)
            } else {
                self.log_range(lo * 1e-12, hi * 1e12)
            });
        }
        let x = match self.below(16) {
            0 => 0.0,
            1 => -0.0,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => T::big(),
            6 => -T::big(),
            7 => T::normal(),
            8 => T::tiniest(),
            9 => T::tiniest() * self.log_range(1.0, T::normal() / T::tiniest()),
            10 => {
                let (a, b) = (T::tiniest().ln(), T::big().ln());
                (a + (b - a) * self.unit()).exp()
            }
            11 => -self.log_range(lo, hi),
            12 => lo * (1.0 - 1e-7),
            13 => hi * (1.0 + 1e-7),
            14 => 1.0,
            _ => self.log_range(lo * 1e-30, hi * 1e30),
        };
        T::of(x)
    }

    /// A signed value: `value` with a random sign.
    fn signed<T: Scalar>(&mut self, lo: f64, hi: f64, hostile: f64) -> T {
        let v: T = self.value(lo, hi, hostile);
        if self.chance(0.5) {
            -v
        } else {
            v
        }
    }

    /// A coordinate uniform in `lo..hi`, or a hostile one.
    fn coordinate<T: Scalar>(&mut self, lo: f64, hi: f64, hostile: f64) -> T {
        if self.chance(hostile) {
            self.signed(1e-3, 1.0, 1.0)
        } else {
            T::of(self.range(lo, hi))
        }
    }

    fn law<T: Scalar>(&mut self, hostile: f64) -> Law<T> {
        match self.below(LAW_NAMES.len() + 1) {
            k if k < 6 => Law::from_name(LAW_NAMES[k]).unwrap(),
            6 => Law::corrected345(),
            _ => Law::Corrected345 {
                lambda1: if self.chance(0.5) {
                    T::of(self.unit())
                } else {
                    self.value(1e-6, 1.0, hostile.max(0.3))
                },
            },
        }
    }
}

// ---------------------------------------------------------------------------
// The harness: calls under catch_unwind, failures by class.

thread_local! {
    /// The message and place of the last panic, written by the hook.
    static PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

struct Harness {
    rng: Gen,
    calls: u64,
    /// Failures by class: how many, and the first few inputs.
    failures: BTreeMap<String, (u64, Vec<String>)>,
    /// Calls by API name.
    by_api: BTreeMap<&'static str, u64>,
    /// The worst value seen of some measures, and where.
    worst: BTreeMap<String, (f64, String)>,
}

impl Harness {
    fn new(seed: u64) -> Self {
        Harness {
            rng: Gen(Rng::new(seed)),
            calls: 0,
            failures: BTreeMap::new(),
            by_api: BTreeMap::new(),
            worst: BTreeMap::new(),
        }
    }

    /// Runs `f`, the call `api` of the core, under `catch_unwind`; a panic
    /// is a failure reported with `input()`.
    fn call<R>(
        &mut self,
        api: &'static str,
        input: impl Fn() -> String,
        f: impl FnOnce() -> R,
    ) -> Option<R> {
        self.calls += 1;
        *self.by_api.entry(api).or_insert(0) += 1;
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(r) => Some(r),
            Err(_) => {
                let message = PANIC.with(|p| p.borrow().clone());
                self.fail(&format!("{api}: panic"), || {
                    format!("{message}\n      input: {}", input())
                });
                None
            }
        }
    }

    /// Records a failure of class `class` unless `ok`.
    fn check(&mut self, ok: bool, class: &str, detail: impl FnOnce() -> String) -> bool {
        if !ok {
            self.fail(class, detail);
        }
        ok
    }

    /// Keeps the largest `value` of measure `name`.
    fn measure(&mut self, name: &str, value: f64, input: impl FnOnce() -> String) {
        let e = self
            .worst
            .entry(name.to_string())
            .or_insert((f64::NEG_INFINITY, String::new()));
        if value > e.0 {
            *e = (value, input());
        }
    }

    fn fail(&mut self, class: &str, detail: impl FnOnce() -> String) {
        let entry = self
            .failures
            .entry(class.to_string())
            .or_insert((0, Vec::new()));
        entry.0 += 1;
        if entry.1.len() < 3 {
            entry.1.push(detail());
        }
    }

    /// A finite Ok, or an error: a non-finite Ok is a failure.
    fn finite_ok(&mut self, api: &str, finite: bool, input: impl FnOnce() -> String) -> bool {
        self.check(finite, &format!("{api}: Ok but not finite"), input)
    }
}

// ---------------------------------------------------------------------------
// Motion laws.

/// Limits a profile must keep: peak |a| and |v|.
#[derive(Clone, Copy, Debug)]
struct ProfileLimits {
    a: Option<f64>,
    v: Option<f64>,
}

/// Checks a planned profile: finite coefficients and states, the limits
/// on a dense resampling, the exact and continuous end, position and the
/// block path bit for bit with state.
fn check_profile<T: Scalar>(
    h: &mut Harness,
    p: &Profile<T>,
    limits: ProfileLimits,
    input: &dyn Fn() -> String,
) {
    let (dur, dist) = (p.duration(), p.distance());
    let tol = T::TOL;
    let finite_segments = p.segments().iter().all(|s| {
        s.start.is_finite()
            && s.poly.iter().all(|c| c.is_finite())
            && s.harmonic.amplitude.is_finite()
            && s.harmonic.omega.is_finite()
            && s.harmonic.phase.is_finite()
    });
    if !h.finite_ok(
        "Profile",
        dur.is_finite() && dist.is_finite() && finite_segments,
        || format!("{}: {p:?}", input()),
    ) {
        return;
    }
    let (l, d) = (f(dist), f(dur));
    let v_scale = limits
        .v
        .unwrap_or(f64::INFINITY)
        .min(if d > 0.0 { 2.5 * l / d } else { 0.0 });
    let a_scale = limits
        .a
        .unwrap_or(if d > 0.0 { 8.0 * l / (d * d) } else { 0.0 });
    // The end: the last segment arrives at the distance, at rest; from the
    // duration on the state is exactly the distance at rest.
    if let Some(last) = p.segments().last() {
        let end = h.call("Segment::state", input, || last.state(dur - last.start));
        if let Some(end) = end {
            let e = (f(end.s) - l).abs() / l;
            if e.is_finite() {
                h.measure(&format!("{} profile end error / L", T::NAME), e, input);
            }
            // Times resolve to epsilon of the duration: the last
            // segment's velocity at the end is known to a_max times that.
            let resolution = 4.0 * T::default_epsilon().into() * d * a_scale;
            h.check(
                (f(end.s) - l).abs() <= tol * l
                    && f(end.v).abs() <= tol * v_scale.max(l / d) + resolution,
                &format!("Profile ({}): end off", T::NAME),
                || {
                    format!(
                        "s(T-) = {:e} of {l:e}, v(T-) = {:e}: {}",
                        f(end.s),
                        f(end.v),
                        input()
                    )
                },
            );
        }
    }
    let rest = h.call("Profile::state", input, || p.state(dur));
    if let Some(r) = rest {
        h.check(
            same(r.s, dist) && r.v == T::zero() && r.a == T::zero(),
            "Profile: state(T) not the distance at rest",
            || format!("{r:?}: {}", input()),
        );
    }
    // Dense resampling: 64 intervals over the move and 8 in every segment,
    // its ends included.
    let mut times: Vec<T> = (0..=64).map(|i| dur * T::of(i as f64 / 64.0)).collect();
    let segs = p.segments();
    for (s, &len) in segs.iter().zip(p.segment_durations()) {
        for k in 0..=8 {
            times.push(s.start + len * T::of(k as f64 / 8.0));
        }
    }
    let mut worst_a: f64 = 0.0;
    for &t in &times {
        let Some(m) = h.call("Profile::state", input, || p.state(t)) else {
            continue;
        };
        let (s, v, a) = (f(m.s), f(m.v), f(m.a));
        if !h.check(
            s.is_finite() && v.is_finite() && a.is_finite() && f(m.j).is_finite(),
            "Profile::state: not finite",
            || format!("at t = {:e}: {m:?}: {}", f(t), input()),
        ) {
            return;
        }
        worst_a = worst_a.max(a.abs());
        if let Some(am) = limits.a {
            h.check(
                a.abs() <= am * (1.0 + tol),
                &format!("Profile ({}): |a| > a_max", T::NAME),
                || {
                    format!(
                        "|a| = {:e} > {am:e} at t = {:e}: {}",
                        a.abs(),
                        f(t),
                        input()
                    )
                },
            );
        }
        if let Some(vm) = limits.v {
            h.check(
                v.abs() <= vm * (1.0 + tol),
                &format!("Profile ({}): |v| > v_max", T::NAME),
                || {
                    format!(
                        "|v| = {:e} > {vm:e} at t = {:e}: {}",
                        v.abs(),
                        f(t),
                        input()
                    )
                },
            );
        }
        h.check(
            s >= -tol * l && s <= l * (1.0 + tol) && v >= -tol * v_scale.max(a_scale * d),
            &format!("Profile ({}): leaves [0, L] or runs backwards", T::NAME),
            || format!("s = {s:e}, v = {v:e} at t = {:e}: {}", f(t), input()),
        );
        let alone = h.call("Profile::position", input, || p.position(t));
        if let Some(x) = alone {
            h.check(same(x, m.s), "Profile::position != state(t).s", || {
                format!("t = {:e}: {:e} vs {s:e}: {}", f(t), f(x), input())
            });
        }
    }
    // The block path: positions of blocks of these times.
    for chunk in times.chunks(BLOCK) {
        let mut out = vec![T::zero(); chunk.len()];
        if h.call("Profile::positions", input, || p.positions(chunk, &mut out))
            .is_some()
        {
            for (&t, &x) in chunk.iter().zip(&out) {
                let one = p.position(t);
                h.check(same(one, x), "Profile::positions != position", || {
                    format!("t = {:e}: {:e} vs {:e}: {}", f(t), f(x), f(one), input())
                });
            }
        }
    }
    if let Some(peaks) = h.call("Profile::peaks", input, || p.peaks()) {
        let ok = f(peaks.v).is_finite()
            && f(peaks.a).is_finite()
            && peaks.j.is_none_or(|j| f(j).is_finite());
        h.check(ok, "Profile::peaks: not finite", || {
            format!("{peaks:?}: {}", input())
        });
        if let Some(am) = limits.a {
            h.check(
                f(peaks.a) <= am * (1.0 + tol),
                "Profile::peaks: a above a_max",
                || format!("{:e} > {am:e}: {}", f(peaks.a), input()),
            );
        }
    }
    let _ = worst_a;
}

fn profiles<T: Scalar>(h: &mut Harness, n: usize) {
    for _ in 0..n {
        let hostile = 0.15;
        let law: Law<T> = h.rng.law(hostile);
        let distance: T = if h.rng.chance(0.03) {
            T::zero()
        } else {
            h.rng.value(1e-4, 10.0, hostile)
        };
        let a_max: T = h.rng.value(0.1, 1e3, hostile);
        let v_max: Option<T> = h.rng.chance(0.3).then(|| h.rng.value(0.01, 10.0, hostile));
        let input = move || {
            format!(
                "{} from_acceleration({law:?}, {distance:?}, {a_max:?}, {v_max:?})",
                T::NAME
            )
        };
        let r = h.call("Profile::from_acceleration", input, || {
            Profile::from_acceleration(law, distance, a_max, v_max)
        });
        if let Some(Ok(p)) = r {
            let limits = ProfileLimits {
                a: Some(f(a_max)),
                v: v_max.map(f),
            };
            check_profile(h, &p, limits, &input);
            h.check(
                p.distance() == distance,
                "Profile: distance not the one asked for",
                || input(),
            );
        }
        // The same move in a given duration.
        let duration: T = h.rng.value(1e-3, 10.0, hostile);
        let v_max: Option<T> = if h.rng.chance(0.3) {
            // Near the least feasible velocity, 1..2 times L/T, or hostile.
            let l_over_t = f(distance) / f(duration);
            Some(
                if h.rng.chance(0.7) && l_over_t.is_finite() && l_over_t > 0.0 {
                    T::of(l_over_t * h.rng.range(1.0, 2.2))
                } else {
                    h.rng.value(0.01, 10.0, hostile)
                },
            )
        } else {
            None
        };
        let input = move || {
            format!(
                "{} from_duration({law:?}, {distance:?}, {duration:?}, {v_max:?})",
                T::NAME
            )
        };
        let r = h.call("Profile::from_duration", input, || {
            Profile::from_duration(law, distance, duration, v_max)
        });
        if let Some(Ok(p)) = r {
            check_profile(
                h,
                &p,
                ProfileLimits {
                    a: None,
                    v: v_max.map(f),
                },
                &input,
            );
            let (d, want) = (f(p.duration()), f(duration));
            h.check(
                (d - want).abs() <= T::TOL * want,
                &format!(
                    "Profile::from_duration ({}): duration not the one asked for",
                    T::NAME
                ),
                || format!("{d:e} for {want:e}: {}", input()),
            );
        }
        if h.rng.chance(0.05) {
            let input = move || format!("{} {law:?}.coefficients()", T::NAME);
            if let Some(Ok(c)) = h.call("Law::coefficients", input, || law.coefficients()) {
                let ok = f(c.cv).is_finite()
                    && f(c.ca).is_finite()
                    && c.cj.is_none_or(|j| f(j).is_finite());
                h.finite_ok("Law::coefficients", ok, || format!("{c:?}: {}", input()));
            }
        }
    }
}

// ---------------------------------------------------------------------------
// main

fn run<T: Scalar>(h: &mut Harness, scale: usize) {
    profiles::<T>(h, scale * 10);
}

fn main() {
    std::panic::set_hook(Box::new(|info| {
        PANIC.with(|p| *p.borrow_mut() = info.to_string());
    }));
    let scale = cases(100_000) / 100;
    let start = Instant::now();
    let mut h = Harness::new(0x19_19);
    run::<f64>(&mut h, scale);
    run::<f32>(&mut h, scale);
    let elapsed = start.elapsed().as_secs_f64();
    println!(
        "harness: {} calls in {elapsed:.1} s (RRSS_CASES scale {scale})",
        h.calls
    );
    for (api, n) in &h.by_api {
        println!("  {n:>10}  {api}");
    }
    for (name, (v, at)) in &h.worst {
        println!("  worst {name}: {v:e} at {at}");
    }
    if h.failures.is_empty() {
        println!("harness: no failures");
        return;
    }
    for (class, (n, examples)) in &h.failures {
        println!("FAIL {n:>8}  {class}");
        for e in examples {
            println!("      {e}");
        }
    }
    std::process::exit(1);
}
