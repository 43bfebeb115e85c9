//! The gate move with interpolation superposition: continuity, limits,
//! end points, timing (eq. 18-20 and its generalization) and the paper's
//! standard case.

use nalgebra::Vector4;
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::plan::LegLimit;
use rrss_core::{Error, GateLegs, GateMove, GatePlan, GateSpec, Law, Leg, LegSpec, Param};
use rrss_tests::{standard_legs, Rng};

const DT: f64 = 1e-4;

/// A random gate inside the default workspace: pick and place at
/// different heights, any horizontal direction, a rotation, every law,
/// and its own peak acceleration on each leg.
fn random_plan(rng: &mut Rng) -> (GatePlan<f64>, GateSpec<f64>) {
    let pose = |rng: &mut Rng| {
        Vector4::new(
            rng.range(-0.2, 0.2),
            rng.range(-0.2, 0.2),
            rng.range(-0.5, -0.4),
            rng.range(-0.3, 0.3),
        )
    };
    let (pick, place) = (pose(rng), pose(rng));
    let lift = (place.z - pick.z).max(0.0) + rng.range(0.005, 0.06);
    let gate = GateMove { pick, place, lift };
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
    let k = legs.k_mix_min() + (1.0 - legs.k_mix_min()) * rng.unit();
    (GatePlan::new(legs, k).unwrap(), spec)
}

/// Per-component bounds on |v|, |a| and |j| of the superposed move: the
/// sum over the legs of each leg's peak times its direction component
/// (None for j when a leg's acceleration jumps).
fn bounds(plan: &GatePlan<f64>) -> (Vector4<f64>, Vector4<f64>, Option<Vector4<f64>>) {
    let (mut v, mut a, mut j) = (Vector4::zeros(), Vector4::zeros(), Some(Vector4::zeros()));
    for leg in &plan.legs().legs {
        let p = leg.profile.peaks();
        let d = leg.direction.abs();
        v += d * p.v;
        a += d * p.a;
        j = j.zip(p.j).map(|(j, pj)| j + d * pj);
    }
    (v, a, j)
}

#[test]
fn superposed_moves_are_continuous_within_limits_and_rest_at_the_ends() {
    let mut rng = Rng::new(31);
    for _ in 0..300 {
        let (plan, spec) = random_plan(&mut rng);
        let gate = plan.legs().gate;
        let (vb, ab, jb) = bounds(&plan);
        let t_end = plan.duration();
        let start = plan.state(0.0);
        assert_eq!(start.pose, gate.pick);
        assert!(
            start.velocity.amax() == 0.0 && start.acceleration.amax() < 1e-9 * ab.amax().max(1.0)
        );
        let end = plan.state(t_end);
        assert_eq!(end.pose, gate.place);
        assert!(end.velocity.amax() == 0.0 && end.acceleration.amax() == 0.0);
        // Just before the end the state tends to rest.
        let before = plan.state(t_end * (1.0 - 1e-9));
        assert!((before.pose - gate.place).amax() < 1e-9 && before.velocity.amax() < 1e-6);

        let mut prev = start;
        let n = (t_end / DT).ceil() as usize;
        for i in 1..=n {
            let s = plan.state((i as f64 * DT).min(t_end));
            // Mean-value bounds: |p(t + h) - p(t)| <= h max|v| on the step.
            for c in 0..4 {
                let dp = (s.pose[c] - prev.pose[c]).abs();
                assert!(
                    dp <= DT * (prev.velocity[c].abs() + ab[c] * DT) * (1.0 + 1e-9) + 1e-15,
                    "pose jump {dp}"
                );
                let dv = (s.velocity[c] - prev.velocity[c]).abs();
                match jb {
                    Some(jb) => {
                        assert!(
                            dv <= DT * (prev.acceleration[c].abs() + jb[c] * DT) * (1.0 + 1e-9)
                                + 1e-12,
                            "velocity jump {dv}"
                        );
                        let da = (s.acceleration[c] - prev.acceleration[c]).abs();
                        assert!(
                            da <= DT * jb[c] * (1.0 + 1e-9) + 1e-9,
                            "acceleration jump {da} > {}",
                            DT * jb[c]
                        );
                    }
                    None => assert!(
                        dv <= DT * ab[c] * (1.0 + 1e-9) + 1e-12,
                        "velocity jump {dv}"
                    ),
                }
                assert!(s.velocity[c].abs() <= vb[c] * (1.0 + 1e-9) + 1e-12);
            }
            // Each leg's Cartesian acceleration within its own limit: the
            // horizontal part and theta are the traverse alone, the
            // vertical part the lift or the descent (never both, eq. 19).
            let a = s.acceleration;
            let within = |x: f64, limit: f64| x <= limit * (1.0 + 1e-9) + 1e-12;
            assert!(
                within(a.xy().norm(), spec.traverse.a_max),
                "{} > {}",
                a.xy().norm(),
                spec.traverse.a_max
            );
            assert!(within(a.w.abs(), spec.rotation_a_max));
            let t = (i as f64 * DT).min(t_end);
            let vertical = if t <= plan.starts()[2] {
                spec.lift.a_max
            } else {
                spec.descent.a_max
            };
            assert!(within(a.z.abs(), vertical));
            prev = s;
        }
    }
}

