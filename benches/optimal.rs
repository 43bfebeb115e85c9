//! The time-optimal bound of the standard move's path and the fastest
//! move searches (common and per-leg accelerations, under every limit and
//! under the arm velocity and acceleration alone), in f64.

use criterion::{criterion_group, criterion_main, Criterion};
use rrss_core::plan::time_optimal::{Node, DEFAULT_NODES};
use rrss_core::{
    fastest_move, time_optimal, Accelerations, ArmLimits, GateLegs, GateMove, GatePlan, GateSpec,
    Law, Robot,
};
use std::hint::black_box;

fn optimal(c: &mut Criterion) {
    let robot = Robot::<f64>::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let plan = GatePlan::new(GateLegs::plan(&gate, &spec).unwrap(), 0.78).unwrap();
    let mut nodes = vec![Node::default(); DEFAULT_NODES];
    let arms = ArmLimits::default();
    let motors = ArmLimits {
        torque_max: Some(robot.dynamics().motor.peak_torque),
        ..arms
    };
    for (name, limits) in [("arms", arms), ("arms-torque", motors)] {
        c.bench_function(&format!("plan/time-optimal/{name}/f64"), |b| {
            b.iter(|| {
                time_optimal(&robot, black_box(&plan), &limits, &mut nodes)
                    .unwrap()
                    .duration()
            })
        });
    }
    // The comparison's limits (arm jerk and motor torque too), and the
    // arm velocity and acceleration alone.
    let all = ArmLimits {
        qddd_max: Some(20_000.0),
        ..motors
    };
    let mut group = c.benchmark_group("plan/fastest-move");
    group.sample_size(10);
    for (name, a, limits) in [
        ("common", Accelerations::Common, all),
        ("per-leg", Accelerations::PerLeg, all),
        ("common-arms", Accelerations::Common, arms),
        ("per-leg-arms", Accelerations::PerLeg, arms),
    ] {
        group.bench_function(format!("{name}/f64"), |b| {
            b.iter(|| fastest_move(&robot, black_box(&gate), &spec, &limits, None, a).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, optimal);
criterion_main!(benches);
