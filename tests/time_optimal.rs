//! The time-optimal bound of a plan's path: never above the plan's own
//! time on the same path, its timing within every limit on a ten times
//! finer resampling, from rest to rest on the path's ends.

use nalgebra::Vector4;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::plan::time_optimal::{time_optimal, Node, DEFAULT_NODES};
use rrss_core::{
    arm_peaks, ArmLimits, GateLegs, GateMove, GatePlan, GateSpec, Law, LegSpec, Robot,
};
use rrss_tests::{cases, Rng};

/// A random gate plan the default robot can follow: random ends, turn,
/// lift, laws and accelerations per leg, k_mix.
fn random_plan(rng: &mut Rng, robot: &Robot<f64>) -> GatePlan<f64> {
    loop {
        let z = -0.45 + rng.range(-0.03, 0.03);
        let pose = |rng: &mut Rng| {
            Vector4::new(
                rng.range(-0.15, 0.15),
                rng.range(-0.15, 0.15),
                z,
                rng.range(-0.1, 0.1),
            )
        };
        let (pick, place) = (pose(rng), pose(rng));
        let gate = GateMove {
            pick,
            place,
            lift: rng.range(0.005, 0.05),
        };
        let leg = |rng: &mut Rng| LegSpec {
            law: Law::from_name(LAW_NAMES[(rng.unit() * 7.0) as usize]).unwrap(),
            a_max: rng.range(5.0, 40.0),
            v_max: None,
        };
        let spec = GateSpec {
            lift: leg(rng),
            traverse: leg(rng),
            descent: leg(rng),
            rotation_a_max: rng.range(20.0, 200.0),
            rotation_v_max: None,
        };
        let Ok(legs) = GateLegs::plan(&gate, &spec) else {
            continue;
        };
        let plan = GatePlan::new(legs, rng.range(legs.k_mix_min(), 1.0)).unwrap();
        if arm_peaks(robot, &plan).is_ok() {
            return plan;
        }
    }
}

/// Largest |qd|, |qdd| and |motor torque| of a trajectory sampled at `m`
/// even times, and its end states.
fn resampled<P: rrss_core::Trajectory<f64>>(robot: &Robot<f64>, path: &P, m: usize) -> [f64; 3] {
    let mut out = [0.0f64; 3];
    for i in 0..=m {
        let t = path.duration() * i as f64 / m as f64;
        let s = path.state(t);
        let (j, tau) = robot
            .joint_state_and_torques(&s.pose, &s.velocity, &s.acceleration)
            .unwrap();
        out[0] = out[0].max(j.qd.amax());
        out[1] = out[1].max(j.qdd.amax());
        out[2] = out[2].max(tau.motor.amax());
    }
    out
}

#[test]
fn the_bound_is_below_every_plan_and_its_timing_keeps_the_limits() {
    let robot = Robot::default();
    let mut rng = Rng::new(101);
    let mut nodes = vec![Node::default(); DEFAULT_NODES];
    for case in 0..cases(100_000) / 5000 {
        let plan = random_plan(&mut rng, &robot);
        let p = arm_peaks(&robot, &plan).unwrap();
        // Limits the plan keeps (some with a torque limit it reaches).
        let torque = p.torque.unwrap().value;
        let limits = ArmLimits {
            qd_max: p.qd * rng.range(1.01, 1.5),
            qdd_max: p.qdd * rng.range(1.01, 1.5),
            qddd_max: None,
            torque_max: (rng.unit() < 0.5).then(|| torque * rng.range(1.01, 1.2)),
        };
        let bound = time_optimal(&robot, &plan, &limits, &mut nodes).unwrap_or_else(|e| {
            panic!(
                "case {case}: {e}: k {} T {:?} limits {limits:?} peaks {p:?}",
                plan.k_mix(),
                plan.legs().durations()
            )
        });
        assert!(
            bound.duration() <= plan.duration() * (1.0 + 1e-9),
            "case {case}: bound {} above the plan's {}",
            bound.duration(),
            plan.duration()
        );
        // From rest at the pick to rest at the place.
        let (start, end) = (bound.state(0.0), bound.state(bound.duration()));
        assert_eq!(start.pose, plan.legs().gate.pick);
        assert!((end.pose - plan.legs().gate.place).amax() < 1e-12);
        assert_eq!(
            (start.velocity, end.velocity),
            (Vector4::zeros(), Vector4::zeros())
        );
        // Every limit on a ten times finer resampling, within 0.5 %.
        let [qd, qdd, tau] = resampled(&robot, &bound, 10 * DEFAULT_NODES);
        assert!(
            qd <= limits.qd_max * 1.005,
            "case {case}: qd {qd} > {}",
            limits.qd_max
        );
        assert!(
            qdd <= limits.qdd_max * 1.005,
            "case {case}: qdd {qdd} > {}",
            limits.qdd_max
        );
        if let Some(t) = limits.torque_max {
            assert!(tau <= t * 1.005, "case {case}: torque {tau} > {t}");
        }
        // And it is the bound: some limit is reached.
        let used = (qd / limits.qd_max)
            .max(qdd / limits.qdd_max)
            .max(limits.torque_max.map_or(0.0, |t| tau / t));
        assert!(used > 0.99, "case {case}: no limit reached ({used})");
    }
}

#[test]
fn a_sharp_corner_is_a_stop() {
    // The unblended gate turns by a right angle at the top of the lift:
    // the time-optimal timing passes it at rest.
    let robot = Robot::default();
    let gate = GateMove::standard(-0.45);
    let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let plan = GatePlan::new(legs, 1.0).unwrap();
    let mut nodes = vec![Node::default(); DEFAULT_NODES];
    let bound = time_optimal(&robot, &plan, &ArmLimits::default(), &mut nodes).unwrap();
    let corner: f64 = legs.durations()[0];
    let at_corner = bound
        .nodes()
        .iter()
        .filter(|n| (n.tau - corner).abs() < 1e-5)
        .map(|n| n.x)
        .fold(0.0f64, f64::max);
    assert_eq!(at_corner, 0.0);
    assert!(bound.duration() < plan.duration());
}

#[test]
fn a_torque_limit_below_the_weight_is_infeasible() {
    let robot = Robot::default();
    let gate = GateMove::standard(-0.45);
    let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let mut nodes = vec![Node::default(); 200];
    let limits = ArmLimits {
        torque_max: Some(0.01),
        ..ArmLimits::default()
    };
    let e = time_optimal(&robot, &plan, &limits, &mut nodes).unwrap_err();
    assert_eq!(e.limit(), Some(rrss_core::Limit::MotorTorque), "{e}");
    let e = time_optimal(&robot, &plan, &ArmLimits::default(), &mut nodes[..5]).unwrap_err();
    assert!(matches!(e, rrss_core::Error::BufferTooSmall { .. }), "{e}");
}

/// At its node times the bound is at its nodes' poses: the plan's pose at
/// each node's plan time (an exact root of the arc length is kept).
#[test]
fn at_its_node_times_the_bound_is_at_its_nodes() {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let mut nodes = vec![Node::default(); DEFAULT_NODES];
    for k in [0.5, 0.78, 1.0] {
        let plan = GatePlan::new(legs, k).unwrap();
        let bound = time_optimal(&robot, &plan, &ArmLimits::default(), &mut nodes).unwrap();
        for n in bound.nodes() {
            let err = (bound.state(n.t).pose - plan.pose(n.tau)).amax();
            assert!(err < 1e-9, "k_mix {k}, node at t = {}: {err} m", n.t);
        }
    }
}
