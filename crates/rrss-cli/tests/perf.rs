//! Wall time of the main job, `rrss plan --out plan.csv` (default move,
//! dt = 0.5 ms), over several runs. Meaningful for an optimized build
//! only, so ignored by default:
//! `cargo test --release -p rrss-cli --test perf -- --ignored --nocapture`.

mod common;

use common::rrss;
use std::time::{Duration, Instant};

#[test]
#[ignore = "timing: run with --release -- --ignored"]
fn default_plan_runs_in_under_50_ms() {
    let dir = tempfile::tempdir().unwrap();
    let mut times: Vec<Duration> = (0..25)
        .map(|_| {
            let t = Instant::now();
            rrss(dir.path())
                .args(["plan", "--out", "plan.csv"])
                .assert()
                .success();
            t.elapsed()
        })
        .collect();
    times.sort();
    let median = times[times.len() / 2];
    eprintln!(
        "rrss plan --out plan.csv: min {:?}, median {:?}, max {:?} over {} runs",
        times[0],
        median,
        times[times.len() - 1],
        times.len()
    );
    assert!(median < Duration::from_millis(50), "median {median:?}");
}
