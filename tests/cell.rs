//! A pick-and-place cell on a belt: every pick of a run keeps the arm
//! limits with the belt's tracking included (on a ten times finer
//! resampling), picks follow one another in time, the totals add up, and
//! misses are the ones the planner refuses.

use nalgebra::Vector4;
use rrss_core::plan::belt::{plan_pick, Belt, Item, MoveSpec, PickSpec, TrackedPlan};
use rrss_core::plan::cell::{simulate, Cell, Outcome};
use rrss_core::{arm_peaks, ArmLimits, Error, GateSpec, Law, Limit, Robot};
use rrss_tests::{cases, Rng};

/// Largest |qd|, |qdd|, |qddd| and |motor torque| of a tracked plan on a
/// uniform grid of `n` intervals (ten times the scan's 64 and more), its
/// ends' one-sided limits included.
fn fine(robot: &Robot<f64>, plan: &TrackedPlan<f64>, n: usize) -> [f64; 4] {
    let total = plan.duration();
    let mut out = [0.0f64; 4];
    for i in 0..=n {
        let t = (total * i as f64 / n as f64).clamp(total * 1e-9, total * (1.0 - 1e-9));
        let (s, jerk) = plan.state_with_jerk(t);
        let m = robot
            .arm_motion(&s.pose, &s.velocity, &s.acceleration, &jerk)
            .unwrap();
        for (o, v) in out
            .iter_mut()
            .zip([m.joints.qd, m.joints.qdd, m.qddd, m.torques.motor])
        {
            *o = o.max(v.amax());
        }
    }
    out
}

fn cell_spec() -> PickSpec<f64> {
    let leg = MoveSpec {
        spec: GateSpec::uniform(Law::corrected345(), 20.0),
        k_mix: 0.8,
        lift: 0.025,
    };
    PickSpec {
        approach: leg,
        retreat: leg,
        grip: 0.02,
    }
}

/// Items every `gap` (s) on average (uniform spread of +-40 %), at
/// random across the belt, latched 0.35 m upstream of the robot's axis.
fn items(rng: &mut Rng, n: usize, gap: f64) -> Vec<Item<f64>> {
    let mut t = 0.0;
    (0..n)
        .map(|_| {
            t += gap * rng.range(0.6, 1.4);
            Item {
                pose: Vector4::new(-0.35, rng.range(-0.04, 0.04), -0.45, 0.0),
                latch: t,
            }
        })
        .collect()
}

