//! The block paths (`Robot::inverse_many`, `Profile::positions`,
//! `GatePlan::poses`, `Setpoints::positions_into`) against the one-at-a-time
//! functions they speed up: the same values bit for bit, the same errors,
//! at the same index.

use nalgebra::Vector4;
use rrss_core::lanes::Fused;
use rrss_core::lanes::BLOCK;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::stream::setpoints::setpoint_at;
use rrss_core::{
    Cycle, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Param, Profile, Real, Robot,
};
use rrss_core::{Setpoint, Setpoints, Trajectory};
use rrss_tests::{cases, standard_legs, Rng};

/// Bitwise equality of two vectors (NaN equal to NaN of the same bits).
fn same<T: Real + Into<f64>>(a: &Vector4<T>, b: &Vector4<T>) -> bool {
    a.iter().zip(b.iter()).all(|(&x, &y)| {
        let (x, y): (f64, f64) = (x.into(), y.into());
        x.to_bits() == y.to_bits()
    })
}

/// Poses around the workspace: mostly reachable, some out of reach, some
/// at the joint limits, a few NaN, and thetas beyond pi/4 (a full turn
/// away from a reachable one), so that blocks mix every path.
fn mixed_poses(rng: &mut Rng, n: usize) -> Vec<Vector4<f64>> {
    (0..n)
        .map(|_| {
            let mut x = Vector4::new(
                rng.range(-0.4, 0.4),
                rng.range(-0.4, 0.4),
                rng.range(-0.75, -0.2),
                rng.range(-0.3, 0.3),
            );
            match (rng.unit() * 40.0) as u32 {
                0 => x[(rng.unit() * 4.0) as usize] = f64::NAN,
                1 => x.w += std::f64::consts::TAU,
                2 => x.w = f64::INFINITY,
                _ => {}
            }
            x
        })
        .collect()
}

/// `inverse_many` of `poses` against `inverse` pose by pose.
fn check_against_inverse<T: Real + Into<f64>>(robot: &Robot<T>, poses: &[Vector4<T>]) {
    let mut q = vec![Vector4::repeat(T::max_value().unwrap()); poses.len()];
    let got = robot.inverse_many(poses, &mut q);
    let first = poses.iter().position(|x| robot.inverse(x).is_err());
    match (got, first) {
        (Ok(()), None) => {}
        (Err((k, e)), Some(first)) => {
            assert_eq!(k, first, "first failing pose");
            assert_eq!(e, robot.inverse(&poses[k]).unwrap_err());
        }
        (got, first) => panic!("inverse_many {got:?}, first failure by inverse {first:?}"),
    }
    let solved = first.unwrap_or(poses.len());
    for (x, q) in poses.iter().zip(&q).take(solved) {
        assert!(same(q, &robot.inverse(x).unwrap()), "{x:?}");
    }
}

#[test]
fn inverse_many_is_inverse_pose_by_pose_bit_for_bit() {
    let robot = Robot::<f64>::default();
    let robot32 = Robot::<f32>::default();
    let mut rng = Rng::new(11);
    let (mut checked, mut solved) = (0, 0);
    while checked < cases(100_000) {
        // Lengths that are not multiples of the block.
        let n = 1 + (rng.unit() * 3.0 * BLOCK as f64) as usize;
        let poses = mixed_poses(&mut rng, n);
        check_against_inverse(&robot, &poses);
        let poses32: Vec<Vector4<f32>> = poses.iter().map(|x| x.cast()).collect();
        check_against_inverse(&robot32, &poses32);
        // The reachable ones alone, so that whole blocks are solved.
        let ok: Vec<_> = poses
            .into_iter()
            .filter(|x| robot.inverse(x).is_ok())
            .collect();
        check_against_inverse(&robot, &ok);
        checked += n;
        solved += ok.len();
    }
    assert!(
        solved > checked / 10,
        "too few reachable poses: {solved} of {checked}"
    );
}

#[test]
fn inverse_many_needs_room_for_every_pose() {
    let robot = Robot::<f64>::default();
    let poses = vec![Vector4::new(0.0, 0.0, -0.45, 0.0); 20];
    let mut q = vec![Vector4::zeros(); 19];
    assert_eq!(
        robot.inverse_many(&poses, &mut q),
        Err((19, Error::BufferTooSmall { needed: 20 }))
    );
    // A longer buffer is fine; its tail is left alone.
    let mut q = vec![Vector4::repeat(7.0); 21];
    robot.inverse_many(&poses, &mut q).unwrap();
    assert_eq!(q[20], Vector4::repeat(7.0));
    assert_eq!(robot.inverse_many(&[], &mut []), Ok(()));
}

