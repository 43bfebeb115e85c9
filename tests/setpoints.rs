//! The setpoint stream and the pick-and-place cycle.

use nalgebra::Vector4;
use rrss_core::stream::{join_tolerance, Positions, Setpoint};
use rrss_core::Param;
use rrss_core::{
    Cycle, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Move, Robot, Sequence, Setpoints,
    Trajectory,
};
use rrss_tests::{standard_legs, three_moves};

#[test]
fn the_stream_is_periodic_and_lands_on_the_place_pose_at_rest() {
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    for dt in [5e-4, 1e-4, 2.5e-4, 1e-3, 0.7] {
        let stream = Setpoints::new(&robot, &plan, dt).unwrap();
        let expected = (plan.duration() / dt).ceil() as usize + 1;
        assert_eq!(stream.count_total() as usize, expected);
        assert_eq!(stream.len(), expected);
        let all: Vec<_> = stream.map(Result::unwrap).collect();
        assert_eq!(all.len(), expected);
        for (i, s) in all.iter().enumerate() {
            assert_eq!(s.t, dt * i as f64);
        }
        let last = all.last().unwrap();
        assert!(last.t >= plan.duration() && last.t < plan.duration() + dt);
        assert_eq!(last.cartesian.pose, legs.gate.place);
        assert_eq!(last.cartesian.velocity, Vector4::zeros());
        assert_eq!(last.joints.q, robot.inverse(&legs.gate.place).unwrap());
        assert_eq!(last.joints.qd, Vector4::zeros());
        assert_eq!(all[0].cartesian.pose, legs.gate.pick);
    }
}

#[test]
fn stream_random_access_and_positions_agree() {
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.6).unwrap();
    let dt = 5e-4;
    let stream = Setpoints::new(&robot, &plan, dt).unwrap();
    for (i, s) in stream.clone().enumerate() {
        let s = s.unwrap();
        let i = i as u32;
        assert_eq!(s, stream.at::<Setpoint<f64>>(i).unwrap());
        // The plan's state and the robot's joint state at t_i = i dt.
        assert_eq!(s.t, dt * i as f64);
        let c = plan.state(s.t);
        assert_eq!(s.cartesian, c);
        let j = robot.joint_state(&c.pose, &c.velocity, &c.acceleration);
        assert_eq!(s.joints, j.unwrap());
        let p: Positions<f64> = stream.at(i).unwrap();
        assert_eq!((p.t, p.pose), (s.t, s.cartesian.pose));
        assert!((p.q - s.joints.q).amax() < 1e-15);
        assert_eq!(p.q, robot.inverse(&plan.pose(p.t)).unwrap());
    }
    // Past the end: at rest at the place pose.
    let past: Positions<f64> = stream.at(stream.count_total() + 10).unwrap();
    assert_eq!(past.pose, legs.gate.place);
}

#[test]
fn arm_rates_match_differences_of_the_streamed_angles() {
    // The central differences of the angles at period h are weighted
    // means of the true rates over [t - h, t + h]:
    //   (q(t+h) - q(t-h)) / 2h           = mean of qd  (box kernel),
    //   (q(t+h) - 2 q(t) + q(t-h)) / h^2 = mean of qdd (hat kernel),
    // so they err by at most h^2/6 max|q'''| and h/3 max|q'''|, with the
    // arm jerk q''' bounded from the streamed accelerations themselves.
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let h = 1e-4;
    let all: Vec<_> = Setpoints::new(&robot, &plan, h)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    let jerk = all
        .windows(2)
        .map(|w| (w[1].joints.qdd - w[0].joints.qdd).amax() / h)
        .fold(0.0, f64::max);
    assert!(jerk > 0.0 && jerk < 1e6, "{jerk}");
    for w in all.windows(3).take_while(|w| w[2].t <= plan.duration()) {
        let qd_fd = (w[2].joints.q - w[0].joints.q) / (2.0 * h);
        let qdd_fd = (w[2].joints.q - w[1].joints.q * 2.0 + w[0].joints.q) / (h * h);
        // 1.2: the jerk bound is itself a difference; the rest is rounding.
        assert!(
            (qd_fd - w[1].joints.qd).amax() <= 1.2 * h * h / 6.0 * jerk + 1e-12 / h,
            "qd at t = {}",
            w[1].t
        );
        assert!(
            (qdd_fd - w[1].joints.qdd).amax() <= 1.2 * h / 3.0 * jerk + 1e-13 / (h * h),
            "qdd at t = {}",
            w[1].t
        );
    }
}

