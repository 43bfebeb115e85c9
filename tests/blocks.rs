//! The block paths (`Robot::inverse_many`, `Profile::positions`, the
//! trajectories' `pose_block` and `state_block`, `Setpoints::fill`)
//! against the one-at-a-time functions they speed up (`Robot::inverse`,
//! `Profile::position`, `Trajectory::pose` and `state`, `Setpoints::at`
//! and the iterator): the same values bit for bit, the same errors, at
//! the same index.

use nalgebra::Vector4;
use rrss_core::lanes::{Fused, MulAdd, Separate, BLOCK};
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::stream::{Columns, Positions};
use rrss_core::{Cycle, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Profile, Real, Robot};
use rrss_core::{Move, Sequence, Setpoint, Setpoints, Trajectory};
use rrss_tests::{cases, standard_legs, three_moves, Rng};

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

/// The standard move and its way back overlapped by `k_mix`, as a cycle
/// with `dwell` (s) at each end.
fn standard_cycle(k_mix: f64, dwell: f64) -> Cycle<f64> {
    let (_, legs) = standard_legs();
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let back = GateLegs::plan(&legs.gate.reversed(), &spec).unwrap();
    let forward = GatePlan::new(legs, k_mix).unwrap();
    Cycle::try_new(forward, GatePlan::new(back, k_mix).unwrap(), dwell).unwrap()
}

/// The moves of `three_moves` with `dwells` (s) after them.
fn three_move_sequence<T: Real>(dwells: [f64; 3]) -> Vec<Move<T>> {
    three_moves::<T>()
        .into_iter()
        .zip(dwells)
        .map(|(p, d)| Move::new(p, nalgebra::convert(d)))
        .collect()
}

/// `path.pose_block` and `path.state_block` of the blocks of `t` (the
/// last padded with its last time) against `pose` and `state` time by
/// time.
fn check_blocks<P: Trajectory<f64>>(path: &P, t: &[f64], what: &str) {
    for chunk in t.chunks(BLOCK) {
        let times: [f64; BLOCK] = std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)]);
        let mut poses = [[f64::NAN; BLOCK]; 4];
        path.pose_block(&times, &mut poses);
        let [x, xd, xdd] = path.state_block(&times);
        let lane =
            |b: &[[f64; BLOCK]; 4], k: usize| Vector4::new(b[0][k], b[1][k], b[2][k], b[3][k]);
        for (k, &t) in times.iter().enumerate() {
            let s = path.state(t);
            assert!(
                same(&lane(&poses, k), &path.pose(t)),
                "{what}: pose at t {t}"
            );
            assert!(same(&lane(&x, k), &s.pose), "{what}: state at t {t}");
            assert!(
                same(&lane(&xd, k), &s.velocity),
                "{what}: velocity at t {t}"
            );
            assert!(
                same(&lane(&xdd, k), &s.acceleration),
                "{what}: acceleration at t {t}"
            );
            assert!(
                same(&s.pose, &path.pose(t)),
                "{what}: pose vs state at t {t}"
            );
        }
    }
}

#[test]
fn plan_cycle_and_sequence_blocks_are_pose_and_state_bit_for_bit() {
    let (_, legs) = standard_legs();
    let mut rng = Rng::new(9);
    let mut moves = three_move_sequence::<f64>([0.05, 0.0, 0.02]);
    let seq = Sequence::new(&mut moves).unwrap();
    let joins: Vec<f64> = seq.moves().iter().map(|m| m.start()).collect();
    for k_mix in [0.0, 0.5, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        let cycle = standard_cycle(k_mix, 0.05);
        let t_back = plan.duration() + 0.05;
        for _ in 0..50 {
            let n = 1 + (rng.unit() * 100.0) as usize;
            let dt = rng.log_range(1e-6, 1e-2);
            // Anywhere, and across the joins of the cycle and the
            // sequence (blocks that hold two moves).
            for t0 in [
                rng.range(-0.01, seq.duration()),
                t_back - rng.unit() * 16.0 * dt,
                joins[1 + (rng.unit() * 2.0) as usize] - rng.unit() * 16.0 * dt,
            ] {
                let mut t: Vec<f64> = (0..n).map(|i| t0 + i as f64 * dt).collect();
                check_blocks(&plan, &t, &format!("plan, k_mix {k_mix}"));
                check_blocks(&cycle, &t, "cycle");
                check_blocks(&seq, &t, "sequence");
                // Unsorted, with NaN lanes.
                t.reverse();
                t[n / 2] = f64::NAN;
                check_blocks(&cycle, &t, "cycle, NaN");
                check_blocks(&seq, &t, "sequence, NaN");
            }
        }
    }
}

