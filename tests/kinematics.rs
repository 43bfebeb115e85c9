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

/// A random valid robot of any size (1 mm to 1 km arms) with a work plane
/// one rod length down.
fn random_robot(rng: &mut Rng) -> Robot<f64> {
    loop {
        let l1 = rng.log_range(1e-3, 1e3);
        let g = Geometry {
            r1: l1 * rng.range(0.3, 1.5),
            r2: l1 * rng.range(0.1, 0.8),
            l1,
            l2: l1 * rng.range(1.5, 3.5),
            zeta1: rng.range(1.7, 2.6),
            zeta2: rng.range(-0.5, 0.5),
            zeta3: rng.range(-0.5, 0.5),
        };
        let limits = RobotLimits {
            work_plane_z: -g.l2,
            ..RobotLimits::default()
        };
        if let Ok(robot) = Robot::try_new(g, limits) {
            return robot;
        }
    }
}

#[test]
fn forward_kinematics_solves_random_robots_nearest_theta_zero() {
    // Random robots and reachable, well-conditioned poses with
    // |theta| < 0.9 rad: the default seeds find this pose or another
    // assembly mode of the same angles nearer theta = 0; never a failure,
    // never a mode farther out (once -0.607 for a true -0.080), whatever
    // the robot's size (the Newton step was an absolute 0.05 m).
    let mut rng = Rng::new(14);
    let mut solved = 0;
    while solved < cases(100_000) / 2 {
        let robot = random_robot(&mut rng);
        let g = *robot.geometry();
        let x = Vector4::new(
            rng.range(-1.0, 1.0) * g.l1,
            rng.range(-1.0, 1.0) * g.l1,
            -rng.range(0.5, 1.3) * g.l2,
            rng.range(-0.9, 0.9),
        );
        let well = robot.conditioning(&x).is_ok_and(|c| c.condition < 50.0);
        if !well || robot.inverse_checked(&x).is_err() {
            continue;
        }
        solved += 1;
        let q = robot.inverse(&x).unwrap();
        let back = robot
            .forward(&q, &ForwardOptions::default())
            .unwrap_or_else(|e| panic!("{g:?}: FK(IK({x:?})): {e}"));
        let q_back = robot.inverse(&back).unwrap();
        assert!(
            (q_back - q).amax() <= 100.0 * f64::EPSILON,
            "{g:?}: {back:?} gives {q_back:?}, not {q:?}"
        );
        assert!(
            back.w.abs() <= x.w.abs() + 1e-9,
            "{g:?}: FK(IK({x:?})) = {back:?}, farther from theta = 0"
        );
    }
}

#[test]
fn forward_kinematics_keeps_the_callers_tolerance() {
    // The answer is checked against the tolerance itself (it once used
    // its square root, so angles could be 10x the tolerance off).
    let robot = Robot::default();
    let mut rng = Rng::new(15);
    for _ in 0..cases(100_000) / 10 {
        let (x, q) = random_reachable(&mut rng, &robot);
        let tolerance = rng.log_range(1e-13, 1e-3);
        let options = ForwardOptions {
            tolerance,
            seed: (rng.unit() < 0.5).then(|| nearby(&mut rng, &x)),
            ..ForwardOptions::default()
        };
        if let Ok(back) = robot.forward(&q, &options) {
            let off = (robot.inverse(&back).unwrap() - q).amax();
            assert!(off <= tolerance, "angles off by {off} > {tolerance}");
        }
    }
}

