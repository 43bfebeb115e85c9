//! The core's name tables (laws, k_mix rules, branches, legs): every
//! entry round-trips through `name`/`from_name`, the spellings users type
//! stay as they are, and the serde names (feature `serde`) are the
//! tables' names.

use rrss_core::motion::law::LAW_NAMES;
use rrss_core::{
    ArmLimits, Branch, Clearance, Constraints, Geometry, KMix, KMixRule, Law, LegId, RobotLimits,
};
use serde_json::{json, Value};

#[test]
fn laws_round_trip_through_their_names() {
    let all = Law::<f64>::all();
    assert_eq!(all.len(), LAW_NAMES.len());
    for (i, law) in all.into_iter().enumerate() {
        assert_eq!(law.index(), i);
        assert_eq!(law.name(), LAW_NAMES[i]);
        assert_eq!(Law::from_name(law.name()), Some(law), "{}", law.name());
        assert_eq!(
            Law::<f32>::from_name(law.name()).map(|l| l.name()),
            Some(law.name())
        );
    }
    assert_eq!(
        Law::<f64>::from_name("345-corrected"),
        Some(Law::corrected345())
    );
    for bad in ["", "345 ", "Cycloidal", "345_corrected", "trapezoid"] {
        assert_eq!(Law::<f64>::from_name(bad), None, "{bad:?}");
    }
}

#[test]
fn kmix_rules_round_trip_through_their_names() {
    for (i, rule) in KMixRule::ALL.into_iter().enumerate() {
        assert_eq!(rule.name(), KMixRule::NAMES[i]);
        assert_eq!(KMixRule::from_name(rule.name()), Some(rule));
        assert_eq!(rule.chooses(), rule != KMixRule::Fixed);
    }
    let kmix: [KMix<f64>; 4] = [
        KMix::Constrained(Constraints {
            arms: ArmLimits::default(),
            clearance: None,
        }),
        KMix::Entropy,
        KMix::EntropyLiteral,
        KMix::Fixed(0.73),
    ];
    let rules: Vec<KMixRule> = kmix.iter().map(KMix::rule).collect();
    assert_eq!(rules, KMixRule::ALL);
    assert_eq!(KMixRule::from_name("entropy_literal"), None);
}

#[test]
fn branches_and_legs_round_trip_through_their_names() {
    for (i, b) in Branch::ALL.into_iter().enumerate() {
        assert_eq!(b.name(), Branch::NAMES[i]);
        assert_eq!(Branch::from_name(b.name()), Some(b));
    }
    for (i, leg) in LegId::ALL.into_iter().enumerate() {
        assert_eq!((leg.name(), leg.index()), (LegId::NAMES[i], i));
        assert_eq!(LegId::from_name(leg.name()), Some(leg));
    }
    assert_eq!(Branch::from_name("elbow_out"), None);
}

/// What users type today (the CLI's flags, the robot file, the Python
/// keywords): renaming an entry breaks their files and scripts.
#[test]
fn the_spellings_users_type_are_kept() {
    assert_eq!(
        LAW_NAMES,
        [
            "345",
            "4567",
            "cycloidal",
            "modified-sine",
            "modified-trapezoid",
            "constant-acceleration",
            "345-corrected",
        ]
    );
    assert_eq!(
        KMixRule::NAMES,
        ["constrained", "entropy", "entropy-literal", "fixed"]
    );
    assert_eq!(Branch::NAMES, ["elbow-out", "elbow-in"]);
    assert_eq!(LegId::NAMES, ["lift", "traverse", "descent"]);
}

