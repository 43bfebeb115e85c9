//! Every error names what is wrong as data: the parameter (with the leg
//! of a gate move it belongs to), the chain or the limit; its sentence
//! starts with that name. No caller needs to read the text.

use nalgebra::Vector4;
use rrss_core::kmix::{self, DEFAULT_DK};
use rrss_core::plan::scaling::fastest;
use rrss_core::{
    ArmLimits, Constraints, Error, GateLegs, GateMove, GateSpec, Geometry, Law, LegId, Limit,
    Param, Robot, RobotLimits, Setpoints,
};
use serde_json::Value;

fn standard() -> (Robot<f64>, GateMove<f64>, GateSpec<f64>) {
    let robot = Robot::default();
    let gate = GateMove::standard(robot.limits().work_plane_z);
    (robot, gate, GateSpec::uniform(Law::corrected345(), 25.0))
}

/// The error names `param` (as text, `traverse.a_max`) and says so first.
fn names(e: Error, param: &str) {
    let p = e
        .param()
        .unwrap_or_else(|| panic!("{e:?} has no parameter"));
    assert!(p == param, "{e:?}: {p} is not {param}");
    assert_eq!(p.to_string(), param);
    assert!(e.to_string().starts_with(&format!("{param} ")), "{e}");
}

#[test]
fn a_legs_limits_and_law_name_the_leg() {
    let (_, gate, spec) = standard();
    for leg in LegId::ALL {
        type Edit = fn(&mut rrss_core::LegSpec<f64>);
        type Kind = fn(&Error) -> bool;
        let edits: [(Edit, &str, Kind); 5] = [
            (
                |l| l.a_max = 0.0,
                "a_max",
                |e| matches!(e, Error::NotPositive { .. }),
            ),
            (
                |l| l.a_max = f64::NAN,
                "a_max",
                |e| matches!(e, Error::NonFinite { .. }),
            ),
            (
                |l| l.v_max = Some(-1.0),
                "v_max",
                |e| matches!(e, Error::NotPositive { .. }),
            ),
            (
                |l| l.v_max = Some(f64::INFINITY),
                "v_max",
                |e| matches!(e, Error::NonFinite { .. }),
            ),
            (
                |l| l.law = Law::Corrected345 { lambda1: 2.0 },
                "lambda1",
                |e| matches!(e, Error::OutOfRange { .. }),
            ),
        ];
        for (edit, name, kind) in edits {
            let mut s = spec;
            edit(match leg {
                LegId::Lift => &mut s.lift,
                LegId::Traverse => &mut s.traverse,
                LegId::Descent => &mut s.descent,
            });
            let e = GateLegs::plan(&gate, &s).unwrap_err();
            assert!(kind(&e), "{e:?}");
            assert_eq!(e.leg(), Some(leg), "{e:?}");
            assert_eq!(e.param().map(|p| p.name), Some(name));
            names(e, &format!("{}.{name}", leg.name()));
        }
    }
    // The paper's example: a bad traverse acceleration is traverse.a_max.
    let bad = GateSpec {
        traverse: rrss_core::LegSpec {
            a_max: -25.0,
            ..spec.traverse
        },
        ..spec
    };
    let e = GateLegs::plan(&gate, &bad).unwrap_err();
    assert_eq!(
        e,
        Error::NotPositive {
            param: Param::new("a_max").of_leg(LegId::Traverse)
        }
    );
    assert_eq!(e.to_string(), "traverse.a_max must be greater than zero");
}

#[test]
fn the_rotation_and_the_move_name_their_parameters() {
    let (_, gate, spec) = standard();
    let turn = GateMove {
        place: gate.place + Vector4::new(0.0, 0.0, 0.0, 0.5),
        ..gate
    };
    let rot_a = GateSpec {
        rotation_a_max: 0.0,
        ..spec
    };
    let rot_v = GateSpec {
        rotation_v_max: Some(-1.0),
        ..spec
    };
    for g in [gate, turn] {
        let e = GateLegs::plan(&g, &rot_a).unwrap_err();
        names(e, "rotation_a_max");
        assert_eq!(e.leg(), None);
        names(GateLegs::plan(&g, &rot_v).unwrap_err(), "rotation_v_max");
    }
    let nan = Vector4::new(f64::NAN, 0.0, -0.45, 0.0);
    let cases: [(GateMove<f64>, &str); 4] = [
        (GateMove { pick: nan, ..gate }, "pick"),
        (GateMove { place: nan, ..gate }, "place"),
        (
            GateMove {
                lift: -0.01,
                ..gate
            },
            "lift",
        ),
        (
            GateMove {
                place: gate.place + Vector4::new(0.0, 0.0, 0.1, 0.0),
                ..gate
            },
            "lift",
        ),
    ];
    for (g, param) in cases {
        names(GateLegs::plan(&g, &spec).unwrap_err(), param);
    }
    // The fastest-feasible scaling refuses a leg's velocity limit by its leg.
    let (robot, _, _) = standard();
    let cruise = GateSpec {
        descent: rrss_core::LegSpec {
            v_max: Some(1.0),
            ..spec.descent
        },
        ..spec
    };
    let e = fastest(&robot, &gate, &cruise, 1.0, &ArmLimits::default()).unwrap_err();
    names(e, "descent.v_max");
    let turning = GateSpec {
        rotation_v_max: Some(1.0),
        ..spec
    };
    let e = fastest(&robot, &gate, &turning, 1.0, &ArmLimits::default()).unwrap_err();
    names(e, "rotation_v_max");
}

