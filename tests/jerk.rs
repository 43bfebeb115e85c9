//! The arms' angular jerk: analytic (third derivative of the inverse
//! kinematics) against third differences of the sampled angles, and the
//! plan's Cartesian jerk against differences of its acceleration.

use nalgebra::Vector4;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::{GateLegs, GateMove, GatePlan, GateSpec, Law, LegSpec, Robot};
use rrss_tests::{cases, Rng};

/// A random gate plan the default robot follows, every law, a turn.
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
        let legs = GateLegs::plan(&gate, &spec).unwrap();
        let plan = GatePlan::new(legs, rng.range(legs.k_mix_min(), 1.0)).unwrap();
        let ok = (0..=100).all(|i| {
            let s = plan.state(plan.duration() * i as f64 / 100.0);
            robot
                .joint_state(&s.pose, &s.velocity, &s.acceleration)
                .is_ok()
        });
        if ok {
            return plan;
        }
    }
}

/// Times at least `gap` (s) from every breakpoint of the plan, where the
/// Cartesian jerk may jump.
fn smooth_time(rng: &mut Rng, plan: &GatePlan<f64>, gap: f64) -> f64 {
    let mut breaks = vec![0.0, plan.duration()];
    plan.for_each_breakpoint(|t| breaks.push(t));
    loop {
        let t = rng.range(0.0, plan.duration());
        if breaks.iter().all(|b| (t - b).abs() > gap) {
            return t;
        }
    }
}

/// The third derivative at `t` of `f` (arm angles along a path), from
/// central third differences at steps `h` and `h / 2` (O(h^2) each),
/// extrapolated to O(h^4); `None` where `f` is.
fn third_derivative(
    f: impl Fn(f64) -> Option<Vector4<f64>>,
    t: f64,
    h: f64,
) -> Option<Vector4<f64>> {
    let third = |h: f64| -> Option<Vector4<f64>> {
        Some(
            (f(t + 2.0 * h)? - f(t + h)? * 2.0 + f(t - h)? * 2.0 - f(t - 2.0 * h)?)
                / (2.0 * h * h * h),
        )
    };
    Some((third(h / 2.0)? * 4.0 - third(h)?) / 3.0)
}

#[test]
fn analytic_arm_jerk_agrees_with_third_differences_of_the_angles() {
    let robot = Robot::default();
    let mut rng = Rng::new(91);
    for _ in 0..cases(100_000) / 500 {
        let plan = random_plan(&mut rng, &robot);
        for _ in 0..10 {
            let h = 2e-4;
            let t = smooth_time(&mut rng, &plan, 6.0 * h);
            let s = plan.state(t);
            let (j, qddd) = robot
                .joint_jerk(&s.pose, &s.velocity, &s.acceleration, &plan.jerk(t))
                .unwrap();
            let fd = third_derivative(|t| robot.inverse(&plan.pose(t)).ok(), t, h).unwrap();
            // Relative to the move's jerk scale at this instant.
            let scale = qddd.amax().max(j.qdd.amax() / plan.duration());
            assert!(
                (fd - qddd).amax() <= 1e-4 * scale,
                "t = {t}: analytic {qddd:?}, differences {fd:?}"
            );
        }
    }
}

#[test]
fn the_plans_jerk_is_the_derivative_of_its_acceleration() {
    let robot = Robot::default();
    let mut rng = Rng::new(92);
    for _ in 0..200 {
        let plan = random_plan(&mut rng, &robot);
        let h = 1e-6;
        let t = smooth_time(&mut rng, &plan, 10.0 * h);
        let fd = (plan.state(t + h).acceleration - plan.state(t - h).acceleration) / (2.0 * h);
        let jerk = plan.jerk(t);
        assert!(
            (fd - jerk).amax() <= 1e-5 * (1.0 + jerk.amax()),
            "{fd:?} vs {jerk:?}"
        );
    }
    // At rest, before the start and after the end: zero.
    let plan = random_plan(&mut rng, &robot);
    assert_eq!(plan.jerk(plan.duration()), Vector4::zeros());
    assert_eq!(plan.jerk(-1.0), Vector4::zeros());
}

#[test]
fn the_arm_jerk_of_a_rest_state_is_zero_and_errors_name_the_jerk() {
    let robot = Robot::default();
    let x = Vector4::new(0.01, -0.02, -0.45, 0.05);
    let z = Vector4::zeros();
    let (_, qddd) = robot.joint_jerk(&x, &z, &z, &z).unwrap();
    assert_eq!(qddd, Vector4::zeros());
    let bad = Vector4::new(0.0, f64::NAN, 0.0, 0.0);
    let e = robot.joint_jerk(&x, &z, &z, &bad).unwrap_err();
    assert!(e.to_string().contains("jerk"), "{e}");
}

/// The arm jerk of arbitrary states, not only those of a plan: along the
/// cubic `x(t) = x + xd t + xdd t^2 / 2 + xddd t^3 / 6` through a random
/// pose of the workspace, with fast turns (up to 10 rad/s, 300 rad/s^2,
/// 2e4 rad/s^3 about z, where every term of the fork's rotation counts),
/// against third differences of the angles the IK gives along it.
#[test]
fn the_arm_jerk_of_any_state_agrees_with_third_differences() {
    let robot = Robot::default();
    let mut rng = Rng::new(93);
    let mut checked = 0;
    while checked < cases(100_000) / 50 {
        let mut v = |a: [f64; 4]| Vector4::from(a.map(|a| rng.range(-a, a)));
        let x = v([0.12, 0.12, 0.03, 0.3]) + Vector4::new(0.0, 0.0, -0.45, 0.0);
        let (xd, xdd) = (v([2.0, 2.0, 1.0, 10.0]), v([50.0, 50.0, 30.0, 300.0]));
        let xddd = v([3e3, 3e3, 2e3, 2e4]);
        let at = |t: f64| x + xd * t + xdd * (t * t / 2.0) + xddd * (t * t * t / 6.0);
        let angles = |t: f64| robot.inverse(&at(t)).ok();
        let (Some(fd), Ok((j, qddd))) = (
            third_derivative(angles, 0.0, 1e-4),
            robot.joint_jerk(&x, &xd, &xdd, &xddd),
        ) else {
            continue;
        };
        let scale = qddd.amax().max(j.qdd.amax() * 100.0);
        assert!(
            (fd - qddd).amax() <= 1e-5 * scale,
            "x {x:?} xd {xd:?} xdd {xdd:?} xddd {xddd:?}: analytic {qddd:?}, differences {fd:?}"
        );
        checked += 1;
    }
}