#[test]
fn serde_names_are_the_tables_names() {
    for b in Branch::ALL {
        let v = serde_json::to_value(b).unwrap();
        assert_eq!(v, Value::String(b.name().into()));
        assert_eq!(serde_json::from_value::<Branch>(v).unwrap(), b);
    }
    for r in KMixRule::ALL {
        let v = serde_json::to_value(r).unwrap();
        assert_eq!(v, Value::String(r.name().into()));
        assert_eq!(serde_json::from_value::<KMixRule>(v).unwrap(), r);
    }
    // KMix: the unit rules are their names, the others a one-key object
    // named by the rule.
    let kmix: [KMix<f64>; 5] = [
        KMix::Constrained(Constraints {
            arms: ArmLimits::default(),
            clearance: Some(Clearance {
                z_min: -0.4,
                radius: 0.02,
            }),
        }),
        KMix::Constrained(Constraints {
            arms: ArmLimits {
                qd_max: 3.0,
                qdd_max: 40.0,
                ..ArmLimits::default()
            },
            clearance: None,
        }),
        KMix::Entropy,
        KMix::EntropyLiteral,
        KMix::Fixed(0.73),
    ];
    for k in kmix {
        let v = serde_json::to_value(k).unwrap();
        let tag = match &v {
            Value::String(s) => s.clone(),
            Value::Object(m) if m.len() == 1 => m.keys().next().unwrap().clone(),
            other => panic!("{other}"),
        };
        assert_eq!(tag, k.rule().name(), "{v}");
        assert_eq!(serde_json::from_value::<KMix<f64>>(v).unwrap(), k);
    }
    assert_eq!(
        serde_json::to_value(KMix::Fixed(0.5)).unwrap(),
        json!({"fixed": 0.5})
    );
    // Laws: the name, and the 345-corrected law with its lambda1.
    for law in Law::<f64>::all() {
        let v = serde_json::to_value(law).unwrap();
        match law {
            Law::Corrected345 { lambda1 } => {
                assert_eq!(v, json!({ law.name(): { "lambda1": lambda1 } }))
            }
            _ => assert_eq!(v, Value::String(law.name().into())),
        }
        assert_eq!(serde_json::from_value::<Law<f64>>(v.clone()).unwrap(), law);
        let f32_law: Law<f32> = serde_json::from_value(v).unwrap();
        assert_eq!(f32_law.name(), law.name());
    }
    let custom: Law<f64> =
        serde_json::from_value(json!({"345-corrected": {"lambda1": 0.3}})).unwrap();
    assert_eq!(custom, Law::Corrected345 { lambda1: 0.3 });
    let e = serde_json::from_value::<Law<f64>>(json!("trapezoid")).unwrap_err();
    assert!(e.to_string().contains("modified-trapezoid"), "{e}");
    assert!(serde_json::from_value::<Law<f64>>(json!({"345-corrected": {"lambda": 0.3}})).is_err());
    assert!(serde_json::from_value::<Law<f64>>(json!({"cycloidal": {"lambda1": 0.3}})).is_err());
    assert!(serde_json::from_value::<Branch>(json!("ElbowOut")).is_err());
}

#[test]
fn robot_tables_are_fields_with_defaults() {
    let g = Geometry::<f64>::default();
    // The fields in the order of the paper's symbols (the robot file's order).
    let text = serde_json::to_string(&g).unwrap();
    let at = |k: &str| text.find(&format!("\"{k}\":")).unwrap();
    let keys = ["r1", "r2", "l1", "l2", "zeta1", "zeta2", "zeta3"];
    assert!(keys.windows(2).all(|w| at(w[0]) < at(w[1])), "{text}");
    let v = serde_json::to_value(g).unwrap();
    assert_eq!(v.as_object().unwrap().len(), keys.len());
    assert_eq!(serde_json::from_value::<Geometry<f64>>(v).unwrap(), g);
    // Missing fields are the default's; unknown ones are refused.
    let partial: Geometry<f64> = serde_json::from_value(json!({"l2": 0.5})).unwrap();
    assert_eq!(partial, Geometry { l2: 0.5, ..g });
    assert!(serde_json::from_value::<Geometry<f64>>(json!({"l3": 0.5})).is_err());

    let l = RobotLimits::<f64>::default();
    let v = serde_json::to_value(l).unwrap();
    assert_eq!(v["branch"], json!("elbow-out"));
    assert_eq!(serde_json::from_value::<RobotLimits<f64>>(v).unwrap(), l);
    let elbow_in: RobotLimits<f64> = serde_json::from_value(json!({"branch": "elbow-in"})).unwrap();
    assert_eq!(
        elbow_in,
        RobotLimits {
            branch: Branch::ElbowIn,
            ..l
        }
    );
    let a: ArmLimits<f32> = serde_json::from_value(json!({"qdd_max": 90.0})).unwrap();
    assert_eq!(
        a,
        ArmLimits {
            qdd_max: 90.0,
            ..ArmLimits::default()
        }
    );
    assert!(serde_json::from_value::<ArmLimits<f64>>(json!({"qd": 1.0})).is_err());
}
