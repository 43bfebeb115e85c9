//! The fastest move: k_mix and the legs' accelerations searched together.
//! Per-leg accelerations beat one common acceleration on the standard
//! move, every result keeps its limits and its clearance on a ten times
//! finer resampling, and the common search finds the best k_mix of a
//! fine scan.

use rrss_core::plan::time_optimal::{Node, DEFAULT_NODES};
use rrss_core::{
    fastest, fastest_move, time_optimal, Accelerations, ArmLimits, Clearance, Error, GateLegs,
    GateMove, GatePlan, GateSpec, Law, Limit, Robot,
};
use rrss_tests::{cases, fine_peaks, Rng};

/// The comparison's limits: the default arm limits, 20,000 rad/s^3 of
/// arm jerk and the default motors' peak torque.
fn limits(robot: &Robot<f64>) -> ArmLimits<f64> {
    ArmLimits {
        qddd_max: Some(20_000.0),
        torque_max: Some(robot.dynamics().motor.peak_torque),
        ..ArmLimits::default()
    }
}

/// 20 mm up (of the 25 mm lift) once 10 mm away from pick and place.
fn clearance(robot: &Robot<f64>) -> Clearance<f64> {
    Clearance {
        z_min: robot.limits().work_plane_z + 0.020,
        radius: 0.010,
    }
}

/// Every limit and the clearance on a ten times finer resampling.
fn assert_keeps(
    robot: &Robot<f64>,
    plan: &GatePlan<f64>,
    limits: &ArmLimits<f64>,
    clearance: Option<&Clearance<f64>>,
) {
    let [qd, qdd, qddd, tau] = fine_peaks(robot, plan);
    let tol = 1.0 + 1e-6;
    assert!(qd <= limits.qd_max * tol, "qd {qd}");
    assert!(qdd <= limits.qdd_max * tol, "qdd {qdd}");
    assert!(qddd <= limits.qddd_max.unwrap() * tol, "qddd {qddd}");
    assert!(tau <= limits.torque_max.unwrap() * tol, "torque {tau}");
    if let Some(cl) = clearance {
        let gate = plan.legs().gate;
        let n = 20_000;
        for i in 0..=n {
            let p = plan.pose(plan.duration() * i as f64 / n as f64);
            let away = |end: nalgebra::Vector4<f64>| (p.xy() - end.xy()).norm() > cl.radius;
            if away(gate.pick) && away(gate.place) {
                assert!(p.z >= cl.z_min - 1e-9, "z {} below {}", p.z, cl.z_min);
            }
        }
    }
}

#[test]
fn per_leg_accelerations_beat_one_on_the_standard_move() {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let limits = limits(&robot);
    let cl = clearance(&robot);
    let mut nodes = vec![Node::default(); DEFAULT_NODES];
    for clearance in [None, Some(&cl)] {
        let search = |a| fastest_move(&robot, &gate, &spec, &limits, clearance, a).unwrap();
        let common = search(Accelerations::Common).fastest;
        let per_leg = search(Accelerations::PerLeg).fastest;
        let (tc, tp) = (common.plan.duration(), per_leg.plan.duration());
        assert!(tp < tc * 0.97, "per leg {tp} s, common {tc} s");
        // The common result keeps one acceleration for all legs.
        let a = common.spec.traverse.a_max;
        assert_eq!((common.spec.lift.a_max, common.spec.descent.a_max), (a, a));
        for f in [&common, &per_leg] {
            assert_keeps(&robot, &f.plan, &limits, clearance);
            // The time-optimal bound of the path is below it.
            let bound = time_optimal(&robot, &f.plan, &limits, &mut nodes).unwrap();
            assert!(bound.duration() < f.plan.duration());
        }
    }
}

#[test]
fn the_common_search_finds_the_best_k_mix_of_a_fine_scan() {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let limits = limits(&robot);
    let cl = clearance(&robot);
    for law in [Law::corrected345(), Law::from_name("cycloidal").unwrap()] {
        let spec = GateSpec::uniform(law, 25.0);
        for clearance in [None, Some(&cl)] {
            let found = fastest_move(
                &robot,
                &gate,
                &spec,
                &limits,
                clearance,
                Accelerations::Common,
            )
            .unwrap()
            .fastest;
            // An independent scan: every k_mix on a grid of 0.005 that
            // keeps the clearance, each scaled by `fastest`.
            let legs = GateLegs::plan(&gate, &spec).unwrap();
            let mut best = f64::INFINITY;
            for i in 0..=200 {
                let k = legs.k_mix_min() + (1.0 - legs.k_mix_min()) * i as f64 / 200.0;
                let plan = GatePlan::new(legs, k).unwrap();
                if clearance
                    .is_some_and(|c| rrss_core::kmix::clearance_z(&plan, c).unwrap() < c.z_min)
                {
                    continue;
                }
                if let Ok(f) = fastest(&robot, &gate, &spec, k, &limits) {
                    best = best.min(f.plan.duration());
                }
            }
            let t = found.plan.duration();
            assert!(
                t <= best * (1.0 + 1e-3),
                "{}: found {t}, scan {best}",
                law.name()
            );
        }
    }
}

