//! Motion laws against closed forms, textbook coefficients, finite
//! differences and a seeded property sweep, in f32 and f64.

use rrss_core::motion::law::{fraction_from_lambda1, lambda1_from_fraction, LAW_NAMES};
use rrss_core::motion::Segment;
use rrss_core::{Error, Law, Param, Profile, Real};
use rrss_tests::{cases, Rng};
use std::f64::consts::PI;

fn all_laws<T: Real>() -> Vec<Law<T>> {
    LAW_NAMES
        .iter()
        .map(|n| Law::from_name(n).unwrap())
        .collect()
}

fn f<T: Real>(x: T) -> f64 {
    nalgebra::try_convert(x).unwrap()
}
fn t<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Laws whose acceleration is continuous (all but bang-bang).
fn smooth<T: Real>(law: &Law<T>) -> bool {
    match law {
        Law::ConstantAcceleration => false,
        Law::Corrected345 { lambda1 } => f(*lambda1) > 0.0,
        _ => true,
    }
}

/// End conditions, breakpoint continuity and peak acceleration for every
/// law planned from (L, a_max). `tol` is relative to the scale of each quantity.
fn check_law<T: Real>(law: Law<T>, distance: f64, a_max: f64, tol: f64) {
    let p = Profile::from_acceleration(law, t(distance), t(a_max), None).unwrap();
    let dur = f(p.duration());
    let segs = p.segments();
    let start = segs[0].state(T::zero());
    let last = segs.last().unwrap();
    let end = last.state(p.duration() - last.start);
    let v_scale = a_max * dur;
    assert!(f(start.s).abs() <= tol * distance, "{}: s(0)", law.name());
    assert!(
        (f(end.s) - distance).abs() <= tol * distance,
        "{}: s(T) = {}",
        law.name(),
        f(end.s)
    );
    assert!(
        f(start.v).abs() <= tol * v_scale && f(end.v).abs() <= tol * v_scale,
        "{}: v ends",
        law.name()
    );
    if smooth(&law) {
        assert!(
            f(start.a).abs() <= tol * a_max,
            "{}: a(0) = {}",
            law.name(),
            f(start.a)
        );
        assert!(
            f(end.a).abs() <= tol * a_max,
            "{}: a(T) = {}",
            law.name(),
            f(end.a)
        );
    } else {
        // Bang-bang starts and ends at full acceleration by definition.
        assert!((f(start.a) - a_max).abs() <= tol * a_max);
    }
    // Continuity of s, v (and a for smooth laws) at every internal breakpoint.
    for w in segs.windows(2) {
        let d = w[1].start - w[0].start;
        let (l, r) = (w[0].state(d), w[1].state(T::zero()));
        assert!(
            (f(l.s) - f(r.s)).abs() <= tol * distance,
            "{}: s jump",
            law.name()
        );
        assert!(
            (f(l.v) - f(r.v)).abs() <= tol * v_scale,
            "{}: v jump",
            law.name()
        );
        if smooth(&law) {
            assert!(
                (f(l.a) - f(r.a)).abs() <= tol * a_max,
                "{}: a jump {} {}",
                law.name(),
                f(l.a),
                f(r.a)
            );
        }
    }
    // Peak |a| equals a_max: the profile's own peak and a dense sampling.
    let peak = f(p.peaks().a);
    assert!(
        (peak - a_max).abs() <= tol * a_max,
        "{}: peak a {peak}",
        law.name()
    );
    let mut sampled: f64 = 0.0;
    for i in 0..=20_000 {
        let s = p.state(t(dur * i as f64 / 20_000.0));
        sampled = sampled.max(f(s.a).abs());
        assert!(
            f(s.a).abs() <= a_max * (1.0 + tol),
            "{}: |a| above a_max",
            law.name()
        );
    }
    assert!(
        sampled >= a_max * (1.0 - 1e-3),
        "{}: sampled peak {sampled}",
        law.name()
    );
}

#[test]
fn every_law_meets_its_end_conditions_and_peak_f64() {
    for law in all_laws::<f64>() {
        check_law(law, 0.3, 25.0, 1e-9);
        check_law(law, 0.025, 25.0, 1e-9);
    }
    for l1 in [0.0, 0.05, 0.5, 0.999, 1.0] {
        check_law(Law::Corrected345 { lambda1: l1 }, 0.3, 25.0, 1e-9);
    }
}