/// What a fill returned, and what it wrote.
type Filled<X> = (Result<(), (u32, Error)>, X);

/// Positions-only columns: t, pose, q.
type PositionColumns<T> = (Vec<T>, Vec<Vector4<T>>, Vec<Vector4<T>>);

/// Positions-only setpoints `a..b` of `stream` through `fill` with
/// `arithmetic`: the outcome and the columns t, pose, q.
fn fill_positions<T: Real, P: Trajectory<T>, M: MulAdd>(
    stream: &Setpoints<'_, T, P>,
    (a, b): (u32, u32),
    arithmetic: M,
) -> Filled<PositionColumns<T>> {
    let len = (b - a) as usize;
    let junk = T::max_value().unwrap();
    let v = Vector4::repeat(junk);
    let (mut t, mut pose, mut q) = (vec![junk; len], vec![v; len], vec![v; len]);
    let out = Columns::Positions {
        t: &mut t,
        pose: &mut pose,
        q: &mut q,
    };
    let r = stream.fill(a, out, arithmetic);
    (r, (t, pose, q))
}

/// Full-state setpoints `a..b` of `stream` through `fill`: the outcome
/// and the columns gathered into setpoints.
fn fill_full<T: Real, P: Trajectory<T>>(
    stream: &Setpoints<'_, T, P>,
    (a, b): (u32, u32),
) -> Filled<Vec<Setpoint<T>>> {
    let len = (b - a) as usize;
    let junk = T::max_value().unwrap();
    let mut t = vec![junk; len];
    let mut c: [Vec<Vector4<T>>; 8] = std::array::from_fn(|_| vec![Vector4::repeat(junk); len]);
    let [pose, velocity, acceleration, q, qd, qdd, motor, arm] = &mut c;
    let out = Columns::Full {
        t: &mut t,
        pose,
        velocity,
        acceleration,
        q,
        qd,
        qdd,
        motor_torque: Some(motor),
        arm_torque: Some(arm),
    };
    let r = stream.fill(a, out, Separate);
    let [pose, velocity, acceleration, q, qd, qdd, motor, arm] = &c;
    let gear = stream.robot().drive().gear_ratio;
    let setpoints = (0..len)
        .map(|k| Setpoint {
            t: t[k],
            cartesian: rrss_core::CartesianState {
                pose: pose[k],
                velocity: velocity[k],
                acceleration: acceleration[k],
            },
            joints: rrss_core::JointState {
                q: q[k],
                qd: qd[k],
                qdd: qdd[k],
            },
            torques: rrss_core::Torques {
                arm: arm[k],
                motor: motor[k],
                motor_speed: qd[k] * gear,
            },
        })
        .collect();
    (r, setpoints)
}

/// Ranges of a stream of `n` setpoints: all, the ends, an empty one at
/// the end, and random ones.
fn ranges(n: u32, rng: &mut Rng) -> Vec<(u32, u32)> {
    let mut ranges = vec![(0, n), (n - 1, n), (0, 1), (n, n)];
    for _ in 0..40 {
        let a = (rng.unit() * n as f64) as u32;
        ranges.push((a, (a + (rng.unit() * 200.0) as u32).min(n)));
    }
    ranges
}

/// The positions-only `fill` of ranges of `stream` against `at`.
fn check_fill_positions<T: Real + Into<f64>, P: Trajectory<T>>(
    stream: &Setpoints<'_, T, P>,
    rng: &mut Rng,
    what: &str,
) {
    for (a, b) in ranges(stream.count_total(), rng) {
        let (r, (t, poses, q)) = fill_positions(stream, (a, b), Separate);
        r.unwrap();
        for (k, i) in (a..b).enumerate() {
            let p: Positions<T> = stream.at(i).unwrap();
            assert_eq!(t[k].into().to_bits(), p.t.into().to_bits(), "{what}: t {i}");
            assert!(
                same(&poses[k], &p.pose) && same(&q[k], &p.q),
                "{what}: setpoint {i}"
            );
        }
    }
}