/// Every field of the robot's tables is named by its own name: the names
/// come from serde (the fields), not from a list typed here.
#[test]
fn every_robot_field_is_named_by_its_field() {
    fn fields<S: serde::Serialize>(s: &S) -> Vec<String> {
        match serde_json::to_value(s).unwrap() {
            Value::Object(m) => m.keys().cloned().collect(),
            other => panic!("{other}"),
        }
    }
    /// `s` with `field` NaN, through serde: the other number fields keep
    /// their values, the rest (the branch) the default.
    fn with_nan<S: serde::Serialize + serde::de::DeserializeOwned>(s: &S, field: &str) -> S {
        use serde::de::value::{Error as ValueError, MapDeserializer};
        let v = serde_json::to_value(s).unwrap();
        let pairs: Vec<(String, f64)> = v
            .as_object()
            .unwrap()
            .iter()
            .filter_map(|(k, x)| Some((k.clone(), x.as_f64()?)))
            .map(|(k, x)| if k == field { (k, f64::NAN) } else { (k, x) })
            .collect();
        assert!(pairs.iter().any(|(k, _)| k == field), "{field}");
        S::deserialize(MapDeserializer::<_, ValueError>::new(pairs.into_iter())).unwrap()
    }
    let g = Geometry::<f64>::default();
    let geometry_fields = fields(&g);
    assert_eq!(geometry_fields.len(), 7);
    for f in &geometry_fields {
        let e = with_nan(&g, f).validate().unwrap_err();
        assert!(matches!(e, Error::NonFinite { .. }), "{f}: {e:?}");
        names(e, f);
    }
    let l = RobotLimits::<f64>::default();
    let limit_fields: Vec<String> = fields(&l).into_iter().filter(|f| f != "branch").collect();
    assert_eq!(limit_fields.len(), 5);
    for f in &limit_fields {
        names(with_nan(&l, f).validate().unwrap_err(), f);
    }
    let a = ArmLimits::<f64>::default();
    for f in &fields(&a) {
        names(with_nan(&a, f).validate().unwrap_err(), f);
    }
    // Two fields against each other: the one named is the one to change.
    let short = Geometry { l2: 0.1, ..g };
    let e = Robot::try_new(short, l).unwrap_err();
    assert_eq!(
        e,
        Error::OutOfRange {
            param: Param::new("l2"),
            reason: "must be longer than l1"
        }
    );
    assert_eq!(e.to_string(), "l2 must be longer than l1");
    names(Geometry { r2: 1.0, ..g }.validate().unwrap_err(), "r2");
    names(
        Geometry { zeta1: 1.0, ..g }.validate().unwrap_err(),
        "zeta1",
    );
    let e = RobotLimits {
        alpha_max: -2.0,
        ..l
    }
    .validate()
    .unwrap_err();
    names(e, "alpha_max");
}

#[test]
fn planning_and_streaming_name_their_parameters() {
    let (robot, gate, spec) = standard();
    let legs = GateLegs::plan(&gate, &spec).unwrap();
    let plan = rrss_core::GatePlan::new(legs, 0.8).unwrap();
    names(rrss_core::GatePlan::new(legs, 1.5).unwrap_err(), "k_mix");
    names(
        rrss_core::GatePlan::new(legs, f64::NAN).unwrap_err(),
        "k_mix",
    );
    names(kmix::grid_len(&legs, 0.0).unwrap_err(), "dk");
    names(kmix::grid_len(&legs, 1e-9).unwrap_err(), "dk");
    for dt in [0.0, f64::NAN, 1e-12] {
        names(Setpoints::new(&robot, &plan, dt).unwrap_err(), "dt");
    }
    names(
        rrss_core::Cycle::try_new(plan, plan, -1.0).unwrap_err(),
        "dwell",
    );
    // A limit no k_mix keeps: the limit and the parameter that sets it.
    let tight = Constraints {
        arms: ArmLimits {
            qd_max: 100.0,
            qdd_max: 10.0,
            ..ArmLimits::default()
        },
        clearance: None,
    };
    let e = kmix::constrained(&robot, &legs, &tight, DEFAULT_DK).unwrap_err();
    assert_eq!(e.limit(), Some(Limit::ArmAcceleration));
    assert_eq!(e.param(), Some(Param::new("qdd_max")));
    assert_eq!(e.param(), Some(Limit::ArmAcceleration.param()));
    assert!(e.to_string().contains("(qdd_max) violated"), "{e}");
    // A chain's error names the chain and no parameter.
    let e = robot
        .inverse(&Vector4::new(0.0, 0.0, -2.0, 0.0))
        .unwrap_err();
    assert_eq!((e.chain(), e.param(), e.leg()), (Some(1), None, None));
}