#[test]
fn every_law_meets_its_end_conditions_and_peak_f32() {
    for law in all_laws::<f32>() {
        // f32: the degree-7 polynomial loses ~5e-5 of a_max to rounding at the ends.
        check_law(law, 0.3, 25.0, 1e-4);
    }
}

/// v, a and j agree with central differences of s, v and a.
fn check_derivatives<T: Real>(law: Law<T>, h: f64, tol: f64) {
    let p = Profile::from_acceleration(law, t(0.3), t(25.0), None).unwrap();
    let dur = f(p.duration());
    let breaks: Vec<f64> = p.segments().iter().map(|s| f(s.start)).collect();
    let mut rng = Rng::new(7);
    let mut checked = 0;
    while checked < 200 {
        let x = rng.range(0.0, dur);
        if breaks
            .iter()
            .chain([dur].iter())
            .any(|b| (x - b).abs() < 4.0 * h)
        {
            continue;
        }
        let (m, lo, hi) = (p.state(t(x)), p.state(t(x - h)), p.state(t(x + h)));
        let d = |a: T, b: T| (f(b) - f(a)) / (2.0 * h);
        let (v_s, a_s, j_s) = (25.0 * dur, 25.0, 25.0 / dur);
        assert!(
            (f(m.v) - d(lo.s, hi.s)).abs() <= tol * v_s,
            "{}: v vs ds",
            law.name()
        );
        assert!(
            (f(m.a) - d(lo.v, hi.v)).abs() <= tol * a_s,
            "{}: a vs dv",
            law.name()
        );
        assert!(
            (f(m.j) - d(lo.a, hi.a)).abs() <= tol * j_s * 10.0,
            "{}: j vs da",
            law.name()
        );
        checked += 1;
    }
}

#[test]
fn derivatives_agree_with_central_differences() {
    for law in all_laws::<f64>() {
        check_derivatives(law, 1e-6, 1e-6);
    }
    for law in all_laws::<f32>() {
        check_derivatives(law, 1e-3, 1e-2);
    }
}

/// Textbook coefficients of the classic cam laws (e.g. Norton, Cam Design
/// and Manufacturing Handbook): Cv, Ca, Cj.
#[test]
fn coefficients_match_the_textbook() {
    let sqrt3 = 3f64.sqrt();
    let expected: [(Law<f64>, f64, f64, Option<f64>); 7] = [
        (Law::Polynomial345, 15.0 / 8.0, 10.0 / sqrt3, Some(60.0)),
        (Law::Polynomial4567, 35.0 / 16.0, 7.5132, Some(52.5)),
        (Law::Cycloidal, 2.0, 2.0 * PI, Some(4.0 * PI * PI)),
        (
            Law::ModifiedSine,
            4.0 * PI / (4.0 + PI),
            4.0 * PI * PI / (4.0 + PI),
            Some(16.0 * PI.powi(3) / (4.0 + PI)),
        ),
        (
            Law::ModifiedTrapezoid,
            2.0,
            8.0 * PI / (2.0 + PI),
            Some(32.0 * PI * PI / (2.0 + PI)),
        ),
        (Law::ConstantAcceleration, 2.0, 4.0, None),
        // T_M = 2 T_M345: Ca = 80 / (7 sqrt 3 + 5) (docs/paper-errata.md).
        (
            Law::corrected345(),
            f64::NAN,
            80.0 / (7.0 * sqrt3 + 5.0),
            None,
        ),
    ];
    let covered: Vec<usize> = expected.iter().map(|(l, ..)| l.index()).collect();
    assert_eq!(covered, (0..LAW_NAMES.len()).collect::<Vec<_>>());
    for (law, cv, ca, cj) in expected {
        let name = law.name();
        let c64 = law.coefficients().unwrap();
        let c32 = Law::<f32>::all()[law.index()].coefficients().unwrap();
        let rel = if law == Law::Polynomial4567 {
            1e-4
        } else {
            1e-9
        };
        assert!(
            (c64.ca - ca).abs() <= rel * ca,
            "{name}: Ca {} vs {ca}",
            c64.ca
        );
        assert!(((c32.ca as f64) - ca).abs() <= 1e-5 * ca, "{name}: f32 Ca");
        if cv.is_finite() {
            assert!(
                (c64.cv - cv).abs() <= 1e-9 * cv,
                "{name}: Cv {} vs {cv}",
                c64.cv
            );
        }
        match (cj, c64.cj) {
            (Some(e), Some(g)) => assert!((g - e).abs() <= 1e-6 * e, "{name}: Cj {g} vs {e}"),
            (None, None) => {}
            (None, Some(_)) if matches!(law, Law::Corrected345 { .. }) => {}
            other => panic!("{name}: Cj {other:?}"),
        }
    }
    // The quoted rounded values of the issue.
    let ca = |l: Law<f64>| l.coefficients().unwrap().ca;
    assert!((ca(Law::ModifiedTrapezoid) - 4.888).abs() < 1e-3);
    assert!((ca(Law::ModifiedSine) - 5.528).abs() < 1e-3);
}