#[test]
fn every_pick_keeps_the_limits_with_the_tracking_and_the_totals_add_up() {
    let robot = Robot::default();
    let places = [
        Vector4::new(0.0, 0.12, -0.45, 0.0),
        Vector4::new(-0.05, 0.12, -0.45, 0.0),
    ];
    let limits = ArmLimits {
        qddd_max: Some(40_000.0),
        torque_max: Some(robot.dynamics().motor.peak_torque),
        ..ArmLimits::default()
    };
    let mut rng = Rng::new(21);
    for round in 0..(cases(100_000) / 25_000).max(2) {
        let speed = [0.1, 0.3, 0.6, 1.0][round % 4];
        let cell = Cell {
            belt: Belt {
                direction: [1.0, 0.0],
                speed,
                window_start: -0.1,
                window_end: 0.1,
            },
            home: places[0],
            places: &places,
            pick: cell_spec(),
            release: 0.02,
            limits,
        };
        let stream = items(&mut rng, 40, 0.25);
        let mut outcomes = Vec::new();
        let run = simulate(&robot, &cell, &stream, |i, o| outcomes.push((i, *o))).unwrap();
        assert_eq!(outcomes.len(), stream.len());
        assert_eq!(run.picked + run.missed, stream.len());
        assert!(run.missed_window + run.missed_limit <= run.missed);
        assert!(run.picked > 0, "belt {speed} m/s: nothing picked");
        let (mut free, mut at, mut turn) = (stream[0].latch, cell.home, 0);
        let mut utilization = [0.0f64; 4];
        for (i, o) in &outcomes {
            let item = &stream[*i];
            match o {
                Outcome::Picked { pick, place, peaks } => {
                    // FIFO, one at a time, from where the last one left it.
                    assert!(pick.start >= free.max(item.latch) - 1e-12);
                    assert_eq!(*place, places[turn]);
                    assert_eq!(pick.approach.start(), at);
                    // The same pick, planned again alone.
                    let again = plan_pick(&cell.belt, item, &at, free, place, &cell.pick).unwrap();
                    assert_eq!(again, *pick);
                    // Within every limit on a finer resampling, the
                    // tracking included, and the scan finds the peaks.
                    for plan in [&pick.approach, &pick.retreat] {
                        let [qd, qdd, qddd, tau] = fine(&robot, plan, 2000);
                        let tol = 1.0 + 1e-6;
                        assert!(qd <= limits.qd_max * tol && qdd <= limits.qdd_max * tol);
                        assert!(qddd <= 40_000.0 * tol && tau <= limits.torque_max.unwrap() * tol);
                        let p = arm_peaks(&robot, plan).unwrap();
                        assert!(p.qd >= qd * (1.0 - 1e-7) && p.qdd >= qdd * (1.0 - 1e-7));
                        assert!(p.qd <= peaks.qd && p.qdd <= peaks.qdd);
                    }
                    for (u, v) in utilization.iter_mut().zip([
                        peaks.qd / limits.qd_max,
                        peaks.qdd / limits.qdd_max,
                        peaks.qddd.unwrap().value / 40_000.0,
                        peaks.torque.unwrap().value / limits.torque_max.unwrap(),
                    ]) {
                        *u = u.max(v);
                    }
                    free = pick.end_time() + cell.release;
                    at = *place;
                    turn = (turn + 1) % places.len();
                }
                Outcome::Missed(e) => {
                    // The planner refuses it from the same state, or an
                    // arm limit would break.
                    match plan_pick(&cell.belt, item, &at, free, &places[turn], &cell.pick) {
                        Err(again) => assert_eq!(again, *e),
                        Ok(p) => {
                            let scans = [
                                arm_peaks(&robot, &p.approach),
                                arm_peaks(&robot, &p.retreat),
                            ];
                            let kinematic = scans.iter().any(|r| r.as_ref().err() == Some(e));
                            assert!(kinematic || matches!(e, Error::Infeasible { .. }), "{e}");
                        }
                    }
                }
            }
        }
        assert_eq!(run.utilization, utilization);
        let expected_rate = 60.0 * run.picked as f64 / run.duration;
        assert!((run.picks_per_minute - expected_rate).abs() < 1e-9);
        assert!(run.duration >= stream.last().unwrap().latch - stream[0].latch);
    }
}

#[test]
fn a_fast_dense_belt_misses_items_and_names_why() {
    let robot = Robot::default();
    let places = [Vector4::new(0.0, 0.12, -0.45, 0.0)];
    let mut rng = Rng::new(22);
    let belt = |speed| Belt {
        direction: [1.0, 0.0],
        speed,
        window_start: -0.1,
        window_end: 0.1,
    };
    let cell = |speed| Cell {
        belt: belt(speed),
        home: places[0],
        places: &places,
        pick: cell_spec(),
        release: 0.02,
        limits: ArmLimits::default(),
    };
    // Sparse items on a slow belt: all picked.
    let sparse = items(&mut rng, 20, 1.0);
    let run = simulate(&robot, &cell(0.1), &sparse, |_, _| {}).unwrap();
    assert_eq!((run.picked, run.missed), (20, 0));
    // Dense items on a fast belt: some leave the window unpicked.
    let dense = items(&mut rng, 60, 0.08);
    let mut reasons = Vec::new();
    let run = simulate(&robot, &cell(1.0), &dense, |_, o| {
        if let Outcome::Missed(e) = o {
            reasons.push(*e)
        }
    })
    .unwrap();
    assert!(run.missed > 0 && run.picked > 0);
    assert_eq!(
        reasons
            .iter()
            .filter(|e| **e
                == Error::Infeasible {
                    limit: Limit::ReachWindow
                })
            .count(),
        run.missed_window
    );
    // Bad cells are named.
    let mut unsorted = sparse.clone();
    unsorted.swap(0, 1);
    let e = simulate(&robot, &cell(0.1), &unsorted, |_, _| {}).unwrap_err();
    assert_eq!(e.param().unwrap(), "latch");
    let none: [Vector4<f64>; 0] = [];
    let bad = Cell {
        places: &none,
        ..cell(0.1)
    };
    assert_eq!(
        simulate(&robot, &bad, &sparse, |_, _| {})
            .unwrap_err()
            .param()
            .unwrap(),
        "places"
    );
}
