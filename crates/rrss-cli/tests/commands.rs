//! `rrss robot`, `moves`, `kmix`, `laws` and `plot` against independent
//! truths: the config crate, the core, textbook coefficients, XML.

mod common;

use common::{close, rrss, Csv, DRIVE_ROBOT};
use nalgebra::Vector4;
use rrss_config::Config;
use rrss_core::{arm_peaks, GateLegs, GateMove, GatePlan, GateSpec, Law, Robot};
use serde_json::Value;
use std::fs;

fn json(args: &[&str], dir: &std::path::Path) -> Value {
    let a = rrss(dir).args(args).assert().success();
    serde_json::from_slice(&a.get_output().stdout).unwrap()
}

#[test]
fn robot_prints_the_default_robot_file() {
    let dir = tempfile::tempdir().unwrap();
    let a = rrss(dir.path()).arg("robot").assert().success();
    let text = String::from_utf8(a.get_output().stdout.clone()).unwrap();
    for key in [
        "[geometry]",
        "r1 =",
        "r2 =",
        "l1 =",
        "l2 =",
        "zeta1 =",
        "zeta2 =",
        "zeta3 =",
        "[limits]",
        "[arm_limits]",
        "qd_max =",
        "[drive]",
        "counts_per_rev =",
        "gear_ratio =",
        "sign =",
        "zero_offset =",
    ] {
        assert!(text.contains(key), "no {key} in\n{text}");
    }
    assert_eq!(
        Config::from_toml(&text, "stdout").unwrap(),
        Config::default()
    );
    // Written to a file and read back, it plans exactly the default move.
    rrss(dir.path())
        .args(["robot", "--out", "r.toml"])
        .assert()
        .success();
    assert_eq!(fs::read_to_string(dir.path().join("r.toml")).unwrap(), text);
    let a = rrss(dir.path())
        .args(["--robot", "r.toml", "plan"])
        .assert()
        .success();
    let b = rrss(dir.path()).arg("plan").assert().success();
    assert_eq!(a.get_output().stdout, b.get_output().stdout);
}

#[test]
fn robot_fills_a_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("d.toml"), DRIVE_ROBOT).unwrap();
    let a = rrss(dir.path())
        .args(["--robot", "d.toml", "robot"])
        .assert()
        .success();
    let text = String::from_utf8(a.get_output().stdout.clone()).unwrap();
    let c = Config::from_toml(&text, "stdout").unwrap();
    assert_eq!(c.drive.gear_ratio, 7.5);
    assert_eq!(c.drive.sign, [1, -1, 1, -1]);
    // Everything else is the default robot's.
    assert_eq!(
        c.robot.with_drive(rrss_core::Drive::default()).unwrap(),
        Robot::default()
    );
}

const MOVES_CSV: &str = "\
x0,y0,z0,theta0,x1,y1,z1,theta1,lift,dwell
-0.15,0,-0.45,0,0.15,0,-0.45,0.1,0.025,0.05
0.15,0,-0.45,0.1,0,0.1,-0.42,0,0.04,
";
const MOVES_TOML: &str = "\
[[move]]
from = [-0.15, 0, -0.45]
to = [0.15, 0, -0.45, 0.1]
dwell = 0.05

[[move]]
to = [0, 0.1, -0.42]
lift = 0.04
";

#[test]
fn moves_chain_continuously_and_csv_equals_toml() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("m.csv"), MOVES_CSV).unwrap();
    fs::write(dir.path().join("m.toml"), MOVES_TOML).unwrap();
    let j = json(&["moves", "m.csv", "--out", "a.csv", "--json"], dir.path());
    rrss(dir.path())
        .args(["moves", "m.toml", "--out", "b.csv"])
        .assert()
        .success();
    let a = fs::read(dir.path().join("a.csv")).unwrap();
    assert!(
        a == fs::read(dir.path().join("b.csv")).unwrap(),
        "CSV and TOML moves differ"
    );
    let csv = Csv::read(&dir.path().join("a.csv"));
    let moves = j["moves"].as_array().unwrap();
    assert_eq!(moves.len(), 2);
    let d0 = moves[0]["duration_s"].as_f64().unwrap();
    let d1 = moves[1]["duration_s"].as_f64().unwrap();
    assert!(close(
        moves[1]["start_s"].as_f64().unwrap(),
        d0 + 0.05,
        1e-12
    ));
    assert!(close(
        j["duration_s"].as_f64().unwrap(),
        d0 + 0.05 + d1,
        1e-12
    ));
    assert_eq!(
        j["output"]["rows"].as_u64().unwrap() as usize,
        csv.rows.len()
    );
    let robot = Robot::<f64>::default();
    let (dt, via, end) = (0.0005, [0.15, 0.0, -0.45, 0.1], [0.0, 0.1, -0.42, 0.0]);
    for (i, r) in csv.rows.iter().enumerate() {
        assert!(close(r[0], i as f64 * dt, 1e-15));
        let p = Vector4::new(r[1], r[2], r[3], r[4]);
        let q = robot.inverse(&p).unwrap();
        assert!((0..4).all(|k| close(r[5 + k], q[k], 1e-12)), "row {i}");
        if i > 0 {
            // No jumps: at most 3 m/s (rad/s) between setpoints.
            let prev = &csv.rows[i - 1];
            assert!(
                (1..5).all(|k| (r[k] - prev[k]).abs() < 3.0 * dt),
                "jump at row {i}"
            );
        }
        if r[0] > d0 + 1e-9 && r[0] < d0 + 0.05 - 1e-9 {
            assert_eq!(r[1..5], via, "dwell at t = {}", r[0]);
        }
    }
    assert_eq!(csv.rows[0][1..5], [-0.15, 0.0, -0.45, 0.0]);
    assert_eq!(csv.rows.last().unwrap()[1..5], end);
}