#[test]
fn the_pose_alone_is_the_pose_of_the_state() {
    let mut rng = Rng::new(34);
    for _ in 0..300 {
        let (plan, _) = random_plan(&mut rng);
        for i in 0..=200 {
            let t = plan.duration() * (i as f64 / 200.0) * 1.01 - 1e-3;
            assert_eq!(plan.pose(t), plan.state(t).pose, "t = {t}");
        }
    }
}

#[test]
fn leg_accelerations_keep_their_specified_limits() {
    let mut rng = Rng::new(32);
    for _ in 0..300 {
        let (plan, _) = random_plan(&mut rng);
        let gate = plan.legs().gate;
        let legs = &plan.legs().legs;
        // Lift and descent are vertical; the traverse turns theta with the
        // same law, so its progress in theta follows its progress in xy.
        assert!(legs[0].direction.xy().norm() == 0.0 && legs[2].direction.xy().norm() == 0.0);
        let d = gate.place - gate.pick;
        for f in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let s = legs[1].profile.state(f * legs[1].duration()).s;
            let step = legs[1].direction * s;
            if d.xy().norm() > 1e-6 && d.w.abs() > 1e-6 {
                assert!((step.xy().norm() / d.xy().norm() - step.w / d.w).abs() < 1e-12);
            }
        }
    }
    // A spec with known limits: each planned leg peaks exactly at its a_max
    // (per axis for the traverse) unless the rotation leads.
    let gate = GateMove::standard(-0.45);
    let spec = GateSpec {
        lift: LegSpec {
            law: Law::Polynomial345,
            a_max: 10.0,
            v_max: None,
        },
        traverse: LegSpec {
            law: Law::corrected345(),
            a_max: 30.0,
            v_max: None,
        },
        descent: LegSpec {
            law: Law::Cycloidal,
            a_max: 20.0,
            v_max: None,
        },
        rotation_a_max: 100.0,
        rotation_v_max: None,
    };
    let legs = GateLegs::<f64>::plan(&gate, &spec).unwrap();
    for (leg, a) in legs.legs.iter().zip([10.0f64, 30.0, 20.0]) {
        let peak = (leg.profile.peaks().a * leg.direction.xyz().norm() - a).abs();
        assert!(peak < 1e-9 * a, "leg peak off by {peak}");
    }
}

/// Largest |v| and |a| of the translation and of theta along a leg,
/// sampled densely: ((v_xyz, a_xyz), (v_theta, a_theta)).
fn leg_axis_peaks(leg: &Leg<f64>) -> ((f64, f64), (f64, f64)) {
    let (mut lin, mut rot) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
    let n = 20_000;
    for i in 0..=n {
        let m = leg.profile.state(leg.duration() * i as f64 / n as f64);
        let (v, a) = (leg.direction * m.v, leg.direction * m.a);
        lin = (lin.0.max(v.xyz().norm()), lin.1.max(a.xyz().norm()));
        rot = (rot.0.max(v.w.abs()), rot.1.max(a.w.abs()));
    }
    (lin, rot)
}

