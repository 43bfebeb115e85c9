//! Building a gate plan with each k_mix rule, and the setpoint stream per
//! setpoint and through the block paths (positions only and full state),
//! for the standard move.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector4;
use rrss_core::kmix::{self, Constraints, KMix, SweepRow, DEFAULT_DK};
use rrss_core::lanes::Separate;
use rrss_core::stream::{Columns, Positions, Setpoint, Setpoints};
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
    let at_2khz = Setpoints::new(&robot, &plan, nalgebra::convert(0.0005)).unwrap();
    let n = 600u32;
    c.bench_function(&format!("setpoint/positions/{tag}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = (i + 1) % n;
            at_2khz.at::<Positions<T>>(black_box(i))
        })
    });
    c.bench_function(&format!("setpoint/full/{tag}"), |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = (i + 1) % n;
            at_2khz.at::<Setpoint<T>>(black_box(i))
        })
    });
    // The whole move at 0.1 ms through the block path, one iteration per
    // move; criterion's throughput line gives the time per setpoint.
    let stream = Setpoints::new(&robot, &plan, nalgebra::convert(1e-4)).unwrap();
    let count = stream.count_total() as usize;
    let column = || vec![Vector4::<T>::zeros(); count];
    let mut t = vec![T::zero(); count];
    let (mut pose, mut velocity, mut acceleration) = (column(), column(), column());
    let (mut q, mut qd, mut qdd) = (column(), column(), column());
    let mut group = c.benchmark_group(format!("setpoint/positions-block/{tag}"));
    group.throughput(Throughput::Elements(count as u64));
    group.bench_function("standard-move-0.1ms", |b| {
        b.iter(|| {
            let out = Columns::Positions {
                t: black_box(&mut t),
                pose: &mut pose,
                q: &mut q,
            };
            stream.fill(0, out, Separate)
        })
    });
    group.finish();
    let mut group = c.benchmark_group(format!("setpoint/full-block/{tag}"));
    group.throughput(Throughput::Elements(count as u64));
    group.bench_function("standard-move-0.1ms", |b| {
        b.iter(|| {
            let out = Columns::Full {
                t: black_box(&mut t),
                pose: &mut pose,
                velocity: &mut velocity,
                acceleration: &mut acceleration,
                q: &mut q,
                qd: &mut qd,
                qdd: &mut qdd,
                motor_torque: None,
                arm_torque: None,
            };
            stream.fill(0, out, Separate)
        })
    });
    group.finish();
    // The same with the motor torques (the drives' feedforward).
    let mut tau = vec![Vector4::zeros(); count];
    let mut group = c.benchmark_group(format!("setpoint/full-torque-block/{tag}"));
    group.throughput(Throughput::Elements(count as u64));
    group.bench_function("standard-move-0.1ms", |b| {
        b.iter(|| {
            let out = Columns::Full {
                t: black_box(&mut t),
                pose: &mut pose,
                velocity: &mut velocity,
                acceleration: &mut acceleration,
                q: &mut q,
                qd: &mut qd,
                qdd: &mut qdd,
                motor_torque: Some(&mut tau),
                arm_torque: None,
            };
            stream.fill(0, out, Separate)
        })
    });
    group.finish();
}

fn gate(c: &mut Criterion) {
    bench_scalar::<f64>(c, "f64");
    bench_scalar::<f32>(c, "f32");
}

criterion_group!(benches, gate);
criterion_main!(benches);
