//! Inverse kinematics (positions; positions, velocities, accelerations;
//! with the torques) and forward kinematics of the default robot, f64 and
//! f32.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector4;
use rrss_core::{ForwardOptions, Real, Robot};
use std::hint::black_box;

fn bench_scalar<T: Real>(c: &mut Criterion, tag: &str) {
    let robot = Robot::<T>::default();
    let v = |x: f64| -> T { nalgebra::convert(x) };
    // 64 poses along the standard move, slightly turned.
    let poses: Vec<Vector4<T>> = (0..64)
        .map(|i| {
            let s = i as f64 / 63.0;
            Vector4::new(
                v(-0.15 + 0.3 * s),
                v(0.02 * s),
                v(-0.45 + 0.025 * (s * 3.1).sin()),
                v(0.2 * s),
            )
        })
        .collect();
    let xd = Vector4::new(v(1.2), v(0.3), v(-0.4), v(2.0));
    let xdd = Vector4::new(v(20.0), v(-5.0), v(8.0), v(30.0));
    c.bench_function(&format!("ik/positions/{tag}"), |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 63;
            robot.inverse(black_box(&poses[i]))
        })
    });
    c.bench_function(
        &format!("ik/positions+velocities+accelerations/{tag}"),
        |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & 63;
                robot.joint_state(black_box(&poses[i]), black_box(&xd), black_box(&xdd))
            })
        },
    );
    c.bench_function(&format!("ik/joint-state+torques/{tag}"), |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 63;
            robot.joint_state_and_torques(black_box(&poses[i]), black_box(&xd), black_box(&xdd))
        })
    });
    // The same poses solved as one slice, per pose.
    let many: Vec<Vector4<T>> = (0..1024).map(|i| poses[i % 64]).collect();
    let mut q = vec![Vector4::zeros(); many.len()];
    let mut group = c.benchmark_group(format!("ik/positions-many/{tag}"));
    group.throughput(Throughput::Elements(many.len() as u64));
    group.bench_function("1024-poses", |b| {
        b.iter(|| robot.inverse_many(black_box(&many), &mut q))
    });
    group.finish();
    let angles: Vec<Vector4<T>> = poses.iter().map(|x| robot.inverse(x).unwrap()).collect();
    let opts = ForwardOptions::default();
    c.bench_function(&format!("fk/{tag}"), |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & 63;
            robot.forward(black_box(&angles[i]), &opts)
        })
    });
}

fn kinematics(c: &mut Criterion) {
    bench_scalar::<f64>(c, "f64");
    bench_scalar::<f32>(c, "f32");
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