#[test]
fn every_axis_of_the_traverse_keeps_its_limits() {
    // The reproducers: the rotation's velocity limit stretches the
    // traverse (the translation once reached 100 m/s^2 against 25), and a
    // translation velocity limit stretches it the other way (the rotation
    // once reached 83 rad/s^2 against 30).
    let mut gate = GateMove::standard(-0.45);
    gate.place.w = 0.3;
    let mut spec = GateSpec::uniform(Law::corrected345(), 25.0);
    spec.rotation_v_max = Some(0.2);
    let legs = GateLegs::plan(&gate, &spec).unwrap();
    let ((_, a), (v_th, _)) = leg_axis_peaks(&legs.legs[1]);
    assert!(a <= 25.0 * (1.0 + 1e-9), "translation {a} m/s^2 > 25");
    assert!(v_th <= 0.2 * (1.0 + 1e-9), "rotation {v_th} rad/s > 0.2");
    assert_eq!(legs.legs[1].binding, LegLimit::RotationVelocity);
    gate.place.w = 1.0;
    let mut spec = GateSpec::uniform(Law::corrected345(), 25.0);
    spec.traverse.v_max = Some(0.5);
    spec.rotation_a_max = 30.0;
    let legs = GateLegs::plan(&gate, &spec).unwrap();
    let ((v, _), (_, a_th)) = leg_axis_peaks(&legs.legs[1]);
    assert!(a_th <= 30.0 * (1.0 + 1e-9), "rotation {a_th} rad/s^2 > 30");
    assert!(v <= 0.5 * (1.0 + 1e-9), "translation {v} m/s > 0.5");
    assert_eq!(legs.legs[1].binding, LegLimit::TranslationVelocity);

    // Random traverses with every law and limits on both axes: each axis
    // within its limits, and the leading axis at one of its limits.
    let mut rng = Rng::new(35);
    for _ in 0..300 {
        let law = Law::from_name(LAW_NAMES[(rng.unit() * 7.0) as usize]).unwrap();
        let mut gate = GateMove::standard(-0.45);
        gate.place.x = rng.range(-0.15, 0.3);
        gate.place.w = rng.range(-1.5, 1.5);
        let maybe =
            |rng: &mut Rng, lo: f64, hi: f64| (rng.unit() < 0.7).then(|| rng.log_range(lo, hi));
        let spec = GateSpec {
            traverse: LegSpec {
                law,
                a_max: rng.range(5.0, 40.0),
                v_max: maybe(&mut rng, 0.1, 3.0),
            },
            rotation_a_max: rng.log_range(5.0, 300.0),
            rotation_v_max: maybe(&mut rng, 0.1, 20.0),
            ..GateSpec::uniform(law, 25.0)
        };
        let leg = GateLegs::plan(&gate, &spec).unwrap().legs[1];
        let ((v, a), (v_th, a_th)) = leg_axis_peaks(&leg);
        let within = |x: f64, limit: Option<f64>| limit.is_none_or(|l| x <= l * (1.0 + 1e-9));
        assert!(
            within(a, Some(spec.traverse.a_max)),
            "{a} > {}",
            spec.traverse.a_max
        );
        assert!(
            within(v, spec.traverse.v_max),
            "{v} > {:?}",
            spec.traverse.v_max
        );
        assert!(
            within(a_th, Some(spec.rotation_a_max)),
            "{a_th} > {}",
            spec.rotation_a_max
        );
        assert!(
            within(v_th, spec.rotation_v_max),
            "{v_th} > {:?}",
            spec.rotation_v_max
        );
        // The binding limit is reached (to the sampling's resolution).
        let at = |x: f64, limit: Option<f64>| limit.is_some_and(|l| x >= l * (1.0 - 1e-3));
        let reached = match leg.binding {
            LegLimit::TranslationAcceleration => at(a, Some(spec.traverse.a_max)),
            LegLimit::TranslationVelocity => at(v, spec.traverse.v_max),
            LegLimit::RotationAcceleration => at(a_th, Some(spec.rotation_a_max)),
            LegLimit::RotationVelocity => at(v_th, spec.rotation_v_max),
        };
        assert!(reached, "{:?} not reached: {leg:?}", leg.binding);
    }
}