fn standard_legs(law: Law<f64>) -> GateLegs<f64> {
    GateLegs::plan(&GateMove::standard(-0.45), &GateSpec::uniform(law, 25.0)).unwrap()
}

#[test]
fn kmix_constrained_choice_keeps_the_limits_and_the_step_below_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let j = json(&["kmix", "--qdd-max", "150", "--json"], dir.path());
    let k = j["chosen"]["k_mix"].as_f64().unwrap();
    let dk = j["dk"].as_f64().unwrap();
    assert!(j["chosen"]["peak_qdd_rad_s2"].as_f64().unwrap() <= 150.0);
    // Independently, with the core: the plan at k keeps the limit, one step below breaks it.
    let robot = Robot::<f64>::default();
    let legs = standard_legs(Law::corrected345());
    let at = |k: f64| arm_peaks(&robot, &GatePlan::new(legs, k).unwrap()).unwrap();
    assert!(
        at(k).qdd <= 150.0 && at(k).qd <= 20.0,
        "k = {k}: {:?}",
        at(k)
    );
    assert!(k - dk >= legs.k_mix_min() - 1e-12);
    assert!(
        at(k - dk).qdd > 150.0,
        "k - dk = {}: {:?}",
        k - dk,
        at(k - dk)
    );
    let rows = j["sweep"].as_array().unwrap();
    assert_eq!(
        rows.first().unwrap()["k_mix"].as_f64().unwrap(),
        legs.k_mix_min()
    );
    assert_eq!(rows.last().unwrap()["k_mix"].as_f64().unwrap(), 1.0);
    let [t1, t2, t3] = legs.durations();
    for r in rows {
        let kr = r["k_mix"].as_f64().unwrap();
        assert!(close(
            r["duration_s"].as_f64().unwrap(),
            kr * (t1 + t3) + t2,
            1e-12
        ));
        let within = r["peak_qdd_rad_s2"].as_f64().unwrap() <= 150.0;
        assert_eq!(r["within_limits"].as_bool().unwrap(), within);
        if kr < k - 1e-12 {
            assert!(!within, "row {kr} is feasible but below the choice {k}");
        }
    }
}

#[test]
fn kmix_entropy_choice_is_the_best_score_and_the_table_marks_it() {
    let dir = tempfile::tempdir().unwrap();
    let j = json(&["kmix", "--rule", "entropy", "--json"], dir.path());
    let rows = j["sweep"].as_array().unwrap();
    let best = rows
        .iter()
        .max_by(|a, b| {
            a["score"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["score"].as_f64().unwrap())
        })
        .unwrap();
    assert_eq!(best["k_mix"], j["chosen"]["k_mix"]);
    let a = rrss(dir.path())
        .args(["kmix", "--rule", "entropy"])
        .assert()
        .success();
    let text = String::from_utf8(a.get_output().stdout.clone()).unwrap();
    assert_eq!(text.matches("<- chosen").count(), 1, "{text}");
    assert_eq!(text.lines().count(), rows.len() + 3);
    assert!(text.contains("peak_qdd_rad_s2") && text.contains("chosen (entropy)"));
}