/// The 3-4-5 law against its polynomial, written out here.
#[test]
fn polynomial_345_matches_its_closed_form() {
    let (l, a): (f64, f64) = (0.3, 25.0);
    let p = Profile::from_acceleration(Law::Polynomial345, l, a, None).unwrap();
    let tt = (10.0 / 3f64.sqrt() * l / a).sqrt();
    assert!((p.duration() - tt).abs() < 1e-15);
    for i in 0..=100 {
        let x = tt * i as f64 / 100.0;
        let tau = x / tt;
        let s = l * (10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5));
        let v = l / tt * (30.0 * tau.powi(2) - 60.0 * tau.powi(3) + 30.0 * tau.powi(4));
        let acc = l / (tt * tt) * (60.0 * tau - 180.0 * tau.powi(2) + 120.0 * tau.powi(3));
        let m = p.state(x);
        if i < 100 {
            assert!(
                (m.s - s).abs() < 1e-14 && (m.v - v).abs() < 1e-12 && (m.a - acc).abs() < 1e-10
            );
        }
    }
}

/// The paper's eq. 17 (the default 345-corrected trapezoid, T_M = 2 T_M345),
/// written out here, against the profile's acceleration.
#[test]
fn corrected_default_matches_paper_eq_17() {
    let (l, a): (f64, f64) = (0.3, 25.0);
    let p = Profile::from_acceleration(Law::corrected345(), l, a, None).unwrap();
    let tm = p.duration();
    let s3 = 3f64.sqrt();
    assert!((tm - (80.0 / (7.0 * s3 + 5.0) * l / a).sqrt()).abs() < 1e-14);
    let shape = |x: f64| a / (10.0 / s3) * (120.0 * x - 720.0 * x * x + 960.0 * x * x * x);
    for i in 0..1000 {
        let x = (i as f64 + 0.5) / 1000.0; // t / T_M
        let eq17 = if x < (3.0 - s3) / 12.0 {
            shape(x)
        } else if x < (6.0 - s3) / 12.0 {
            a
        } else if x < (6.0 + s3) / 12.0 {
            shape(x - 0.25)
        } else if x < (9.0 + s3) / 12.0 {
            -a
        } else {
            shape(x - 0.5)
        };
        assert!((p.state(x * tm).a - eq17).abs() < 1e-9 * a, "t/T = {x}");
    }
}