#[test]
fn positions_fill_is_at_bit_for_bit() {
    let (robot, legs) = standard_legs();
    let mut rng = Rng::new(3);
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    check_fill_positions(&stream, &mut rng, "plan");
    // The last setpoint is the place pose at rest.
    let n = stream.count_total();
    let (r, (_, pose, _)) = fill_positions(&stream, (n - 1, n), Separate);
    r.unwrap();
    assert_eq!(pose[0], legs.gate.place);
    let cycle = standard_cycle(0.73, 0.03);
    check_fill_positions(
        &Setpoints::new(&robot, &cycle, 1e-4).unwrap(),
        &mut rng,
        "cycle",
    );
    let mut moves = three_move_sequence::<f64>([0.0, 0.01, 0.05]);
    let seq = Sequence::new(&mut moves).unwrap();
    check_fill_positions(
        &Setpoints::new(&robot, &seq, 1e-4).unwrap(),
        &mut rng,
        "sequence",
    );
    let robot32 = Robot::<f32>::default();
    let mut moves32 = three_move_sequence::<f32>([0.0, 0.01, 0.05]);
    let seq32 = Sequence::new(&mut moves32).unwrap();
    let stream32 = Setpoints::new(&robot32, &seq32, 1e-4).unwrap();
    check_fill_positions(&stream32, &mut rng, "f32 sequence");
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
fn positions_fill_errors_name_the_first_failing_setpoint() {
    let robot = Robot::<f64>::default();
    let (_, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let (mut t, mut pose, mut q) = (
        vec![0.0; 10],
        vec![Vector4::zeros(); 10],
        vec![Vector4::zeros(); 9],
    );
    let mut out = |first| {
        let out = Columns::Positions {
            t: &mut t,
            pose: &mut pose,
            q: &mut q,
        };
        stream.fill(first, out, Separate)
    };
    assert_eq!(out(0), Err((0, Error::BufferTooSmall { needed: 10 })));
    let e = out(n - 5).unwrap_err();
    assert!(
        matches!(e, (_, Error::OutOfRange { param, .. }) if param == "first"),
        "{e:?}"
    );
    // A move that leaves the workspace partway: the index is the first
    // setpoint that `at` refuses, with its error, and the entries before
    // it are filled.
    let plan = leaving_the_workspace();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let at = |i| stream.at::<Positions<f64>>(i);
    let first = (0..n).find(|&i| at(i).is_err()).unwrap();
    assert!(first > 100, "the move should start inside the workspace");
    let (r, (_, poses, q)) = fill_positions(&stream, (0, n), Separate);
    let (i, e) = r.unwrap_err();
    assert_eq!(i, first);
    assert_eq!(Err(e), at(first).map(|_| ()));
    for k in 0..first {
        let p = at(k).unwrap();
        assert!(same(&poses[k as usize], &p.pose) && same(&q[k as usize], &p.q));
    }
    // Fused: the same first failing setpoint and error.
    let (r, _) = fill_positions(&stream, (0, n), Fused);
    let (i, e) = r.unwrap_err();
    assert_eq!((i, Err(e)), (first, at(first).map(|_| ())));
}

/// The largest difference between two vectors' components.
fn largest_difference(a: &Vector4<f64>, b: &Vector4<f64>) -> f64 {
    (a - b).amax()
}

#[test]
fn fused_positions_are_at_to_a_few_ulp() {
    // `Fused` runs here through the C library's `fma`, correctly rounded:
    // the bits of a hardware fused multiply-add. It changes the inverse
    // kinematics alone: the times and poses are the same bits.
    let (robot, legs) = standard_legs();
    let mut differs = false;
    for k_mix in [0.0, 0.5, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
        let (r, (t, poses, q)) = fill_positions(&stream, (0, stream.count_total()), Fused);
        r.unwrap();
        let mut q_error = 0.0f64;
        for (i, ((&t, x), a)) in t.iter().zip(&poses).zip(&q).enumerate() {
            let p: Positions<f64> = stream.at(i as u32).unwrap();
            assert_eq!(t.to_bits(), p.t.to_bits(), "time {i}");
            assert!(same(x, &p.pose), "pose {i}");
            q_error = q_error.max(largest_difference(a, &p.q));
            differs |= !same(a, &p.q);
        }
        // A few units in the last place of the arm angles (rad, up to pi).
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
        && same(&a.torques.arm, &b.torques.arm)
        && same(&a.torques.motor, &b.torques.motor)
        && same(&a.torques.motor_speed, &b.torques.motor_speed)
}

/// The full-state `fill` over ranges of the stream against the
/// iterator's setpoints and `at`.
fn check_fill_full<T: Real + Into<f64>, P: Trajectory<T> + Clone>(
    stream: &Setpoints<'_, T, P>,
    rng: &mut Rng,
) {
    let all: Vec<Setpoint<T>> = stream.clone().map(Result::unwrap).collect();
    for (a, b) in ranges(stream.count_total(), rng) {
        let (r, out) = fill_full(stream, (a, b));
        r.unwrap();
        for (i, s) in (a..b).zip(&out) {
            assert!(same_setpoint(s, &all[i as usize]), "setpoint {i}");
            assert!(same_setpoint(s, &stream.at(i).unwrap()), "setpoint {i}");
        }
    }
}

#[test]
fn full_state_fill_is_the_stream_bit_for_bit() {
    let (robot, legs) = standard_legs();
    let mut rng = Rng::new(21);
    for k_mix in [0.0, 0.73, 1.0] {
        let plan = GatePlan::new(legs, k_mix).unwrap();
        check_fill_full(&Setpoints::new(&robot, &plan, 1e-4).unwrap(), &mut rng);
    }
    // A turning move (every lane its own platform angle), in f32 too.
    let turning = GateMove {
        pick: Vector4::new(-0.15, 0.0, -0.45, -0.05),
        place: Vector4::new(0.15, 0.0, -0.45, 0.1),
        lift: 0.025,
    };
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let plan = GatePlan::new(GateLegs::plan(&turning, &spec).unwrap(), 0.5).unwrap();
    check_fill_full(&Setpoints::new(&robot, &plan, 1e-4).unwrap(), &mut rng);
    let robot32 = Robot::<f32>::default();
    let turning32 = GateMove {
        pick: turning.pick.cast(),
        place: turning.place.cast(),
        lift: 0.025f32,
    };
    let spec32 = GateSpec::uniform(Law::corrected345(), 25.0f32);
    let plan32 = GatePlan::new(GateLegs::plan(&turning32, &spec32).unwrap(), 0.5).unwrap();
    check_fill_full(&Setpoints::new(&robot32, &plan32, 1e-4).unwrap(), &mut rng);
    // A cycle and a sequence (blocks across their joins).
    let cycle = standard_cycle(0.73, 0.03);
    check_fill_full(&Setpoints::new(&robot, &cycle, 1e-4).unwrap(), &mut rng);
    let mut moves = three_move_sequence::<f64>([0.0, 0.01, 0.05]);
    let seq = Sequence::new(&mut moves).unwrap();
    check_fill_full(&Setpoints::new(&robot, &seq, 1e-4).unwrap(), &mut rng);
    let mut moves32 = three_move_sequence::<f32>([0.0, 0.01, 0.05]);
    let seq32 = Sequence::new(&mut moves32).unwrap();
    check_fill_full(&Setpoints::new(&robot32, &seq32, 1e-4).unwrap(), &mut rng);
}

#[test]
fn full_state_fill_errors_name_the_first_failing_setpoint() {
    let robot = Robot::<f64>::default();
    let plan = leaving_the_workspace();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let n = stream.count_total();
    let (first, error) = stream
        .clone()
        .enumerate()
        .find_map(|(i, s)| s.err().map(|e| (i as u32, e)))
        .unwrap();
    let (r, out) = fill_full(&stream, (0, n));
    assert_eq!(r, Err((first, error)));
    for (i, s) in out.iter().enumerate().take(first as usize) {
        assert!(
            same_setpoint(s, &stream.at(i as u32).unwrap()),
            "setpoint {i}"
        );
    }
    let (r, _) = fill_full(&stream, (n - 3, n + 1));
    assert!(matches!(r, Err((_, Error::OutOfRange { param, .. })) if param == "first"));
    // Every column must be as long as `t`.
    let (mut t, mut v) = (vec![0.0; 4], vec![Vector4::zeros(); 4]);
    let mut short = vec![Vector4::zeros(); 3];
    let out = Columns::Full {
        t: &mut t,
        pose: &mut v.clone(),
        velocity: &mut v.clone(),
        acceleration: &mut v,
        q: &mut [Vector4::zeros(); 4],
        qd: &mut short,
        qdd: &mut [Vector4::zeros(); 4],
        motor_torque: None,
        arm_torque: None,
    };
    assert_eq!(
        stream.fill(0, out, Separate),
        Err((0, Error::BufferTooSmall { needed: 4 }))
    );
    // A torque column too.
    let mut v = vec![Vector4::zeros(); 4];
    let mut short = vec![Vector4::zeros(); 3];
    let out = Columns::Full {
        t: &mut t,
        pose: &mut v.clone(),
        velocity: &mut v.clone(),
        acceleration: &mut v.clone(),
        q: &mut v.clone(),
        qd: &mut v.clone(),
        qdd: &mut v,
        motor_torque: None,
        arm_torque: Some(&mut short),
    };
    assert_eq!(
        stream.fill(0, out, Separate),
        Err((0, Error::BufferTooSmall { needed: 4 }))
    );
}
