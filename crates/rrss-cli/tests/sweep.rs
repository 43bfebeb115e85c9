//! Seeded sweep of random `rrss plan` invocations (reachable and not,
//! sensible and not): every run exits 0 or 2, never panics; a success
//! writes a file that starts at the pick, ends at the place and whose q
//! columns are the core's IK; a failure prints one `rrss: ` message and
//! writes nothing. `RRSS_SWEEP_CASES` sets the number of runs (default 40).

mod common;

use common::{close, rrss, Csv};
use nalgebra::Vector4;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::{KMixRule, Robot};

/// xorshift64*: a small, seeded, dependency-free generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[((self.next() * xs.len() as f64) as usize).min(xs.len() - 1)]
    }
}

fn pose(rng: &mut Rng) -> [f64; 4] {
    [
        rng.range(-0.2, 0.2),
        rng.range(-0.2, 0.2),
        rng.range(-0.5, -0.38),
        rng.range(-0.2, 0.2),
    ]
}

#[test]
fn random_plans_succeed_correctly_or_fail_cleanly() {
    let cases: usize = std::env::var("RRSS_SWEEP_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let mut rng = Rng(0x5eed_1234_abcd_9876);
    let robot = Robot::<f64>::default();
    let dir = tempfile::tempdir().unwrap();
    let (mut ok, mut failed) = (0, 0);
    // The rules that choose k_mix, by the core's names, and fixed values.
    let kmix_values: Vec<&str> = KMixRule::ALL
        .into_iter()
        .filter(|r| r.chooses())
        .map(KMixRule::name)
        .chain(["0.5", "1", "0"])
        .collect();
    for case in 0..cases {
        let (from, to) = (pose(&mut rng), pose(&mut rng));
        let fmt = |p: [f64; 4]| format!("{},{},{},{}", p[0], p[1], p[2], p[3]);
        let lift = rng.range(-0.005, 0.1);
        let amax = rng.range(-2.0, 60.0);
        let law = rng.pick(&LAW_NAMES);
        let kmix = rng.pick(&kmix_values);
        let out = format!("case{case}.csv");
        let args = [
            "plan",
            "--from",
            &fmt(from),
            "--to",
            &fmt(to),
            "--lift",
            &lift.to_string(),
            "--amax",
            &amax.to_string(),
            "--law",
            law,
            "--kmix",
            kmix,
            "--dt",
            "0.002",
            "--out",
            &out,
        ];
        let res = rrss(dir.path()).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&res.stderr);
        let path = dir.path().join(&out);
        match res.status.code() {
            Some(0) => {
                ok += 1;
                let csv = Csv::read(&path);
                assert_eq!(csv.rows[0][1..5], from, "case {case}");
                assert_eq!(csv.rows.last().unwrap()[1..5], to, "case {case}");
                for r in &csv.rows {
                    let q = robot
                        .inverse(&Vector4::new(r[1], r[2], r[3], r[4]))
                        .unwrap();
                    assert!((0..4).all(|k| close(r[5 + k], q[k], 1e-12)), "case {case}");
                }
            }
            Some(2) => {
                failed += 1;
                if std::env::var_os("RRSS_SWEEP_VERBOSE").is_some() {
                    eprint!("case {case}: {err}");
                }
                assert!(
                    err.starts_with("rrss: ") && !err.contains("panicked"),
                    "case {case}: {err}"
                );
                assert_eq!(err.trim_end().lines().count(), 1, "case {case}: {err}");
                assert!(!path.exists(), "case {case}: a failed run wrote {out}");
            }
            code => panic!("case {case} rrss {}: exit {code:?}\n{err}", args.join(" ")),
        }
    }
    eprintln!("{ok} planned, {failed} refused");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        ok,
        "no temporary files left"
    );
}
