//! Kinematics against an independent closure computation, finite
//! differences, round trips and every error path.

use nalgebra::{Matrix4, Vector3, Vector4};
use rrss_core::{Branch, Error, ForwardOptions, Geometry, Param, Real, Robot, RobotLimits};
use rrss_tests::{cases, Rng};

/// Random poses in a box around the default workspace; the code's own
/// reachability check (inverse kinematics with the parallel-singularity
/// margin) decides which are kept.
fn random_reachable(rng: &mut Rng, robot: &Robot<f64>) -> (Vector4<f64>, Vector4<f64>) {
    loop {
        let x = Vector4::new(
            rng.range(-0.35, 0.35),
            rng.range(-0.35, 0.35),
            rng.range(-0.70, -0.25),
            rng.range(-0.5, 0.5),
        );
        if let Ok(q) = robot.inverse_checked(&x) {
            return (x, q);
        }
    }
}

/// The default geometry with other limits.
fn with_limits(limits: RobotLimits<f64>) -> Robot<f64> {
    Robot::try_new(Geometry::default(), limits).unwrap()
}

/// The closure residual |a_i + l1 u_i - (r + p_i)| - l2 of eq. (1), with
/// every vector built here from the paper's definitions.
fn closure_residuals(g: &Geometry<f64>, x: &Vector4<f64>, q: &Vector4<f64>) -> [f64; 4] {
    let mut out = [0.0; 4];
    for i in 0..4 {
        let gamma = i as f64 * std::f64::consts::FRAC_PI_2;
        let eps = (i % 2) as f64;
        let a = Vector3::new((gamma + g.zeta3).cos(), (gamma + g.zeta3).sin(), 0.0) * g.r1;
        let beta = (i as f64 - eps) * std::f64::consts::FRAC_PI_2 + eps * g.zeta1 + g.zeta2 + x.w;
        let p = Vector3::new(beta.cos(), beta.sin(), 0.0) * g.r2;
        let (c, s) = ((x.w + gamma).cos(), (x.w + gamma).sin());
        let u = Vector3::new(c * q[i].cos(), s * q[i].cos(), -q[i].sin());
        let elbow = a + u * g.l1;
        let platform_joint = x.xyz() + p;
        out[i] = (platform_joint - elbow).norm() - g.l2;
    }
    out
}

#[test]
fn inverse_solutions_close_every_chain() {
    let robot = Robot::default();
    let g = *robot.geometry();
    let mut rng = Rng::new(11);
    for _ in 0..cases(100_000) / 10 {
        let (x, q) = random_reachable(&mut rng, &robot);
        for r in closure_residuals(&g, &x, &q) {
            assert!(r.abs() < 1e-12, "closure residual {r} at {x:?}");
        }
    }
}

/// A seed near `x`, as a controller has from its previous cycle: up to
/// 5 mm and 0.05 rad away.
fn nearby(rng: &mut Rng, x: &Vector4<f64>) -> Vector4<f64> {
    x + Vector4::new(
        rng.range(-5e-3, 5e-3),
        rng.range(-5e-3, 5e-3),
        rng.range(-5e-3, 5e-3),
        rng.range(-0.05, 0.05),
    )
}

