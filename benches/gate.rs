//! Building a gate plan with each k_mix rule, and the setpoint stream per
//! setpoint (positions only and full state), for the standard move.

use criterion::{criterion_group, criterion_main, Criterion};
use rrss_core::kmix::{self, Constraints, KMix, SweepRow, DEFAULT_DK};
use rrss_core::setpoint::{positions_at, setpoint_at};
use rrss_core::{ArmLimits, GateLegs, GateMove, GatePlan, GateSpec, Law, Real, Robot};
use std::hint::black_box;

fn bench_scalar<T: Real>(c: &mut Criterion, tag: &str) {
    let robot = Robot::<T>::default();
    let mv = GateMove::standard(robot.limits().work_plane_z);
    let spec = GateSpec::uniform(Law::corrected345(), nalgebra::convert(25.0));
    let dk: T = nalgebra::convert(DEFAULT_DK);
    let rules = [
        ("fixed", KMix::Fixed(nalgebra::convert(0.73))),
        (
            "constrained",
            KMix::Constrained(Constraints {
                arms: ArmLimits::default(),
                clearance: None,
            }),
        ),
        ("entropy", KMix::Entropy),
    ];
    let mut rows = vec![SweepRow::default(); 128];
    for (name, rule) in rules {
        c.bench_function(&format!("gate/plan/{name}/{tag}"), |b| {
            b.iter(|| {
                let legs = GateLegs::plan(black_box(&mv), black_box(&spec)).unwrap();
                kmix::select(&robot, &legs, black_box(&rule), dk, &mut rows).unwrap()
            })
        });
    }
    let plan = GatePlan::new(GateLegs::plan(&mv, &spec).unwrap(), nalgebra::convert(0.73)).unwrap();
    let dt: T = nalgebra::convert(0.0005);
    let n = 600u32;
    c.bench_function(&format!("setpoint/positions/{tag}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = (i + 1) % n;
            positions_at(&robot, &plan, black_box(dt * nalgebra::convert(i as f64)))
        })
    });
    c.bench_function(&format!("setpoint/full/{tag}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = (i + 1) % n;
            setpoint_at(&robot, &plan, black_box(dt * nalgebra::convert(i as f64)))
        })
    });
}

fn gate(c: &mut Criterion) {
    bench_scalar::<f64>(c, "f64");
    bench_scalar::<f32>(c, "f32");
}

criterion_group!(benches, gate);
criterion_main!(benches);