/// Central differences of the inverse kinematics with step h (without
/// joint limits: a pose at a limit has neighbours beyond it).
fn fd_jacobian(robot: &Robot<f64>, x: &Vector4<f64>, h: f64) -> Matrix4<f64> {
    let wide = Robot::try_new(
        *robot.geometry(),
        RobotLimits {
            alpha_min: -3.2,
            alpha_max: 3.2,
            ..*robot.limits()
        },
    )
    .unwrap();
    let mut j = Matrix4::zeros();
    for k in 0..4 {
        let mut e = Vector4::zeros();
        e[k] = h;
        let d = (wide.inverse(&(x + e)).unwrap() - wide.inverse(&(x - e)).unwrap()) / (2.0 * h);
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
        // (Below 1e-4: next to the transmission margin, at an index of
        // 0.19, J's third derivatives leave 3.5e-5 at h = 1e-4.)
        assert!(e1 < 1e-4 && e2 < 1e-4, "J off: {e1} {e2} at {x:?}");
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
        // Richardson extrapolation cancels the h^2 term: what is left is
        // O(h^4) plus rounding, below 1e-6 or at most 1/20 of the raw
        // difference (next to the transmission margin qdd reaches 9e3
        // rad/s^2 and its higher derivatives leave 2e-6 at h = 1e-4).
        let rich = (d2 * 4.0 - d1) / 3.0;
        let er = (rich - js.qdd).amax() / scale;
        assert!(
            er < 1e-6 || er < e2 / 20.0,
            "Richardson qdd off: {er} ({e1} {e2}) at {x:?}"
        );
        // The velocity-product term f(x') alone: qdd - J xdd.
        let f = js.qdd - robot.jacobian(&x).unwrap() * xdd;
        let f_fd = rich - robot.jacobian(&x).unwrap() * xdd;
        assert!((f - f_fd).amax() < (1e-6f64).max(e2 / 20.0) * scale);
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

/// The inverse kinematics tells a non-finite pose apart only where a
/// check fails (its hot path has no finite check of its own): every pose
/// with a NaN or infinite coordinate must still be named as such, in
/// every combination and at poses where a fork direction is exactly 0
/// (theta = 0: inf * 0 = NaN), and a huge finite position (whose squares
/// overflow in f32) must be out of reach, not non-finite.
fn non_finite_poses_are_named<T: rrss_core::Real + From<f32>>() {
    let robot = Robot::<T>::default();
    let t = |x: f32| -> T { x.into() };
    let bases = [[0.0, 0.0, -0.45, 0.0], [0.05, -0.03, -0.5, 0.3]];
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    let pose_error = Err(Error::NonFinite {
        param: Param::new("pose"),
    });
    for base in bases {
        // Every nonempty set of components, each bad in every way.
        for mask in 1u32..16 {
            let slots: Vec<usize> = (0..4).filter(|i| mask & (1 << i) != 0).collect();
            for choice in 0..3usize.pow(slots.len() as u32) {
                let mut x = base;
                let mut c = choice;
                for &i in &slots {
                    x[i] = bad[c % 3];
                    c /= 3;
                }
                let pose = Vector4::new(t(x[0]), t(x[1]), t(x[2]), t(x[3]));
                assert_eq!(robot.inverse(&pose), pose_error, "{x:?}");
            }
        }
        for i in 0..3 {
            let mut x = base;
            x[i] = 1e30;
            let pose = Vector4::new(t(x[0]), t(x[1]), t(x[2]), t(x[3]));
            let got = robot.inverse(&pose);
            assert!(
                matches!(got, Err(Error::Unreachable { .. })),
                "{x:?}: {got:?}"
            );
        }
    }
}

#[test]
fn non_finite_poses_are_named_in_f64_and_f32() {
    non_finite_poses_are_named::<f64>();
    non_finite_poses_are_named::<f32>();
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
        // Tiny but positive: once a panic inside the SVD of `conditioning`.
        (Geometry { r2: 1e-310, ..g }, "r2"),
        (Geometry { r2: 1e-9, ..g }, "r2"),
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

#[test]
fn tiny_dimensions_are_refused_in_f32_too() {
    let g = Geometry::<f32> {
        r2: 1e-40,
        ..Geometry::default()
    };
    let e = Robot::try_new(g, RobotLimits::default()).unwrap_err();
    assert!(e.to_string().contains("r2"), "{e}");
}

#[test]
fn conditioning_is_finite_or_an_error_on_random_robots() {
    // Random valid geometries and poses, reachable or not: never a panic,
    // and every Ok condition number finite and >= 1.
    let mut rng = Rng::new(17);
    let mut ok = 0;
    for _ in 0..cases(100_000) / 10 {
        let l1 = rng.log_range(1e-3, 1e3);
        let g = Geometry {
            r1: l1 * rng.log_range(1e-3, 3.0),
            r2: l1 * rng.log_range(1e-4, 2.0),
            l1,
            l2: l1 * rng.range(1.01, 5.0),
            zeta1: rng.range(1.6, 3.1),
            zeta2: rng.range(-1.5, 1.5),
            zeta3: rng.range(-1.5, 1.5),
        };
        let Ok(robot) = Robot::try_new(
            g,
            RobotLimits {
                work_plane_z: -l1,
                ..RobotLimits::default()
            },
        ) else {
            continue;
        };
        let x = Vector4::new(
            rng.range(-1.0, 1.0) * l1,
            rng.range(-1.0, 1.0) * l1,
            -rng.range(0.1, 2.0) * g.l2,
            rng.range(-1.0, 1.0),
        );
        if let Ok(c) = robot.conditioning(&x) {
            assert!(
                c.condition.is_finite() && c.condition >= 1.0 - 1e-12,
                "{c:?}"
            );
            assert!(c.parallel.is_finite() && c.transmission.iter().all(|t| t.is_finite()));
            ok += 1;
        }
    }
    assert!(ok > 100, "only {ok} conditioned poses");
}

#[test]
fn without_a_transmission_margin_every_ok_state_is_finite() {
    // min_transmission = 0 lets a chain reach its serial singularity, where
    // J and the rates divide by zero. Walk out to the reach boundary by
    // bisection (to the last bit) along random rays: every Ok result is
    // finite, the rest are errors naming a chain.
    let robot = with_limits(RobotLimits {
        min_transmission: 0.0,
        min_parallel: 0.0,
        alpha_min: -3.2,
        alpha_max: 3.2,
        ..RobotLimits::default()
    });
    let mut rng = Rng::new(19);
    let xd = Vector4::new(0.3, -0.2, 0.1, 0.5);
    for _ in 0..cases(100_000) / 100 {
        let (inside, _) = random_reachable(&mut rng, &Robot::default());
        let dir = Vector4::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            0.0,
        );
        let (mut lo, mut hi) = (0.0, 2.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let x = inside + dir * mid;
            match robot.joint_state(&x, &xd, &xd) {
                Ok(j) => {
                    assert!(
                        j.qd.iter().chain(j.qdd.iter()).all(|v| v.is_finite()),
                        "{j:?} at {x:?}"
                    );
                    if let Ok(jac) = robot.jacobian(&x) {
                        assert!(jac.iter().all(|v| v.is_finite()));
                    }
                    lo = mid;
                }
                Err(e) => {
                    assert!(
                        matches!(
                            e,
                            Error::Unreachable { .. }
                                | Error::SerialSingularity { .. }
                                | Error::ParallelSingularity
                                | Error::JointLimit { .. }
                        ),
                        "{e}"
                    );
                    hi = mid;
                }
            }
        }
    }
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

#[test]
fn rates_too_large_for_the_scalar_name_the_input_not_a_singularity() {
    // A theta rate of f64::MAX (issue 19 item 6), and other rates whose
    // arm rates overflow, were reported as serial singularities.
    let robot = Robot::<f64>::default();
    let x = Vector4::new(0.05, -0.02, -0.45, 0.1);
    let (z, m) = (Vector4::zeros(), f64::MAX);
    let named =
        |r: Result<rrss_core::JointState<f64>, Error>| r.unwrap_err().param().unwrap().to_string();
    assert_eq!(
        named(robot.joint_state(&x, &Vector4::new(0.0, 0.0, 0.0, m), &z)),
        "velocity"
    );
    assert_eq!(
        named(robot.joint_state(&x, &Vector4::new(1e300, 0.0, 0.0, 0.0), &z)),
        "velocity"
    );
    assert_eq!(
        named(robot.joint_state(&x, &z, &Vector4::new(0.0, 0.0, -m, 0.0))),
        "acceleration"
    );
    let jerk = |xd, xdd, xddd| {
        robot
            .joint_jerk(&x, &xd, &xdd, &xddd)
            .unwrap_err()
            .param()
            .unwrap()
            .to_string()
    };
    assert_eq!(jerk(z, z, Vector4::new(0.0, 0.0, -m, 0.0)), "jerk");
    assert_eq!(
        jerk(
            Vector4::new(0.3, 0.0, 0.0, 1e3),
            Vector4::new(0.0, 0.0, 0.0, -1e306),
            z
        ),
        "acceleration"
    );
    assert_eq!(jerk(Vector4::new(0.0, 1e110, 0.0, 0.0), z, z), "velocity");
    // f32 overflows far sooner.
    let r32 = Robot::<f32>::default();
    let x32 = x.map(|v| v as f32);
    let e = r32
        .joint_state(&x32, &Vector4::new(0.0, 0.0, 0.0, 1e30), &Vector4::zeros())
        .unwrap_err();
    assert_eq!(e.param().unwrap(), "velocity", "{e}");
    // An exact serial singularity (min_transmission = 0) still is one.
    let open = with_limits(RobotLimits {
        min_transmission: 0.0,
        min_parallel: 0.0,
        alpha_min: -3.2,
        alpha_max: 3.2,
        ..RobotLimits::default()
    });
    let mut rng = Rng::new(77);
    let mut singular = 0;
    for _ in 0..2000 {
        let (inside, _) = random_reachable(&mut rng, &Robot::default());
        let dir = Vector4::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            0.0,
        );
        let (mut lo, mut hi) = (0.0, 2.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            match open.joint_state(&(inside + dir * mid), &Vector4::repeat(0.3), &z) {
                Ok(_) => lo = mid,
                Err(e) => {
                    singular += matches!(e, Error::SerialSingularity { .. }) as usize;
                    assert!(e.param().is_none(), "a pose's error named {e}");
                    hi = mid;
                }
            }
        }
    }
    assert!(singular > 0);
}