#[test]
fn profile_positions_are_position_bit_for_bit() {
    let mut rng = Rng::new(5);
    for name in LAW_NAMES {
        let law = Law::<f64>::from_name(name).unwrap();
        for v_max in [None, Some(1.2)] {
            let p = Profile::from_acceleration(law, 0.3, 25.0, v_max).unwrap();
            let d = p.duration();
            let mut times: Vec<Vec<f64>> = vec![
                // A fixed-period stream over the whole move and past both ends.
                (0..400).map(|i| (i as f64 - 20.0) * d / 360.0).collect(),
                // Every segment start and the instants around it.
                p.segments()
                    .iter()
                    .flat_map(|s| [s.start, s.start - 1e-12, s.start + 1e-12])
                    .collect(),
                vec![f64::NAN, 0.0, -0.0, d, f64::INFINITY, f64::NEG_INFINITY],
            ];
            // Random blocks, sorted and not, short and long.
            for _ in 0..200 {
                let (t0, n) = (
                    rng.range(-0.1 * d, 1.1 * d),
                    1 + (rng.unit() * 40.0) as usize,
                );
                let span = rng.log_range(1e-9, d);
                let mut block: Vec<f64> = (0..n).map(|_| t0 + span * rng.unit()).collect();
                if rng.unit() < 0.5 {
                    block.sort_by(f64::total_cmp);
                }
                times.push(block);
            }
            for t in &times {
                for chunk in t.chunks(BLOCK) {
                    let mut s = vec![f64::NAN; chunk.len()];
                    p.positions(chunk, &mut s);
                    for (&t, &s) in chunk.iter().zip(&s) {
                        assert_eq!(s.to_bits(), p.position(t).to_bits(), "{name} t = {t}");
                    }
                }
            }
        }
    }
}

#[test]
fn gate_and_cycle_poses_are_pose_bit_for_bit() {
    let (_, legs) = standard_legs();
    let mut rng = Rng::new(9);
    for k_mix in [0.0, 0.5, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        let back_legs = GateLegs::plan(
            &GateMove {
                pick: legs.gate.place,
                place: legs.gate.pick,
                lift: legs.gate.lift,
            },
            &GateSpec::uniform(Law::corrected345(), 25.0),
        )
        .unwrap();
        let cycle = Cycle::try_new(plan, GatePlan::new(back_legs, k_mix).unwrap(), 0.05).unwrap();
        let d = Trajectory::duration(&cycle);
        for _ in 0..50 {
            let n = 1 + (rng.unit() * 100.0) as usize;
            let (t0, dt) = (rng.range(-0.01, d), rng.log_range(1e-6, 1e-2));
            let t: Vec<f64> = (0..n).map(|i| t0 + i as f64 * dt).collect();
            let mut poses = vec![Vector4::repeat(f64::NAN); n];
            plan.poses(&t, &mut poses);
            for (&t, x) in t.iter().zip(&poses) {
                assert!(same(x, &plan.pose(t)), "k_mix {k_mix} t {t}");
            }
            cycle.poses(&t, &mut poses);
            for (&t, x) in t.iter().zip(&poses) {
                assert!(same(x, &cycle.pose(t)), "cycle t {t}");
            }
        }
    }
}

#[test]
fn positions_into_is_the_stream_bit_for_bit() {
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let mut rng = Rng::new(3);
    let mut ranges = vec![(0, n), (n - 1, n), (0, 1), (n, n)];
    for _ in 0..50 {
        let a = (rng.unit() * n as f64) as u32;
        let b = (a + (rng.unit() * 200.0) as u32).min(n);
        ranges.push((a, b));
    }
    for (a, b) in ranges {
        let len = (b - a) as usize;
        let (mut t, mut poses, mut q) = (
            vec![0.0; len],
            vec![Vector4::zeros(); len],
            vec![Vector4::zeros(); len],
        );
        stream
            .positions_into(a, &mut t, &mut poses, &mut q)
            .unwrap();
        for (k, i) in (a..b).enumerate() {
            let (ti, xi, qi) = stream.positions(i).unwrap();
            assert_eq!(t[k].to_bits(), ti.to_bits());
            assert!(same(&poses[k], &xi) && same(&q[k], &qi), "setpoint {i}");
        }
    }
    // The last setpoint is the place pose at rest.
    let mut last = ([0.0], [Vector4::zeros()], [Vector4::zeros()]);
    stream
        .positions_into(n - 1, &mut last.0, &mut last.1, &mut last.2)
        .unwrap();
    assert_eq!(last.1[0], legs.gate.place);
}