#[test]
fn a_lift_to_exactly_the_place_height_has_no_descent() {
    // -0.45 + 0.03 rounds below -0.42: the traverse is at the place height
    // to rounding, not below it.
    let (z0, lift, z1) = (std::hint::black_box(-0.45f64), 0.03, -0.42);
    assert!(z0 + lift < z1);
    let gate = GateMove {
        pick: Vector4::new(-0.15, 0.0, -0.45, 0.0),
        place: Vector4::new(0.15, 0.0, -0.42, 0.0),
        lift: 0.03,
    };
    assert_eq!(gate.validate(), Ok(()));
    assert_eq!(gate.descent(), 0.0);
    let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    assert_eq!(legs.legs[2].duration(), 0.0);
    let plan = GatePlan::new(legs, 1.0).unwrap();
    assert_eq!(plan.state(plan.duration()).pose, gate.place);
    // A real shortfall, a micrometre below, is still refused.
    let low = GateMove {
        lift: 0.03 - 1e-6,
        ..gate
    };
    assert!(low.validate().unwrap_err().to_string().contains("lift"));
    // f32 likewise.
    let gate32 = GateMove::<f32> {
        pick: Vector4::new(-0.15, 0.0, -0.45, 0.0),
        place: Vector4::new(0.15, 0.0, -0.42, 0.0),
        lift: 0.03,
    };
    assert_eq!(gate32.validate(), Ok(()));
}

#[test]
fn set_k_mix_is_a_new_plan_in_place_and_an_error_changes_nothing() {
    let mut rng = Rng::new(34);
    for _ in 0..200 {
        let (plan, _) = random_plan(&mut rng);
        let legs = *plan.legs();
        let k = legs.k_mix_min() + (1.0 - legs.k_mix_min()) * rng.unit();
        let mut moved = plan;
        moved.set_k_mix(k).unwrap();
        assert_eq!(moved, GatePlan::new(legs, k).unwrap());
        for bad in [f64::NAN, 1.0 + 1e-6, legs.k_mix_min() - 1e-3] {
            let before = moved;
            assert_eq!(moved.set_k_mix(bad), GatePlan::new(legs, bad).map(|_| ()));
            assert_eq!(moved, before);
        }
    }
}

#[test]
fn timing_follows_eq_18_to_20_generalized_to_unequal_legs() {
    let mut rng = Rng::new(33);
    for _ in 0..1000 {
        let (plan, _) = random_plan(&mut rng);
        let [t1, t2, t3] = plan.legs().durations();
        let k = plan.k_mix();
        let [s1, s2, s3] = plan.starts();
        assert_eq!(s1, 0.0);
        assert!((s2 - k * t1).abs() < 1e-15);
        // The second overlap mirrors the first: (1 - k) T3.
        assert!((s3 - (k * t1 + t2 - (1.0 - k) * t3)).abs() < 1e-14);
        assert!((plan.duration() - (k * (t1 + t3) + t2)).abs() < 1e-14);
        // The descent never starts before the lift ends (eq. 19).
        assert!(s3 >= t1 - 1e-14);
    }
    // At the lower bound the descent starts exactly when the lift ends;
    // below it the plan is refused, naming k_mix.
    let gate = GateMove {
        pick: Vector4::new(0.0, 0.0, -0.5, 0.0),
        place: Vector4::new(0.05, 0.0, -0.45, 0.0),
        lift: 0.08,
    };
    let legs = GateLegs::<f64>::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0)).unwrap();
    let [t1, t2, t3] = legs.durations();
    assert!(t1 != t3);
    let k_min = 1.0 - t2 / (t1 + t3);
    assert!(k_min > 0.0 && (legs.k_mix_min() - k_min).abs() < 1e-15);
    let plan = GatePlan::new(legs, k_min).unwrap();
    assert!((plan.starts()[2] - t1).abs() < 1e-12);
    let e = GatePlan::new(legs, k_min - 1e-6).unwrap_err();
    assert!(e.to_string().contains("k_mix"), "{e}");
    assert!(GatePlan::new(legs, 1.0 + 1e-6).is_err());
    assert_eq!(
        GatePlan::new(legs, f64::NAN),
        Err(Error::NonFinite {
            param: Param::new("k_mix")
        })
    );
}

#[test]
fn the_reversed_gate_runs_the_same_path_backwards() {
    // Symmetric laws and equal lift and descent: the way back at the same
    // k_mix is the forward move in reverse time.
    let (_, legs) = standard_legs();
    let back = GateLegs::plan(
        &legs.gate.reversed(),
        &GateSpec::uniform(Law::corrected345(), 25.0),
    )
    .unwrap();
    for k in [0.5, 0.73, 1.0] {
        let (f, b) = (
            GatePlan::new(legs, k).unwrap(),
            GatePlan::new(back, k).unwrap(),
        );
        assert!((f.duration() - b.duration()).abs() < 1e-15);
        for i in 0..=100 {
            let t = f.duration() * i as f64 / 100.0;
            assert!((f.pose(t) - b.pose(f.duration() - t)).amax() < 1e-12);
        }
    }
}