#[test]
fn corrected_family_ends_are_bang_bang_and_345() {
    let (l, a): (f64, f64) = (0.2, 10.0);
    let pairs = [(0.0, Law::ConstantAcceleration), (1.0, Law::Polynomial345)];
    for (lambda1, other) in pairs {
        let p = Profile::from_acceleration(Law::Corrected345 { lambda1 }, l, a, None).unwrap();
        let q = Profile::from_acceleration(other, l, a, None).unwrap();
        assert!((p.duration() - q.duration()).abs() < 1e-14);
        for i in 1..100 {
            let x = p.duration() * i as f64 / 100.0;
            let (m, n) = (p.state(x), q.state(x));
            assert!(
                (m.s - n.s).abs() < 1e-14 && (m.v - n.v).abs() < 1e-12 && (m.a - n.a).abs() < 1e-9
            );
        }
    }
    // Duration grows with lambda1 (Fig. 4) and lambda1 <-> f round-trips.
    let mut prev = 0.0;
    for i in 0..=20 {
        let l1 = i as f64 / 20.0;
        let d = Profile::from_acceleration(Law::Corrected345 { lambda1: l1 }, l, a, None)
            .unwrap()
            .duration();
        assert!(d >= prev);
        prev = d;
        assert!((lambda1_from_fraction(fraction_from_lambda1(l1)) - l1).abs() < 1e-12);
    }
    // Default: f = 1/2, lambda1 = 2 sqrt 3 / (7 sqrt 3 + 5) (the paper's 0.2).
    let s3 = 3f64.sqrt();
    match Law::<f64>::corrected345() {
        Law::Corrected345 { lambda1 } => {
            assert!((lambda1 - 2.0 * s3 / (7.0 * s3 + 5.0)).abs() < 1e-15)
        }
        _ => unreachable!(),
    }
}

/// Tiny lambda1 (once a zero-duration profile, or infinite states, and
/// zero coefficients): refused below the scalar's resolution, and above
/// it the family is continuous down to its bang-bang end: finite states,
/// the exact end, the bang-bang duration and coefficients in the limit.
fn tiny_lambda1<T: Real>(smallest: f64, tol: f64) {
    let mut rng = Rng::new(71);
    let (l, a) = (0.3, 25.0);
    let bang =
        Profile::from_acceleration(Law::<T>::ConstantAcceleration, t(l), t(a), None).unwrap();
    let lambda1_min = f(Law::<T>::lambda1_min());
    for _ in 0..2000 {
        let lambda1 = rng.log_range(smallest, 1e-3);
        let law = Law::Corrected345 {
            lambda1: t::<T>(lambda1),
        };
        let planned = Profile::from_acceleration(law, t(l), t(a), None);
        if f(t::<T>(lambda1)) < lambda1_min {
            let e = planned.unwrap_err();
            assert!(
                matches!(e, Error::OutOfRange { .. })
                    && e.param() == Some(rrss_core::Param::new("lambda1")),
                "{e}"
            );
            assert!(law.coefficients().is_err());
            continue;
        }
        let p = planned.unwrap();
        let dur = f(p.duration());
        // T grows with lambda1 from the bang-bang duration: the 3-4-5 time
        // share f goes as sqrt(lambda1), and so does the difference.
        let near = |x: f64, y: f64| (x - y).abs() <= (tol + 10.0 * lambda1.sqrt()) * y;
        assert!(near(dur, f(bang.duration())), "lambda1 {lambda1}: T {dur}");
        for i in 0..=200 {
            let m = p.state(t(dur * i as f64 / 200.0));
            assert!(
                [m.s, m.v, m.a, m.j].iter().all(|v| v.is_finite()),
                "lambda1 {lambda1}: {m:?}"
            );
            assert!(f(m.a).abs() <= a * (1.0 + tol));
        }
        let last = p.segments().last().unwrap();
        let end = last.state(p.duration() - last.start);
        assert!((f(end.s) - l).abs() <= tol * l && f(end.v).abs() <= tol * a * dur);
        let k = law.coefficients().unwrap();
        assert!(near(f(k.ca), 4.0), "lambda1 {lambda1}: Ca {}", f(k.ca));
        assert!(near(f(k.cv), 2.0), "lambda1 {lambda1}: Cv {}", f(k.cv));
    }
}

#[test]
fn the_corrected_family_is_continuous_down_to_bang_bang() {
    assert!((Law::<f64>::lambda1_min() - 1.6e-16).abs() < 0.1e-16);
    assert!((Law::<f32>::lambda1_min() - 8.2e-8).abs() < 0.1e-8);
    tiny_lambda1::<f64>(1e-300, 1e-9);
    tiny_lambda1::<f32>(1e-40, 1e-4);
}

