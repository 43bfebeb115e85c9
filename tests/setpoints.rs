//! The setpoint stream and the pick-and-place cycle.

use nalgebra::Vector4;
use rrss_core::stream::setpoints::{positions_at, setpoint_at};
use rrss_core::{
    Cycle, Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Robot, Setpoints, Trajectory,
};
use rrss_tests::standard_legs;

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
        assert_eq!(s, setpoint_at(&robot, &plan, s.t).unwrap());
        let (t, pose, q) = stream.positions(i as u32).unwrap();
        assert_eq!((t, pose), (s.t, s.cartesian.pose));
        assert!((q - s.joints.q).amax() < 1e-15);
        assert_eq!(positions_at(&robot, &plan, t).unwrap(), (pose, q));
    }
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