/// The searches compare their points with the peaks the limits bound
/// alone; the result is what `fastest` gives at its k_mix, all peaks
/// included. With arm limits only, so that the unlimited jerk and torque
/// are left out of the search and must be filled in for the result.
#[test]
fn a_search_result_is_fastest_at_its_k_mix_with_every_peak() {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    let arms = ArmLimits::default();
    let mut rng = Rng::new(0x5ea7c4);
    for law in [
        Law::corrected345(),
        Law::from_name("modified-sine").unwrap(),
    ] {
        for _ in 0..2 {
            let spec = GateSpec::uniform(law, rng.range(10.0, 40.0));
            let with_jerk = ArmLimits {
                qddd_max: Some(2e4),
                ..arms
            };
            for limits in [arms, with_jerk] {
                let found =
                    fastest_move(&robot, &gate, &spec, &limits, None, Accelerations::Common)
                        .unwrap()
                        .fastest;
                let direct = fastest(&robot, &gate, &spec, found.plan.k_mix(), &limits).unwrap();
                assert_eq!(found, direct, "{}", law.name());
                assert_eq!(
                    found.peaks,
                    rrss_core::arm_peaks(&robot, &found.plan).unwrap()
                );
                assert!(found.peaks.qddd.is_some() && found.peaks.torque.is_some());
                let per_leg =
                    fastest_move(&robot, &gate, &spec, &limits, None, Accelerations::PerLeg)
                        .unwrap()
                        .fastest;
                assert_eq!(
                    per_leg.peaks,
                    rrss_core::arm_peaks(&robot, &per_leg.plan).unwrap()
                );
            }
        }
    }
}

#[test]
fn random_moves_keep_their_limits_and_per_leg_is_never_slower() {
    let robot = Robot::default();
    let mut rng = Rng::new(7);
    let z0 = robot.limits().work_plane_z;
    let limits = limits(&robot);
    let mut done = 0;
    while done < (cases(100_000) / 25_000).max(1) {
        let mut pose = || {
            nalgebra::Vector4::new(
                rng.range(-0.15, 0.15),
                rng.range(-0.15, 0.15),
                z0 + rng.range(-0.02, 0.02),
                rng.range(-0.2, 0.2),
            )
        };
        let gate = GateMove {
            pick: pose(),
            place: pose(),
            lift: 0.04,
        };
        let law = Law::all()[done % 7];
        let spec = GateSpec::uniform(law, 10.0);
        let search = |a| fastest_move(&robot, &gate, &spec, &limits, None, a);
        let (Ok(common), Ok(per_leg)) =
            (search(Accelerations::Common), search(Accelerations::PerLeg))
        else {
            continue;
        };
        assert!(per_leg.fastest.plan.duration() <= common.fastest.plan.duration());
        assert_keeps(&robot, &per_leg.fastest.plan, &limits, None);
        done += 1;
    }
}

#[test]
fn bad_inputs_are_named() {
    let robot = Robot::default();
    let z0 = robot.limits().work_plane_z;
    let gate = GateMove::standard(z0);
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let limits = limits(&robot);
    // A clearance above the lift cannot be kept at any k_mix.
    let high = Clearance {
        z_min: z0 + 0.03,
        radius: 0.01,
    };
    let e = fastest_move(
        &robot,
        &gate,
        &spec,
        &limits,
        Some(&high),
        Accelerations::PerLeg,
    );
    assert_eq!(
        e.unwrap_err(),
        Error::Infeasible {
            limit: Limit::Clearance
        }
    );
    // A cruise does not scale.
    let mut cruise = spec;
    cruise.descent.v_max = Some(1.0);
    let e = fastest_move(&robot, &gate, &cruise, &limits, None, Accelerations::Common).unwrap_err();
    assert_eq!(
        e.param().map(|p| p.to_string()),
        Some("descent.v_max".into())
    );
    // A torque limit below the weight.
    let weak = ArmLimits {
        torque_max: Some(1e-3),
        ..limits
    };
    let e = fastest_move(&robot, &gate, &spec, &weak, None, Accelerations::Common).unwrap_err();
    assert_eq!(e.param().map(|p| p.to_string()), Some("torque_max".into()));
}