/// lambda2 (both holds, eq. 13) at the right boundary of eq. 15 as printed.
#[test]
fn lambda2_boundary_of_eq_15_holds() {
    for i in 1..=10 {
        let l1 = i as f64 / 10.0;
        let f = fraction_from_lambda1(l1);
        // Shares of the distance: holds are 2 v1 D + a D^2 with D = (1-f)/2,
        // v1 = sqrt(3)/12 f (unit a and T_M), over K(f).
        let k = rrss_core::motion::law::unit_distance_corrected(f);
        let d = (1.0 - f) / 2.0;
        let lambda2 = (2.0 * 3f64.sqrt() / 12.0 * f * d + d * d) / k;
        let eq15 = 1.0 + 0.443 * l1 - 0.481 * (0.686 * l1 * l1 + 8.313 * l1).sqrt();
        assert!(
            (lambda2 - eq15).abs() < 2e-3,
            "lambda1 {l1}: {lambda2} vs {eq15}"
        );
    }
}

#[test]
fn velocity_limit_inserts_a_cruise() {
    let (l, a, v): (f64, f64, f64) = (0.3, 25.0, 1.0);
    // Trapezoidal velocity: T = L/v + v/a.
    let p = Profile::from_acceleration(Law::ConstantAcceleration, l, a, Some(v)).unwrap();
    assert!((p.duration() - (l / v + v / a)).abs() < 1e-14);
    for law in [
        Law::corrected345(),
        Law::ConstantAcceleration,
        Law::Polynomial345,
        Law::ModifiedSine,
    ] {
        let p = Profile::from_acceleration(law, l, a, Some(v)).unwrap();
        let pk = p.peaks();
        assert!((pk.v - v).abs() < 1e-9, "{}: v peak {}", law.name(), pk.v);
        assert!(pk.a <= a * (1.0 + 1e-9));
        let last = p.segments().last().unwrap();
        assert!((last.state(p.duration() - last.start).s - l).abs() < 1e-12);
        // The same profile again from its duration.
        let q = Profile::from_duration(law, l, p.duration(), Some(v)).unwrap();
        assert!((q.peaks().a - pk.a).abs() < 1e-9 * a, "{}", law.name());
        assert!((q.duration() - p.duration()).abs() < 1e-12);
    }
}

#[test]
fn duration_planning_inverts_acceleration_planning() {
    for law in all_laws::<f64>() {
        let p = Profile::from_acceleration(law, 0.1, 12.0, None).unwrap();
        let q = Profile::from_duration(law, 0.1, p.duration(), None).unwrap();
        assert!((q.peaks().a - 12.0).abs() < 1e-9 * 12.0, "{}", law.name());
    }
}

#[test]
fn zero_distance_is_a_zero_duration_move() {
    for law in all_laws::<f64>() {
        let p = Profile::from_acceleration(law, 0.0, 25.0, None).unwrap();
        assert_eq!(p.duration(), 0.0);
        assert_eq!(p.state(0.1).s, 0.0);
        let q = Profile::from_duration(law, 0.0, 0.5, None).unwrap();
        assert_eq!(
            (q.duration(), q.state(0.2).s, q.state(0.2).v),
            (0.5, 0.0, 0.0)
        );
    }
}

#[test]
fn bad_inputs_name_the_parameter() {
    let law = Law::<f64>::corrected345();
    let cases: [(Result<Profile<f64>, Error>, Error); 9] = [
        (
            Profile::from_acceleration(law, f64::NAN, 1.0, None),
            Error::NonFinite {
                param: Param::new("distance"),
            },
        ),
        (
            Profile::from_acceleration(law, -1.0, 1.0, None),
            Error::Negative {
                param: Param::new("distance"),
            },
        ),
        (
            Profile::from_acceleration(law, 1.0, 0.0, None),
            Error::NotPositive {
                param: Param::new("a_max"),
            },
        ),
        (
            Profile::from_acceleration(law, 1.0, f64::INFINITY, None),
            Error::NonFinite {
                param: Param::new("a_max"),
            },
        ),
        (
            Profile::from_acceleration(law, 1.0, 1.0, Some(-2.0)),
            Error::NotPositive {
                param: Param::new("v_max"),
            },
        ),
        (
            Profile::from_duration(law, 1.0, 0.0, None),
            Error::ImpossibleDuration {
                param: Param::new("duration"),
            },
        ),
        (
            Profile::from_duration(law, 1.0, 1.0, Some(0.5)),
            Error::ImpossibleDuration {
                param: Param::new("duration"),
            },
        ),
        (
            Profile::from_duration(Law::Cycloidal, 1.0, 1.0, Some(1.5)),
            Error::ImpossibleDuration {
                param: Param::new("duration"),
            },
        ),
        (
            Profile::from_acceleration(Law::Corrected345 { lambda1: 1.5 }, 1.0, 1.0, None),
            Error::OutOfRange {
                param: Param::new("lambda1"),
                reason: "must lie in [0, 1]",
            },
        ),
    ];
    for (got, want) in cases {
        assert_eq!(got.unwrap_err(), want);
    }
    assert!(Error::NotPositive {
        param: Param::new("a_max")
    }
    .to_string()
    .contains("a_max"));
}