#[test]
fn forward_of_inverse_is_identity_f64() {
    let robot = Robot::default();
    let mut rng = Rng::new(12);
    let n = cases(100_000);
    let mut other_modes = 0;
    for _ in 0..n {
        let (x, q) = random_reachable(&mut rng, &robot);
        // Seeded near the pose (the servo-cycle use): always this pose.
        let seeded = ForwardOptions {
            seed: Some(nearby(&mut rng, &x)),
            ..ForwardOptions::default()
        };
        let back = robot.forward(&q, &seeded).unwrap();
        let err = back - x;
        assert!(
            err.xyz().amax() < 1e-10 && err.w.abs() < 1e-10,
            "seeded FK(IK({x:?})) off by {err:?}"
        );
        // Default seeds: this pose, or -- the arm angles of this robot can
        // close at more than one pose -- another exact solution that lies
        // nearer theta = 0, as documented.
        let back = robot
            .forward(&q, &ForwardOptions::default())
            .unwrap_or_else(|e| panic!("FK(IK({x:?})): {e}"));
        let err = back - x;
        if err.xyz().amax() >= 1e-10 || err.w.abs() >= 1e-10 {
            let q_back = robot.inverse(&back).unwrap();
            assert!(
                (q_back - q).amax() < 1e-10,
                "FK(IK({x:?})) = {back:?} is no solution"
            );
            assert!(
                back.w.abs() < x.w.abs() && x.w.abs() > 0.3,
                "FK(IK({x:?})) = {back:?} not the nearest theta = 0"
            );
            other_modes += 1;
        }
    }
    // The other assembly modes need |theta| > 0.3 rad and are rare.
    assert!(
        other_modes * 100 < n,
        "{other_modes} of {n} poses returned another assembly mode"
    );
}

#[test]
fn forward_of_inverse_is_identity_f32() {
    let robot64 = Robot::default();
    let robot = Robot::<f32>::default();
    let mut rng = Rng::new(13);
    for _ in 0..cases(100_000) {
        let (x, _) = random_reachable(&mut rng, &robot64);
        let x32 = x.cast::<f32>();
        // Poses the f32 model also reaches (it may round across a limit).
        let Ok(q) = robot.inverse(&x32) else { continue };
        let seed = Some(nearby(&mut rng, &x).cast::<f32>());
        let back = robot
            .forward(
                &q,
                &ForwardOptions {
                    seed,
                    ..ForwardOptions::default()
                },
            )
            .unwrap();
        assert!((back - x32).amax() < 1e-4, "f32 FK(IK({x:?})) = {back:?}");
    }
}

/// Central differences of the inverse kinematics with step h.
fn fd_jacobian(robot: &Robot<f64>, x: &Vector4<f64>, h: f64) -> Matrix4<f64> {
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let mut e = Vector4::zeros();
        e[k] = h;
        let d = (robot.inverse(&(x + e)).unwrap() - robot.inverse(&(x - e)).unwrap()) / (2.0 * h);
        j.set_column(k, &d);
    }
    j
}

#[test]
fn jacobian_matches_finite_differences() {
    // Central differences err by O(h^2): halving h must shrink the gap to
    // the analytic J about fourfold until rounding (~1e-16/h) takes over,
    // so at h = 1e-5 the gap is below 1e-8 and the h/2 gap is smaller still.
    let robot = Robot::default();
    let mut rng = Rng::new(21);
    for _ in 0..500 {
        let (x, _) = random_reachable(&mut rng, &robot);
        let j = robot.jacobian(&x).unwrap();
        let scale = j.amax().max(1.0);
        let (f1, f2) = (fd_jacobian(&robot, &x, 1e-4), fd_jacobian(&robot, &x, 5e-5));
        let (e1, e2) = ((f1 - j).amax() / scale, (f2 - j).amax() / scale);
        assert!(e1 < 1e-5 && e2 < 1e-5, "J off: {e1} {e2}");
        assert!(
            e2 < e1 * 0.5 || e2 < 1e-9,
            "no O(h^2) convergence: {e1} {e2}"
        );
        // Richardson extrapolation cancels the h^2 term: what is left is
        // O(h^4) plus rounding, far below the raw differences.
        let rich = (f2 * 4.0 - f1) / 3.0;
        assert!(
            (rich - j).amax() / scale < 1e-8,
            "Richardson J off: {}",
            (rich - j).amax()
        );
        // joint_state's velocity is J x'.
        let xd = Vector4::new(
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-5.0, 5.0),
        );
        let js = robot.joint_state(&x, &xd, &Vector4::zeros()).unwrap();
        assert!((js.qd - j * xd).amax() < 1e-12 * (1.0 + js.qd.amax()));
    }
}