/// A move that leaves the default robot's workspace partway.
fn leaving_the_workspace() -> GatePlan<f64> {
    let far = GateMove {
        pick: Vector4::new(0.0, 0.0, -0.45, 0.0),
        place: Vector4::new(0.7, 0.0, -0.45, 0.0),
        lift: 0.025,
    };
    let legs = GateLegs::plan(&far, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    GatePlan::new(legs, 0.5).unwrap()
}

#[test]
fn positions_into_errors_name_the_first_failing_setpoint() {
    let robot = Robot::<f64>::default();
    let (_, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let (mut t, mut poses, mut q) = (
        vec![0.0; 10],
        vec![Vector4::zeros(); 10],
        vec![Vector4::zeros(); 9],
    );
    let e = stream
        .positions_into(0, &mut t, &mut poses, &mut q)
        .unwrap_err();
    assert_eq!(e, (0, Error::BufferTooSmall { needed: 10 }));
    let e = stream
        .positions_into(n - 5, &mut t, &mut poses, &mut q[..])
        .unwrap_err();
    assert!(
        matches!(
            e,
            (
                _,
                Error::OutOfRange {
                    param: Param {
                        name: "first",
                        leg: None
                    },
                    ..
                }
            )
        ),
        "{e:?}"
    );
    // A move that leaves the workspace partway: the index is the first
    // setpoint that `positions` refuses, with its error, and the entries
    // before it are filled.
    let plan = leaving_the_workspace();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total() as usize;
    let first = (0..n as u32)
        .find(|&i| stream.positions(i).is_err())
        .unwrap();
    assert!(first > 100, "the move should start inside the workspace");
    let (mut t, mut poses, mut q) = (
        vec![0.0; n],
        vec![Vector4::zeros(); n],
        vec![Vector4::zeros(); n],
    );
    let (i, e) = stream
        .positions_into(0, &mut t, &mut poses, &mut q)
        .unwrap_err();
    assert_eq!(i, first);
    assert_eq!(Err(e), stream.positions(first).map(|_| ()));
    for k in 0..first {
        let (_, x, a) = stream.positions(k).unwrap();
        assert!(same(&poses[k as usize], &x) && same(&q[k as usize], &a));
    }
    // Fused: the same first failing setpoint and error.
    let (i, e) = stream
        .positions_into_with::<Fused>(0, &mut t, &mut poses, &mut q)
        .unwrap_err();
    assert_eq!((i, Err(e)), (first, stream.positions(first).map(|_| ())));
}

/// The largest difference between two vectors' components.
fn largest_difference(a: &Vector4<f64>, b: &Vector4<f64>) -> f64 {
    (a - b).amax()
}

#[test]
fn fused_positions_are_the_stream_to_a_few_ulp() {
    // `Fused` runs here through the C library's `fma`, correctly rounded:
    // the bits of a hardware fused multiply-add.
    let (robot, legs) = standard_legs();
    let mut differs = false;
    for k_mix in [0.0, 0.5, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
        let n = stream.count_total() as usize;
        let (mut t, mut poses, mut q) = (
            vec![0.0; n],
            vec![Vector4::zeros(); n],
            vec![Vector4::zeros(); n],
        );
        stream
            .positions_into_with::<Fused>(0, &mut t, &mut poses, &mut q)
            .unwrap();
        let (mut pose_error, mut q_error, mut scale) = (0.0f64, 0.0f64, 0.0f64);
        for (i, ((&t, x), a)) in t.iter().zip(&poses).zip(&q).enumerate() {
            let (ti, xi, qi) = stream.positions(i as u32).unwrap();
            assert_eq!(t.to_bits(), ti.to_bits(), "time {i}");
            pose_error = pose_error.max(largest_difference(x, &xi));
            q_error = q_error.max(largest_difference(a, &qi));
            scale = scale.max(xi.amax());
            differs |= !(same(x, &xi) && same(a, &qi));
        }
        // A few units in the last place of the coordinates (m) and of the
        // arm angles (rad, up to pi).
        assert!(
            pose_error <= 4.0 * f64::EPSILON * scale,
            "k_mix {k_mix}: pose {pose_error:e} m"
        );
        assert!(
            q_error <= 8.0 * f64::EPSILON * std::f64::consts::PI,
            "k_mix {k_mix}: q {q_error:e} rad"
        );
    }
    assert!(
        differs,
        "Fused gave the bits of Separate everywhere: not fused?"
    );
}

/// Every field of two setpoints, bit for bit.
fn same_setpoint<T: Real + Into<f64>>(a: &Setpoint<T>, b: &Setpoint<T>) -> bool {
    let (ca, cb) = (&a.cartesian, &b.cartesian);
    let (ja, jb) = (&a.joints, &b.joints);
    a.t.into().to_bits() == b.t.into().to_bits()
        && same(&ca.pose, &cb.pose)
        && same(&ca.velocity, &cb.velocity)
        && same(&ca.acceleration, &cb.acceleration)
        && same(&ja.q, &jb.q)
        && same(&ja.qd, &jb.qd)
        && same(&ja.qdd, &jb.qdd)
}

/// `setpoints_into` over ranges of the stream against the iterator's
/// setpoints (`setpoint_at`).
fn check_setpoints_into<T: Real + Into<f64>, P: Trajectory<T> + Clone>(
    stream: &Setpoints<'_, T, P>,
    rng: &mut Rng,
) {
    let n = stream.count_total();
    let mut ranges = vec![(0, n), (n - 1, n), (0, 1), (n, n)];
    for _ in 0..30 {
        let a = (rng.unit() * n as f64) as u32;
        ranges.push((a, (a + (rng.unit() * 100.0) as u32).min(n)));
    }
    let all: Vec<Setpoint<T>> = stream.clone().map(Result::unwrap).collect();
    for (a, b) in ranges {
        let mut out = vec![Setpoint::default(); (b - a) as usize];
        stream.setpoints_into(a, &mut out).unwrap();
        for (i, s) in (a..b).zip(&out) {
            assert!(same_setpoint(s, &all[i as usize]), "setpoint {i}");
        }
    }
}

#[test]
fn setpoints_into_is_the_stream_bit_for_bit() {
    let (robot, legs) = standard_legs();
    let mut rng = Rng::new(21);
    for k_mix in [0.0, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        check_setpoints_into(&Setpoints::new(&robot, &plan, 1e-4).unwrap(), &mut rng);
    }
    // A turning move (every lane its own platform angle), in f32 too.
    let turning = GateMove {
        pick: Vector4::new(-0.15, 0.0, -0.45, -0.05),
        place: Vector4::new(0.15, 0.0, -0.45, 0.1),
        lift: 0.025,
    };
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let plan = GatePlan::new(GateLegs::plan(&turning, &spec).unwrap(), 0.5).unwrap();
    check_setpoints_into(&Setpoints::new(&robot, &plan, 1e-4).unwrap(), &mut rng);
    let robot32 = Robot::<f32>::default();
    let turning32 = GateMove {
        pick: turning.pick.cast(),
        place: turning.place.cast(),
        lift: 0.025f32,
    };
    let spec32 = GateSpec::uniform(Law::corrected345(), 25.0f32);
    let plan32 = GatePlan::new(GateLegs::plan(&turning32, &spec32).unwrap(), 0.5).unwrap();
    check_setpoints_into(&Setpoints::new(&robot32, &plan32, 1e-4).unwrap(), &mut rng);
}

#[test]
fn setpoints_into_errors_name_the_first_failing_setpoint() {
    let robot = Robot::<f64>::default();
    let plan = leaving_the_workspace();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let (first, error) = stream
        .clone()
        .enumerate()
        .find_map(|(i, s)| s.err().map(|e| (i as u32, e)))
        .unwrap();
    let mut out = vec![Setpoint::default(); n as usize];
    assert_eq!(stream.setpoints_into(0, &mut out), Err((first, error)));
    for (i, s) in out.iter().enumerate().take(first as usize) {
        let expected = setpoint_at(&robot, &plan, stream.time(i as u32)).unwrap();
        assert!(same_setpoint(s, &expected), "setpoint {i}");
    }
    assert!(matches!(
        stream.setpoints_into(n - 3, &mut out[..4]),
        Err((
            _,
            Error::OutOfRange {
                param: Param {
                    name: "first",
                    leg: None
                },
                ..
            }
        ))
    ));
}