/// Seeded sweep over random laws, distances, limits and lambda1: the
/// invariants hold and nothing is NaN without an error.
fn property_sweep<T: Real>(n: usize, tol: f64) {
    let mut rng = Rng::new(0x5eed);
    let names = LAW_NAMES;
    for case in 0..n {
        let l = rng.log_range(1e-4, 2.0);
        let a = rng.log_range(0.1, 1e3);
        let law: Law<T> = match (rng.unit() * names.len() as f64) as usize {
            6 => Law::Corrected345 {
                lambda1: t(rng.unit()),
            },
            k => Law::from_name(names[k.min(5)]).unwrap(),
        };
        let v_max = if rng.unit() < 0.3 {
            Some(rng.log_range(0.01, 10.0))
        } else {
            None
        };
        let p = Profile::from_acceleration(law, t(l), t(a), v_max.map(t)).unwrap();
        let dur = f(p.duration());
        assert!(dur.is_finite() && dur > 0.0, "case {case}");
        let last = p.segments().last().unwrap();
        let end = last.state(p.duration() - last.start);
        assert!((f(end.s) - l).abs() <= tol * l, "case {case}: s(T)");
        for _ in 0..8 {
            let m = p.state(t(rng.range(0.0, dur)));
            let (s, v, acc) = (f(m.s), f(m.v), f(m.a));
            assert!(
                s.is_finite() && v.is_finite() && acc.is_finite() && f(m.j).is_finite(),
                "case {case}: NaN"
            );
            assert!(acc.abs() <= a * (1.0 + tol), "case {case}: |a| > a_max");
            assert!(
                v >= -tol * a * dur && s >= -tol * l && s <= l * (1.0 + tol),
                "case {case}"
            );
            if let Some(vm) = v_max {
                assert!(
                    v <= vm * (1.0 + tol) + tol * a * dur,
                    "case {case}: v > v_max"
                );
            }
        }
    }
}

#[test]
fn property_sweep_f64() {
    property_sweep::<f64>(cases(100_000), 1e-9);
}

#[test]
fn property_sweep_f32() {
    property_sweep::<f32>(cases(100_000), 1e-4);
}

/// The first error of a profile planned from (L, a_max, v_max), or the
/// profile.
fn planned<T: Real>(law: Law<T>, l: f64, a: f64, v: Option<f64>) -> Result<Profile<T>, Error> {
    Profile::from_acceleration(law, t(l), t(a), v.map(t))
}