#[test]
fn acceleration_map_matches_second_differences() {
    // Along x(t) = x + xd t + xdd t^2/2 the second central difference of
    // IK gives alpha'' with an O(h^2) error; try two steps, as above.
    let robot = Robot::default();
    let mut rng = Rng::new(22);
    for _ in 0..500 {
        let (x, q) = random_reachable(&mut rng, &robot);
        let wide = with_limits(RobotLimits {
            alpha_min: -3.2,
            alpha_max: 3.2,
            ..RobotLimits::default()
        });
        let xd = Vector4::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-6.0, 6.0),
        );
        let xdd = Vector4::new(
            rng.range(-30.0, 30.0),
            rng.range(-30.0, 30.0),
            rng.range(-30.0, 30.0),
            rng.range(-60.0, 60.0),
        );
        let js = robot.joint_state(&x, &xd, &xdd).unwrap();
        let at = |t: f64| wide.inverse(&(x + xd * t + xdd * (t * t / 2.0))).unwrap();
        let fd = |h: f64| (at(h) - q * 2.0 + at(-h)) / (h * h);
        let scale = js.qdd.amax().max(1.0);
        let (d1, d2) = (fd(2e-4), fd(1e-4));
        let (e1, e2) = ((d1 - js.qdd).amax() / scale, (d2 - js.qdd).amax() / scale);
        assert!(
            e2 < e1 * 0.5 || e2 < 1e-6,
            "no O(h^2) convergence: {e1} {e2}"
        );
        let rich = (d2 * 4.0 - d1) / 3.0;
        assert!(
            (rich - js.qdd).amax() / scale < 1e-6,
            "Richardson qdd off: {e1} {e2}"
        );
        // The velocity-product term f(x') alone: qdd - J xdd.
        let f = js.qdd - robot.jacobian(&x).unwrap() * xdd;
        let f_fd = rich - robot.jacobian(&x).unwrap() * xdd;
        assert!((f - f_fd).amax() < 1e-6 * scale);
    }
}

#[test]
fn elbow_out_points_outward_and_down() {
    let robot = Robot::<f64>::default();
    let q = robot.inverse(&Vector4::new(0.0, 0.0, -0.45, 0.0)).unwrap();
    assert!(q.iter().all(|a| a.cos() > 0.0 && *a > 0.0));
    let inner = with_limits(RobotLimits {
        branch: Branch::ElbowIn,
        alpha_min: -3.2,
        alpha_max: 3.2,
        ..RobotLimits::default()
    });
    let x = Vector4::new(0.02, -0.01, -0.45, 0.1);
    let qi = inner.inverse(&x).unwrap();
    assert!((qi - robot.inverse(&x).unwrap()).amin() > 0.1);
    for r in closure_residuals(inner.geometry(), &x, &qi) {
        assert!(r.abs() < 1e-12);
    }
}

#[test]
fn conditioning_agrees_with_eigenvalues() {
    let robot = Robot::<f64>::default();
    let x = Vector4::new(0.05, 0.02, -0.43, 0.2);
    let c = robot.conditioning(&x).unwrap();
    let mut j = robot.jacobian(&x).unwrap();
    for i in 0..4 {
        j[(i, 3)] /= robot.geometry().r2;
    }
    let eig = (j.transpose() * j).symmetric_eigenvalues();
    let cond = (eig.max() / eig.min()).sqrt();
    assert!((c.condition - cond).abs() < 1e-8 * cond);
    assert!(c.transmission.iter().all(|t| *t > 0.1 && *t <= 1.0));
    assert!(c.parallel > 0.0 && c.parallel <= 1.0);
}

