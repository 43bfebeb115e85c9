//! Wall time of the main job, `rrss plan --out plan.csv` (the default
//! move at dt = 0.5 ms), process start to exit, as the README reports it.
//! `cargo bench -p rrss-cli`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;

fn main_job(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("plan.csv");
    c.bench_function("cli/rrss plan --out plan.csv", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_rrss"))
                .args(["plan", "--out"])
                .arg(&out)
                .output()
                .expect("run rrss");
            assert!(status.status.success());
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = main_job
}
criterion_main!(benches);