#[test]
fn the_papers_standard_case() {
    // Leg durations from the law's definition: T = sqrt(Ca L / a) with
    // the 345-corrected trapezoid's Ca = 80 / (7 sqrt 3 + 5) at T_M = 2 T_M345.
    let (_, legs) = standard_legs();
    let ca = 80.0 / (7.0 * 3f64.sqrt() + 5.0);
    let t1 = (ca * 0.025 / 25.0).sqrt();
    let t2 = (ca * 0.300 / 25.0).sqrt();
    let [d1, d2, d3] = legs.durations();
    assert!((d1 - t1).abs() < 1e-12 && (d3 - t1).abs() < 1e-12 && (d2 - t2).abs() < 1e-12);
    let unblended = GatePlan::new(legs, 1.0).unwrap().duration();
    let blended = GatePlan::new(legs, 0.73).unwrap().duration();
    assert!((unblended - (2.0 * t1 + t2)).abs() < 1e-12);
    assert!((blended - (t2 + 2.0 * 0.73 * t1)).abs() < 1e-12);
    // Beside the paper's 0.377 s and 0.336 s (docs/paper-errata.md): the
    // superposed time agrees to the printed digits, the unblended one is
    // 3.5 ms shorter.
    assert!((unblended - 0.3735).abs() < 5e-5, "{unblended}");
    assert!((blended - 0.3366).abs() < 5e-5, "{blended}");
    assert!((blended - 0.336).abs() < 1e-3 && (unblended - 0.377).abs() < 4e-3);
}