#[test]
fn errors_name_the_chain_and_reason() {
    let robot = Robot::default();
    let nan = Vector4::new(f64::NAN, 0.0, -0.45, 0.0);
    assert_eq!(
        robot.inverse(&nan),
        Err(Error::NonFinite {
            param: Param::new("pose")
        })
    );
    assert_eq!(
        robot.joint_state(
            &Vector4::new(0.0, 0.0, -0.45, 0.0),
            &Vector4::new(0.0, f64::INFINITY, 0.0, 0.0),
            &Vector4::zeros()
        ),
        Err(Error::NonFinite {
            param: Param::new("velocity")
        })
    );
    // Far below: chain out of reach.
    assert!(matches!(
        robot.inverse(&Vector4::new(0.0, 0.0, -2.0, 0.0)),
        Err(Error::Unreachable { chain: 1 })
    ));
    // Walking outward along +x (joint limits opened) the transmission of
    // some chain falls to the margin before the pose becomes unreachable:
    // the first error is serial.
    let wide = with_limits(RobotLimits {
        alpha_min: -3.2,
        alpha_max: 3.2,
        ..RobotLimits::default()
    });
    let mut first = None;
    for i in 0..10_000 {
        let x = Vector4::new(i as f64 * 1e-4, 0.0, -0.45, 0.0);
        if let Err(e) = wide.inverse(&x) {
            first = Some(e);
            break;
        }
    }
    assert!(
        matches!(first, Some(Error::SerialSingularity { .. })),
        "{first:?}"
    );
    // Narrow joint limits.
    let narrow = with_limits(RobotLimits {
        alpha_max: 0.1,
        ..RobotLimits::default()
    });
    assert!(matches!(
        narrow.inverse(&Vector4::new(0.0, 0.0, -0.45, 0.0)),
        Err(Error::JointLimit { chain: 1 })
    ));
    // A parallel-singularity margin no pose meets.
    let strict = with_limits(RobotLimits {
        min_parallel: 0.99,
        ..RobotLimits::default()
    });
    let x = Vector4::new(0.0, 0.0, -0.45, 0.0);
    assert_eq!(
        strict.joint_state(&x, &Vector4::zeros(), &Vector4::zeros()),
        Err(Error::ParallelSingularity)
    );
    assert!(Error::SerialSingularity { chain: 3 }
        .to_string()
        .contains("chain 3"));
    // Forward kinematics: angles no pose closes.
    assert!(robot
        .forward(
            &Vector4::new(1.5, -1.5, 1.5, -1.5),
            &ForwardOptions::default()
        )
        .is_err());
    assert_eq!(
        robot.forward(
            &Vector4::new(f64::NAN, 0.0, 0.0, 0.0),
            &ForwardOptions::default()
        ),
        Err(Error::NonFinite {
            param: Param::new("alpha")
        })
    );
}

#[test]
fn geometry_validation_names_the_parameter() {
    let g = Geometry::<f64>::default();
    let lim = RobotLimits::default();
    let bad = [
        (Geometry { r1: -0.1, ..g }, "r1"),
        (Geometry { l2: f64::NAN, ..g }, "l2"),
        (Geometry { zeta1: 1.0, ..g }, "zeta1"),
        (Geometry { zeta2: 2.0, ..g }, "zeta2"),
        (Geometry { l2: 0.1, ..g }, "l2"),
    ];
    for (geom, name) in bad {
        let e = Robot::try_new(geom, lim).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let e = Robot::try_new(
        g,
        RobotLimits {
            alpha_min: 1.0,
            alpha_max: 0.0,
            ..lim
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("alpha_max"));
    let e = Robot::try_new(
        g,
        RobotLimits {
            work_plane_z: 0.3,
            ..lim
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("work_plane_z"));
}

fn generic_ik<T: Real>() -> Vector4<T> {
    let robot = Robot::<T>::default();
    robot
        .inverse(&Vector4::new(
            nalgebra::convert(0.03),
            T::zero(),
            nalgebra::convert(-0.44),
            T::zero(),
        ))
        .unwrap()
}

#[test]
fn f32_and_f64_agree() {
    let (a, b) = (generic_ik::<f64>(), generic_ik::<f32>());
    assert!((a - b.cast::<f64>()).amax() < 1e-5);
}