#[test]
fn the_working_range_refuses_what_it_cannot_plan_naming_the_input() {
    use rrss_core::{max_duration, WorkingRange};
    assert_eq!(max_duration::<f32>(), 1e4);
    assert_eq!(max_duration::<f64>(), 1e9);
    let (r32, r64) = (
        WorkingRange::<f32>::of_scalar(),
        WorkingRange::<f64>::of_scalar(),
    );
    assert_eq!((r32.acceleration.min, r32.acceleration.max), (1e-6, 1e6));
    assert_eq!((r64.duration.min, r64.duration.max), (1e-9, 1e9));
    let law = Law::<f64>::corrected345();
    let param = |r: Result<Profile<f64>, Error>| r.unwrap_err().param().unwrap().to_string();
    // Issue 19's reproducers: a subnormal a_max (a 1e161 s profile of one
    // bit of precision), a huge one (infinite coefficients), and the
    // Python binding's 1.2e150 s plan at 1e-300.
    for a in [5e-324, 1e155, 1e-300, f64::MAX] {
        assert_eq!(param(planned(law, 0.3, a, None)), "a_max", "a_max {a}");
    }
    // Inside the range of a_max but too slow for the distance.
    assert_eq!(param(planned(law, 1e12, 1e-12, None)), "a_max");
    // The velocity limit: outside the range, or so small that the move
    // lasts too long (f32's 4-5-6-7 at 3.3e-10 m/s once ended 63 times its
    // distance away).
    assert_eq!(param(planned(law, 0.3, 25.0, Some(1e-300))), "v_max");
    let slow = planned::<f32>(
        Law::Polynomial4567,
        0.231_406_87,
        0.129_757_84,
        Some(3.334_076_3e-10),
    );
    assert_eq!(slow.unwrap_err().param().unwrap(), "v_max");
    // Distances: beyond the range, or too short for a_max.
    assert_eq!(param(planned(law, 1e300, 25.0, None)), "distance");
    assert_eq!(param(planned(law, 5e-324, 25.0, None)), "distance");
    assert_eq!(param(planned(law, 1e-30, 25.0, None)), "distance");
    // A requested duration outside the range, or too short for the
    // distance; a distance too short for its duration.
    let d = |l: f64, dur: f64| Profile::from_duration(law, l, dur, None).unwrap_err();
    assert_eq!(d(0.3, 5e-324).param().unwrap(), "duration");
    assert_eq!(d(0.3, 1e12).param().unwrap(), "duration");
    assert_eq!(d(1e6, 1e-8).param().unwrap(), "duration");
    assert_eq!(d(1e-300, 1.0).param().unwrap(), "distance");
    assert!(
        d(0.3, 1e12).to_string().contains("1e9 s in f64"),
        "{}",
        d(0.3, 1e12)
    );
    // The edges of the range are planned, finite and exact.
    for (l, a) in [(1e12, 1e12), (1e-3, 1e12), (1e3, 1e-6), (0.3, 1e-12)] {
        let p = planned(law, l, a, None);
        if let Ok(p) = p {
            let last = p.segments().last().unwrap();
            let end = last.state(*p.segment_durations().last().unwrap());
            assert!((end.s - l).abs() <= 1e-12 * l, "L {l} a {a}: {}", end.s);
        } else {
            assert!(
                matches!(p, Err(Error::OutOfRange { .. })),
                "L {l} a {a}: {p:?}"
            );
        }
    }
}

/// Every Ok profile of random inputs over 1e-12..1e12 (distance,
/// acceleration, velocity, duration) is finite, keeps its limits and ends
/// at its distance; every refusal names one of the inputs.
fn wide_inputs<T: Real>(n: usize, tol: f64) {
    let mut rng = Rng::new(0x7a11);
    let mut ok = 0;
    for case in 0..n {
        let law: Law<T> = Law::from_name(LAW_NAMES[(rng.unit() * 7.0) as usize]).unwrap();
        let (l, a) = (rng.log_range(1e-12, 1e12), rng.log_range(1e-12, 1e12));
        let v = (rng.unit() < 0.5).then(|| rng.log_range(1e-12, 1e12));
        let p = match planned::<T>(law, l, a, v) {
            Ok(p) => p,
            Err(e) => {
                let name = e.param().map(|p| p.to_string());
                assert!(
                    matches!(name.as_deref(), Some("distance" | "a_max" | "v_max")),
                    "case {case}: {e}"
                );
                continue;
            }
        };
        ok += 1;
        let (l, dur) = (f(p.distance()), f(p.duration()));
        let last = p.segments().last().unwrap();
        let end = last.state(*p.segment_durations().last().unwrap());
        assert!(
            (f(end.s) - l).abs() <= tol * l,
            "case {case}: ends at {} of {l}",
            f(end.s)
        );
        for i in 0..=200 {
            let m = p.state(t(dur * i as f64 / 200.0));
            let (s, vel, acc) = (f(m.s), f(m.v), f(m.a));
            assert!(s.is_finite() && vel.is_finite() && acc.is_finite() && f(m.j).is_finite());
            assert!(acc.abs() <= a * (1.0 + tol), "case {case}: |a| {acc} > {a}");
            assert!(
                v.is_none_or(|v| vel <= v * (1.0 + tol)),
                "case {case}: v {vel}"
            );
        }
    }
    assert!(ok > n / 10, "only {ok} of {n} planned");
}