#[test]
fn laws_coefficients_are_the_textbook_values() {
    let dir = tempfile::tempdir().unwrap();
    let j = json(
        &["laws", "--distance", "0.025", "--amax", "25", "--json"],
        dir.path(),
    );
    let laws = j["laws"].as_array().unwrap();
    assert_eq!(laws.len(), 7);
    let pi = std::f64::consts::PI;
    let s3 = 3f64.sqrt();
    // (name, Ca, Cv, Cj or None when unbounded); tolerance 1e-4.
    // Laws by the core's names (the JSON's `law`).
    let table: [(Law<f64>, f64, f64, Option<f64>); 7] = [
        (Law::Polynomial345, 10.0 / s3, 1.875, Some(60.0)),
        (Law::Polynomial4567, 7.5132, 35.0 / 16.0, Some(52.5)),
        (Law::Cycloidal, 2.0 * pi, 2.0, Some(4.0 * pi * pi)),
        (
            Law::ModifiedSine,
            4.0 * pi * pi / (4.0 + pi),
            4.0 * pi / (4.0 + pi),
            Some(69.47),
        ),
        (
            Law::ModifiedTrapezoid,
            8.0 * pi / (2.0 + pi),
            2.0,
            Some(61.43),
        ),
        (Law::ConstantAcceleration, 4.0, 2.0, None),
        (
            Law::corrected345(),
            80.0 / (7.0 * s3 + 5.0),
            1.9266,
            Some(97.1),
        ),
    ];
    for (law, ca, cv, cj) in table {
        let name = law.name();
        let l = laws
            .iter()
            .find(|l| l["law"] == name)
            .unwrap_or_else(|| panic!("{name}"));
        let f = |k: &str| l[k].as_f64().unwrap();
        assert!((f("ca") - ca).abs() < 1e-4, "{name} Ca {}", f("ca"));
        assert!((f("cv") - cv).abs() < 1e-4, "{name} Cv {}", f("cv"));
        match cj {
            Some(cj) => assert!((f("cj") - cj).abs() / cj < 1e-3, "{name} Cj {}", f("cj")),
            None => assert!(l["cj"].is_null()),
        }
        // T = sqrt(Ca L / a), and the peaks follow from the coefficients.
        let t = (ca * 0.025 / 25.0).sqrt();
        assert!(
            close(f("duration_s"), t, 1e-4),
            "{name} T {}",
            f("duration_s")
        );
        assert!(close(f("a_peak_m_s2"), 25.0, 1e-6));
        assert!(close(f("v_peak_m_s"), cv * 0.025 / f("duration_s"), 1e-4));
        assert!(close(
            f("peak_qdd_deg_s2"),
            f("peak_qdd_rad_s2").to_degrees(),
            1e-12
        ));
    }
    // The paper's Table 1 times (3 decimals) for the 3-4-5 and modified trapezoid.
    let t = |n: &str| {
        laws.iter().find(|l| l["law"] == n).unwrap()["duration_s"]
            .as_f64()
            .unwrap()
    };
    assert_eq!((t(Law::<f64>::Polynomial345.name()) * 1000.0).round(), 76.0);
    assert_eq!(
        (t(Law::<f64>::ModifiedTrapezoid.name()) * 1000.0).round(),
        70.0
    );
}

#[test]
fn laws_joint_peak_is_the_cores_vertical_move() {
    let dir = tempfile::tempdir().unwrap();
    let j = json(
        &["laws", "--distance", "0.03", "--amax", "20", "--json"],
        dir.path(),
    );
    let robot = Robot::<f64>::default();
    let pick = Vector4::new(0.0, 0.0, -0.45, 0.0);
    let up = GateMove {
        pick,
        place: pick + Vector4::new(0.0, 0.0, 0.03, 0.0),
        lift: 0.03,
    };
    let legs = GateLegs::plan(&up, &GateSpec::uniform(Law::Polynomial345, 20.0)).unwrap();
    let p = arm_peaks(&robot, &GatePlan::new(legs, 1.0).unwrap()).unwrap();
    let l = &j["laws"][0];
    assert_eq!(l["law"], "345");
    assert!(close(l["peak_qdd_rad_s2"].as_f64().unwrap(), p.qdd, 1e-12));
    assert!(close(l["peak_qd_rad_s"].as_f64().unwrap(), p.qd, 1e-12));
    let a = rrss(dir.path())
        .args(["laws", "--distance", "0.03", "--amax", "20"])
        .assert()
        .success();
    let text = String::from_utf8(a.get_output().stdout.clone()).unwrap();
    assert_eq!(text.lines().count(), 9);
    assert!(text.contains("unbounded") && text.contains("345-corrected"));
}

fn data_curves(svg: &str) -> Vec<usize> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect()
}

#[test]
fn plot_is_well_formed_svg_with_two_views_and_twelve_arm_curves() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("p.svg"), "old").unwrap();
    rrss(dir.path())
        .args(["plot", "--out", "p.svg"])
        .assert()
        .success()
        .stdout("");
    rrss(dir.path())
        .args(["plan", "--out", "p.csv"])
        .assert()
        .success();
    let rows = Csv::read(&dir.path().join("p.csv")).rows.len();
    let svg = fs::read_to_string(dir.path().join("p.svg")).unwrap();
    let curves = data_curves(&svg);
    assert_eq!(curves.len(), 14, "2 path views + 4 arms x 3 quantities");
    // Each curve has one point per setpoint (plotters may merge none).
    assert!(
        curves.iter().all(|&n| n == rows),
        "{curves:?} vs {rows} setpoints"
    );
    for want in [
        "side view (x-z)",
        "top view (x-y)",
        "arm angle",
        "arm angular velocity",
        "deg/s^2",
    ] {
        assert!(svg.contains(want), "no {want}");
    }
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
    rrss(dir.path())
        .args([
            "plot", "--out", "c.svg", "--cycle", "--dwell", "0.1", "--units", "rad",
        ])
        .assert()
        .success();
    let svg = fs::read_to_string(dir.path().join("c.svg")).unwrap();
    assert_eq!(data_curves(&svg).len(), 14);
    assert!(svg.contains("rad/s^2") && svg.contains("cycle"));
}
