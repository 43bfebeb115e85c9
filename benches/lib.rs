//! criterion benchmarks of rrss-core live in this package's `[[bench]]`
//! targets (laws.rs, kinematics.rs, gate.rs, optimal.rs); run `cargo bench -p rrss-benches`.