#[test]
fn bad_gates_are_refused_naming_the_parameter() {
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let ok = GateMove::standard(-0.45);
    let cases = [
        (GateMove { lift: -0.01, ..ok }, "lift"),
        (
            GateMove {
                pick: Vector4::new(f64::NAN, 0.0, -0.45, 0.0),
                ..ok
            },
            "pick",
        ),
        (
            GateMove {
                place: Vector4::new(0.1, 0.0, -0.3, 0.0),
                ..ok
            },
            "lift",
        ),
    ];
    for (gate, name) in cases {
        let e = GateLegs::plan(&gate, &spec).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let e = GateLegs::plan(
        &ok,
        &GateSpec {
            rotation_a_max: 0.0,
            ..spec
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("rotation_a_max"), "{e}");
    let e = GateLegs::plan(&ok, &GateSpec::uniform(Law::corrected345(), -1.0)).unwrap_err();
    assert!(e.to_string().contains("a_max"), "{e}");
    // A move without horizontal travel is valid: the traverse has zero
    // duration and the path is up and down.
    let vertical = GateMove {
        place: ok.pick,
        ..ok
    };
    let legs = GateLegs::plan(&vertical, &spec).unwrap();
    assert_eq!(legs.durations()[1], 0.0);
    let plan = GatePlan::new(legs, 1.0).unwrap();
    assert!((plan.pose(plan.duration() / 2.0).z - (ok.pick.z + ok.lift)).abs() < 1e-12);
}

#[test]
fn moves_outside_the_working_range_name_pick_place_or_lift() {
    // Issue 19 item 10: huge coordinates were refused as
    // "distance must be finite", a parameter the caller never passed.
    let spec = GateSpec::uniform(Law::corrected345(), 25.0);
    let ok = GateMove::standard(-0.45);
    let at = |x: f64| Vector4::new(x, 0.0, -0.45, 0.0);
    let cases = [
        (
            GateMove {
                pick: at(1e300),
                ..ok
            },
            "pick",
        ),
        (
            GateMove {
                place: at(-1e300),
                ..ok
            },
            "place",
        ),
        (
            GateMove {
                pick: at(f64::MAX),
                place: at(-f64::MAX),
                ..ok
            },
            "pick",
        ),
        // Coordinates inside the range, the traverse beyond it.
        (
            GateMove {
                pick: at(6e11),
                place: at(-6e11),
                ..ok
            },
            "place",
        ),
        // A traverse too short to plan at 25 m/s^2 (it would last 1e-16 s).
        (
            GateMove {
                pick: at(0.0),
                place: at(1e-31),
                ..ok
            },
            "place",
        ),
        // A lift too short, or too long.
        (GateMove { lift: 1e-30, ..ok }, "lift"),
        (GateMove { lift: 1e300, ..ok }, "lift"),
    ];
    for (gate, name) in cases {
        let e = GateLegs::plan(&gate, &spec).unwrap_err();
        assert_eq!(e.param(), Some(Param::new(name)), "{gate:?}: {e}");
    }
    // A descent too short for its acceleration limit.
    let mut fast = spec;
    fast.descent.a_max = 1e11;
    let low = GateMove {
        place: Vector4::new(0.15, 0.0, -0.45 + 0.025 - 1e-15, 0.0),
        ..ok
    };
    assert_eq!(
        GateLegs::plan(&low, &fast).unwrap_err().param().unwrap(),
        "place"
    );
    // Limits outside the working range name themselves, with their leg.
    let mut bad = spec;
    bad.traverse.a_max = 1e155;
    let e = GateLegs::plan(&ok, &bad).unwrap_err();
    assert_eq!(e.param().unwrap(), "traverse.a_max", "{e}");
    for (rot_a, rot_v, name) in [
        (f64::MAX, None, "rotation_a_max"),
        (100.0, Some(f64::MAX), "rotation_v_max"),
    ] {
        let bad = GateSpec {
            rotation_a_max: rot_a,
            rotation_v_max: rot_v,
            ..spec
        };
        let e = GateLegs::plan(&ok, &bad).unwrap_err();
        assert_eq!(e.param().unwrap(), name, "{e}");
    }
    // Random gates with extreme coordinates and limits: a refusal never
    // names a leg's distance.
    let mut rng = Rng::new(1010);
    for _ in 0..20_000 {
        let v = |rng: &mut Rng| {
            let x = rng.log_range(1e-40, 1e40);
            if rng.unit() < 0.5 {
                -x
            } else {
                x
            }
        };
        let gate = GateMove {
            pick: Vector4::new(v(&mut rng), v(&mut rng), v(&mut rng), v(&mut rng)),
            place: Vector4::new(v(&mut rng), v(&mut rng), v(&mut rng), v(&mut rng)),
            lift: v(&mut rng).abs(),
        };
        let spec = GateSpec::uniform(Law::corrected345(), rng.log_range(1e-20, 1e20));
        if let Err(e) = GateLegs::plan(&gate, &spec) {
            let p = e.param().map(|p| p.name);
            assert!(
                p != Some("distance") && p != Some("duration"),
                "{gate:?}: {e}"
            );
        }
    }
}

#[test]
fn legs_too_short_for_the_scalar_to_resolve_beside_the_others_are_refused() {
    // In f32 a 500 s traverse (its rotation limit 1e-5 rad/s^2) beside
    // lifts of a tenth of a second: times resolve to 6e-5 s there, and
    // the arm jerk's peak in the lift's short pieces was missed by 16 %.
    let gate = GateMove::<f32> {
        pick: Vector4::new(-0.112_051_55, -0.196_820_59, -0.418_353_53, 0.351_469_1),
        place: Vector4::new(-0.153_155_1, -0.100_011_155, -0.494_175_76, 0.0),
        lift: 0.057_627_59,
    };
    let mut spec = GateSpec::uniform(Law::corrected345(), 8.0f32);
    spec.rotation_a_max = 9.596_458e-6;
    let e = GateLegs::plan(&gate, &spec).unwrap_err();
    assert_eq!(e.param().unwrap(), "rotation_a_max", "{e}");
    // The same in f64 resolves.
    let g64 = GateMove::<f64> {
        pick: gate.pick.map(f64::from),
        place: gate.place.map(f64::from),
        lift: f64::from(gate.lift),
    };
    let mut s64 = GateSpec::uniform(Law::corrected345(), 8.0);
    s64.rotation_a_max = 9.596_458e-6;
    GateLegs::plan(&g64, &s64).unwrap();
    // A 345-corrected leg whose short 3-4-5 pieces sit at the ends of a
    // long cruise names its lambda1.
    let mut spec = GateSpec::uniform(Law::Corrected345 { lambda1: 1e-6f32 }, 25.0);
    spec.traverse.v_max = Some(1e-3);
    let flat = GateMove {
        lift: 0.0,
        ..GateMove::standard(-0.45f32)
    };
    let e = GateLegs::plan(&flat, &spec).unwrap_err();
    assert_eq!(e.param().unwrap(), "traverse.lambda1", "{e}");
}