#[test]
fn f32_stream_tracks_f64() {
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let robot32 = Robot::<f32>::default();
    let gate32 = GateMove::standard(robot32.limits().work_plane_z);
    let legs32 = GateLegs::plan(&gate32, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let plan32 = GatePlan::new(legs32, 0.73).unwrap();
    let a = Setpoints::new(&robot, &plan, 5e-4).unwrap();
    let b = Setpoints::new(&robot32, &plan32, 5e-4).unwrap();
    assert_eq!(a.count_total(), b.count_total());
    for (x, y) in a.zip(b) {
        let (x, y) = (x.unwrap(), y.unwrap());
        assert!((x.joints.q - y.joints.q.cast::<f64>()).amax() < 1e-4);
    }
}

#[test]
fn a_cycle_runs_there_dwells_and_comes_back() {
    let (robot, legs) = standard_legs();
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let forward = GatePlan::new(legs, 0.73).unwrap();
    let back = GatePlan::new(GateLegs::plan(&legs.gate.reversed(), &spec).unwrap(), 0.73).unwrap();
    let dwell = 0.05;
    let cycle = Cycle::try_new(forward, back, dwell).unwrap();
    let total = forward.duration() + back.duration() + 2.0 * dwell;
    assert!((cycle.duration() - total).abs() < 1e-15);
    assert!((cycle.cycles_per_minute() - 60.0 / total).abs() < 1e-12);
    // Dwell at the place, then back; at rest at the pick at the end.
    let at_place = cycle.state(forward.duration() + dwell / 2.0);
    assert_eq!(at_place.pose, legs.gate.place);
    assert_eq!(at_place.velocity, Vector4::zeros());
    let mid_back = cycle.state(forward.duration() + dwell + back.duration() / 2.0);
    assert!((mid_back.pose - forward.state(forward.duration() / 2.0).pose).amax() < 1e-12);
    for i in 0..=400 {
        let t = cycle.duration() * i as f64 / 400.0;
        assert_eq!(cycle.pose(t), cycle.state(t).pose, "t = {t}");
    }
    let end = cycle.state(cycle.duration());
    assert_eq!(end.pose, legs.gate.pick);
    let stream = Setpoints::new(&robot, &cycle, 5e-4).unwrap();
    assert_eq!(
        stream.count_total() as usize,
        (total / 5e-4).ceil() as usize + 1
    );
    assert!(stream
        .map(|s| s.unwrap())
        .all(|s| s.joints.q.iter().all(|q| q.is_finite())));

    let e = Cycle::try_new(forward, back, -1.0).unwrap_err();
    assert!(e.to_string().contains("dwell"), "{e}");
    let e = Cycle::try_new(forward, forward, dwell).unwrap_err();
    assert!(e.to_string().contains("back"), "{e}");
}

#[test]
fn bad_periods_and_unreachable_paths_are_errors() {
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = Setpoints::new(&robot, &plan, dt).unwrap_err();
        assert!(e.to_string().contains("dt"), "{dt}: {e}");
    }
    assert!(Setpoints::new(&robot, &plan, 1e-12)
        .unwrap_err()
        .to_string()
        .contains("dt"));
    // A path through an unreachable pose: the stream yields the error
    // (naming the chain) and stops.
    let far = GateMove {
        pick: Vector4::new(-0.6, 0.0, -0.45, 0.0),
        place: Vector4::new(0.6, 0.0, -0.45, 0.0),
        lift: 0.025,
    };
    let legs = GateLegs::plan(&far, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let plan = GatePlan::new(legs, 1.0).unwrap();
    let out: Vec<_> = Setpoints::new(&robot, &plan, 1e-3).unwrap().collect();
    assert_eq!(out.len(), 1);
    match &out[0] {
        Err(
            e @ (Error::Unreachable { .. }
            | Error::JointLimit { .. }
            | Error::SerialSingularity { .. }),
        ) => {
            assert!(e.to_string().contains("chain"), "{e}")
        }
        other => panic!("expected a chain error, got {other:?}"),
    }
}

/// The moves of `plans` with `dwells` (s) after them, and their start
/// times summed here from the durations.
fn moves_and_starts(plans: &[GatePlan<f64>], dwells: &[f64]) -> (Vec<Move<f64>>, Vec<f64>) {
    let moves = plans
        .iter()
        .zip(dwells)
        .map(|(&p, &d)| Move::new(p, d))
        .collect();
    let mut starts = vec![0.0];
    for (p, d) in plans.iter().zip(dwells) {
        starts.push(starts.last().unwrap() + (p.duration() + d));
    }
    (moves, starts)
}

#[test]
fn a_sequence_is_its_moves_one_after_another_with_rests_between() {
    let plans = three_moves::<f64>();
    let dwells = [0.05, 0.0, 0.1];
    let (mut moves, starts) = moves_and_starts(&plans, &dwells);
    let seq = Sequence::new(&mut moves).unwrap();
    assert_eq!(seq.duration(), starts[3]);
    for (m, &start) in seq.moves().iter().zip(&starts) {
        assert_eq!(m.start(), start);
    }
    let n = 4000;
    for k in 0..=n {
        let t = -0.01 + (seq.duration() + 0.02) * k as f64 / n as f64;
        let s = seq.state(t);
        assert_eq!(
            seq.pose(t).map(f64::to_bits),
            s.pose.map(f64::to_bits),
            "t {t}"
        );
        // The move running at t, shifted by its start: exactly its state.
        let i = (0..3).rev().find(|&i| t >= starts[i]).unwrap_or(0);
        assert_eq!(seq.move_at(t), i, "t {t}");
        assert_eq!(s, plans[i].state(t - starts[i]), "t {t}");
        // In a dwell: at rest at the move's place pose.
        let move_end = starts[i] + plans[i].duration();
        if t >= move_end {
            let place = plans[i].legs().gate.place;
            assert_eq!(
                (s.pose, s.velocity, s.acceleration),
                (place, Vector4::zeros(), Vector4::zeros())
            );
        }
    }
    // Before the start at the first pick pose, after the end at the last place.
    assert_eq!(seq.state(-1.0).pose, plans[0].legs().gate.pick);
    assert_eq!(
        seq.state(seq.duration() + 1.0).pose,
        plans[2].legs().gate.place
    );
    assert_eq!(seq.state(seq.duration() + 1.0).velocity, Vector4::zeros());
}

#[test]
fn a_sequence_is_continuous_at_the_joins() {
    // Both sides of every join tend to the same pose at rest: within
    // J h^3 / 3 in pose, J h^2 / 2 in velocity and J h in acceleration of
    // it at time h from the join, with J a bound on the jerk (the sum of
    // the legs' peak jerks).
    let plans = three_moves::<f64>();
    let jerk: f64 = plans
        .iter()
        .flat_map(|p| p.legs().legs)
        .map(|l| l.profile.peaks().j.unwrap() * l.direction.amax())
        .fold(0.0, f64::max)
        * 3.0;
    for dwells in [[0.0; 3], [0.02, 0.0, 0.3]] {
        let (mut moves, starts) = moves_and_starts(&plans, &dwells);
        let seq = Sequence::new(&mut moves).unwrap();
        for (i, &join) in starts.iter().enumerate().skip(1).take(2) {
            for h in [1e-3, 1e-4, 1e-5] {
                let (before, after) = (seq.state(join - h), seq.state(join + h));
                let rounding = 1e-15;
                assert!(
                    (before.pose - after.pose).amax() <= jerk * h.powi(3) / 3.0 + rounding,
                    "join {i}, h {h}: pose {:?} vs {:?}",
                    before.pose,
                    after.pose
                );
                for s in [before, after] {
                    assert!(
                        s.velocity.amax() <= jerk * h * h / 2.0 + rounding,
                        "join {i}, h {h}"
                    );
                    assert!(
                        s.acceleration.amax() <= jerk * h + rounding,
                        "join {i}, h {h}"
                    );
                }
            }
            let at = seq.state(join);
            assert_eq!(at.pose, plans[i].legs().gate.pick);
            assert_eq!(
                (at.velocity, at.acceleration),
                (Vector4::zeros(), Vector4::zeros())
            );
        }
    }
}

#[test]
fn sequences_are_checked_when_made() {
    let plans = three_moves::<f64>();
    let (mut moves, _) = moves_and_starts(&plans, &[0.0, 0.1, 0.0]);
    assert!(Sequence::new(&mut moves).is_ok());
    for (bad, error) in [
        (
            -1e-3,
            Error::Negative {
                param: Param::new("dwell"),
            },
        ),
        (
            f64::NAN,
            Error::NonFinite {
                param: Param::new("dwell"),
            },
        ),
        (
            f64::INFINITY,
            Error::NonFinite {
                param: Param::new("dwell"),
            },
        ),
    ] {
        let mut m = moves.clone();
        m[1].dwell = bad;
        assert_eq!(Sequence::new(&mut m).unwrap_err(), (1, error));
    }
    assert!(matches!(
        Sequence::<f64>::new(&mut []),
        Err((0, Error::OutOfRange { param, .. })) if param == "moves"
    ));
    // Out of order: the second move does not start where the first ends.
    let mut m = vec![moves[0], moves[2], moves[1]];
    assert!(matches!(
        Sequence::new(&mut m),
        Err((1, Error::OutOfRange { param, .. })) if param == "pick"
    ));
    // A move whose pick is off by more than the tolerance, and one off by
    // less (accepted).
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let tol = join_tolerance::<f64>();
    assert_eq!(tol, 1e-9);
    assert_eq!(join_tolerance::<f32>(), 16.0 * f32::EPSILON);
    for (off, ok) in [(3.0 * tol, false), (0.5 * tol, true)] {
        let mut gate = plans[1].legs().gate;
        gate.pick.y += off;
        let shifted = GatePlan::new(GateLegs::plan(&gate, &spec).unwrap(), 0.73).unwrap();
        let mut m = vec![moves[0], Move::new(shifted, 0.0)];
        assert_eq!(Sequence::new(&mut m).is_ok(), ok, "off by {off}");
    }
}

#[test]
fn a_sequence_streams_like_its_moves() {
    let (robot, _) = standard_legs();
    let plans = three_moves::<f64>();
    let (mut moves, starts) = moves_and_starts(&plans, &[0.05, 0.0, 0.0]);
    let seq = Sequence::new(&mut moves).unwrap();
    let dt = 5e-4;
    let stream = Setpoints::new(&robot, &seq, dt).unwrap();
    assert_eq!(
        stream.count_total() as usize,
        (seq.duration() / dt).ceil() as usize + 1
    );
    for (i, s) in stream.clone().enumerate() {
        let s = s.unwrap();
        let m = seq.move_at(s.t);
        let c = plans[m].state(s.t - starts[m]);
        assert_eq!(s.cartesian, c);
        let p: Positions<f64> = stream.at(i as u32).unwrap();
        assert_eq!(p.q, robot.inverse(&c.pose).unwrap());
    }
    assert_eq!(stream.first_failure(), None);
}

#[test]
fn the_first_failure_is_the_streams_first_error() {
    let robot = Robot::<f64>::default();
    let far = GateMove {
        pick: Vector4::new(0.0, 0.0, -0.45, 0.0),
        place: Vector4::new(0.7, 0.0, -0.45, 0.0),
        lift: 0.025,
    };
    let legs = GateLegs::plan(&far, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let plan = GatePlan::new(legs, 1.0).unwrap();
    let stream = Setpoints::new(&robot, &plan, 1e-4).unwrap();
    let f = stream.first_failure().unwrap();
    let (i, e) = stream
        .clone()
        .enumerate()
        .find_map(|(i, s)| s.err().map(|e| (i as u32, e)))
        .unwrap();
    assert!(i > 0);
    assert_eq!((f.index, f.error), (i, e));
    assert_eq!(f.t, stream.time(i));
    assert_eq!(f.pose, plan.state(f.t).pose);
    let s = plan.state(f.t);
    assert_eq!(
        robot.joint_state(&s.pose, &s.velocity, &s.acceleration),
        Err(e)
    );
    let before = plan.state(stream.time(i - 1));
    assert!(robot
        .joint_state(&before.pose, &before.velocity, &before.acceleration)
        .is_ok());
}

#[test]
fn the_last_setpoint_is_the_place_pose_at_rest_for_every_period() {
    // Issue 19 item 3: `dt ceil(T / dt)` rounds below T for some periods
    // (314 of the 19,999 periods T / n on the standard plan), and the
    // last setpoint then fell short of the place pose.
    fn check<T: rrss_core::Real>(plan: &GatePlan<T>, robot: &Robot<T>, dt: T) -> bool {
        let stream = Setpoints::new(robot, plan, dt).unwrap();
        let last = stream.count_total() - 1;
        let s: Setpoint<T> = stream.at(last).unwrap();
        let first_after = stream.time(last) >= plan.duration()
            && (last == 0 || stream.time(last - 1) < plan.duration());
        first_after
            && s.cartesian.pose == plan.legs().gate.place
            && s.cartesian.velocity == Vector4::zeros()
            && s.joints.qd == Vector4::zeros()
    }
    let (robot, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let t = plan.duration();
    let bad: Vec<f64> = (1..20_000)
        .flat_map(|i| [t / i as f64, i as f64 * 1e-6])
        .filter(|&dt| !check(&plan, &robot, dt))
        .collect();
    assert!(
        bad.is_empty(),
        "{} periods fall short, e.g. {:?}",
        bad.len(),
        &bad[..bad.len().min(5)]
    );
    let robot32 = Robot::<f32>::default();
    let plan32 = three_moves::<f32>()[0];
    for i in 1..20_000 {
        for dt in [plan32.duration() / i as f32, i as f32 * 1e-6] {
            assert!(check(&plan32, &robot32, dt), "f32 dt {dt}");
        }
    }
}

#[test]
fn a_cycles_and_a_sequences_end_is_exactly_their_final_pose_at_rest() {
    // From the end on, `t - start` of the last move may round below its
    // duration: the cycle's end was then not exactly the pick pose.
    let (robot, legs) = standard_legs();
    let back = GateLegs::plan(
        &legs.gate.reversed(),
        &GateSpec::uniform(Law::corrected345(), 25.0),
    )
    .unwrap();
    let zero = Vector4::zeros();
    let mut bad = 0;
    for i in 0..2000 {
        let k = 0.3 + 0.7 * i as f64 / 2000.0;
        let dwell = [0.0, 1e-3 * i as f64, 0.1][i % 3];
        let forward = GatePlan::new(legs, k).unwrap();
        let cycle =
            Cycle::try_new(forward, GatePlan::new(back, 1.0 - k / 2.0).unwrap(), dwell).unwrap();
        let end = cycle.state(Trajectory::duration(&cycle));
        if end.pose != legs.gate.pick || end.velocity != zero || end.acceleration != zero {
            bad += 1;
        }
        let stream = Setpoints::new(&robot, &cycle, 2.5e-4 + 1e-7 * i as f64).unwrap();
        let last: Setpoint<f64> = stream.at(stream.count_total() - 1).unwrap();
        assert_eq!(last.cartesian.pose, legs.gate.pick, "k {k} dwell {dwell}");
        let mut moves = [Move::new(forward, dwell), Move::new(cycle.back, 0.0)];
        let seq = Sequence::new(&mut moves).unwrap();
        let end = seq.state(seq.duration());
        assert_eq!(
            (end.pose, end.velocity),
            (legs.gate.pick, zero),
            "k {k} dwell {dwell}"
        );
        assert_eq!(seq.pose(seq.duration() * 2.0), legs.gate.pick);
    }
    assert_eq!(bad, 0, "{bad} of 2000 cycles end off the pick pose");
}

#[test]
fn dwells_beyond_the_longest_plan_are_refused_naming_the_dwell() {
    // Issue 19 item 6: a f64::MAX dwell gave an Ok cycle of infinite
    // duration.
    let (_, legs) = standard_legs();
    let plan = GatePlan::new(legs, 0.73).unwrap();
    let back = GatePlan::new(
        GateLegs::plan(
            &legs.gate.reversed(),
            &GateSpec::uniform(Law::corrected345(), 25.0),
        )
        .unwrap(),
        0.73,
    )
    .unwrap();
    for dwell in [f64::MAX, 1e300, 2e9] {
        let e = Cycle::try_new(plan, back, dwell).unwrap_err();
        assert_eq!(e.param(), Some(Param::new("dwell")), "{dwell}: {e}");
        let mut moves = [Move::new(plan, 0.5), Move::new(back, dwell)];
        let (i, e) = Sequence::new(&mut moves).unwrap_err();
        assert_eq!((i, e.param()), (1, Some(Param::new("dwell"))), "{e}");
    }
    let cycle = Cycle::try_new(plan, back, rrss_core::max_duration()).unwrap();
    assert!(Trajectory::duration(&cycle).is_finite());
}

#[test]
fn f32_streams_keep_their_times_increasing() {
    // Beyond 2^22 setpoints the f32 times i dt stop increasing from one
    // setpoint to the next: such streams are refused naming dt.
    use rrss_core::stream::setpoints::max_setpoints;
    assert_eq!(
        (max_setpoints::<f32>(), max_setpoints::<f64>()),
        (1 << 22, 1 << 30)
    );
    let robot = Robot::<f32>::default();
    let plan = three_moves::<f32>()[0];
    let mut moves = [Move::new(plan, 600.0)];
    let seq = Sequence::new(&mut moves).unwrap();
    let e = Setpoints::new(&robot, &seq, 1e-4).unwrap_err();
    assert_eq!(e.param(), Some(Param::new("dt")), "{e}");
    let stream = Setpoints::new(&robot, &seq, 2e-4).unwrap();
    let n = stream.count_total();
    assert!(n > 3_000_000);
    for i in n - 2000..n {
        assert!(stream.time(i) > stream.time(i - 1), "t[{i}] = t[{}]", i - 1);
    }
}