#[test]
fn f32_and_f64_plans_over_1e_minus_12_to_1e12_are_finite_and_exact_or_refused() {
    wide_inputs::<f32>(cases(100_000) / 20, 1e-4);
    wide_inputs::<f64>(cases(100_000) / 20, 1e-9);
}

#[test]
fn a_piece_shorter_than_the_times_resolution_keeps_the_limits() {
    // 3-4-5 pieces of about 1 us at the end of a 20 s cruise, in f32,
    // whose times resolve to 2 us: evaluated from the start times, the
    // last pieces once ran past their own ends, where the cubic rises
    // again (the peak acceleration came out 1.8 % above a_max).
    let law = Law::Corrected345 {
        lambda1: 2.028_944_8e-5f32,
    };
    let a_max = 27.026_236f32;
    let p = Profile::from_acceleration(law, 0.328_426_24, a_max, Some(0.016_413_873)).unwrap();
    assert!(
        p.peaks().a <= a_max * (1.0 + 1e-5),
        "{} > {a_max}",
        p.peaks().a
    );
    let (segs, lengths) = (p.segments(), p.segment_durations());
    for (seg, &len) in segs.iter().zip(lengths) {
        for k in 0..=1000 {
            let t = seg.start + len * (k as f32 / 1000.0) * 3.0;
            let m = p.state(t);
            assert!(m.a.abs() <= a_max * (1.0 + 1e-5), "|a| {} at {t}", m.a);
            assert_eq!(m.s, p.position(t));
        }
    }
}

/// The segment that holds `t` by a plain linear scan over the public
/// segments (the last whose start is at most `t`), and its local time,
/// clamped to its own duration.
fn by_linear_scan<T: Real>(p: &Profile<T>, t: T) -> (&Segment<T>, T) {
    let segs = p.segments();
    let i = segs.iter().rposition(|s| t >= s.start).unwrap_or(0);
    let u = t - segs[i].start;
    let len = p.segment_durations()[i];
    (&segs[i], if u > len { len } else { u })
}

/// `Profile::position` and `Profile::state` take the segment of a plain
/// scan of the segments and evaluate it at its local time, bit for bit
/// (`position` with Horner's scheme from the highest coefficient the
/// segment needs; both find it in a start table of their own): at every
/// start, one ulp either side, and at seeded random times, for every law
/// with and without a cruise.
fn profile_evaluates_the_scanned_segment<T: Real>(n: usize, ulp: f64) {
    let bits = |x: T| f(x).to_bits();
    let mut rng = Rng::new(0x5e9_1005);
    let mut laws = all_laws::<T>();
    laws.extend([0.0, 0.05, 0.5, 1.0].map(|l| Law::Corrected345 { lambda1: t(l) }));
    let mut checked = 0;
    for law in laws {
        for v_max in [None, Some(0.5)] {
            let p = Profile::from_acceleration(law, t(0.3), t(20.0), v_max.map(t)).unwrap();
            let d = f(p.duration());
            let mut times: Vec<f64> = (0..n).map(|_| rng.range(0.0, d)).collect();
            for s in p.segments() {
                let s = f(s.start);
                times.extend([s, s * (1.0 - ulp), s * (1.0 + ulp) + ulp * d]);
            }
            for tt in times {
                let tt: T = t(tt);
                if !(tt > T::zero() && tt < p.duration()) {
                    continue;
                }
                let (seg, u) = by_linear_scan(&p, tt);
                assert_eq!(
                    bits(p.position(tt)),
                    bits(seg.position(u)),
                    "{law:?} t {}",
                    f(tt)
                );
                let (m, e) = (p.state(tt), seg.state(u));
                assert_eq!(
                    [m.s, m.v, m.a, m.j].map(bits),
                    [e.s, e.v, e.a, e.j].map(bits),
                    "{law:?} t {}",
                    f(tt)
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 10 * n, "{checked} times checked");
}

#[test]
fn profile_evaluates_the_scanned_segment_f64_and_f32() {
    profile_evaluates_the_scanned_segment::<f64>(cases(100_000) / 50, 1e-15);
    profile_evaluates_the_scanned_segment::<f32>(cases(100_000) / 50, 1e-7);
}
