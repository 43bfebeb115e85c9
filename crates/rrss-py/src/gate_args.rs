//! Translation of the gate functions' Python arguments (poses, per-leg
//! laws and limits, the k_mix rule) into the core's inputs (core errors
//! become messages in [`crate::error`]).

use crate::convert::{array, floats};
use crate::error::{Fail, Res};
use crate::law::{law_from, PyLaw};
use crate::robot::PyRobot;
use nalgebra::Vector4;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rrss_core::{
    ArmLimits, Clearance, Constraints, GateMove, GateSpec, KMix, KMixRule, Law, SweepRow,
};

/// Reads a pose argument of shape (4,).
fn pose4(obj: &Bound<'_, PyAny>, name: &str) -> Res<Vector4<f64>> {
    let f = floats(obj, name)?;
    if f.shape != [4] {
        return Err(Fail::arg(format!(
            "{name} must be a pose (x, y, z, theta) of shape (4,), got shape {}",
            crate::convert::shape_str(&f.shape)
        )));
    }
    Ok(Vector4::from_column_slice(&f.data))
}

/// One law: a name or a `Law`.
fn one_law(obj: &Bound<'_, PyAny>) -> Option<Res<Law<f64>>> {
    if let Ok(l) = obj.cast::<PyLaw>() {
        return Some(Ok(l.get().inner));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Some(
            s.to_str()
                .map_err(|e| Fail::arg(format!("law: {e}")))
                .and_then(|s| {
                    law_from(s, None).map_err(|e| match e {
                        Fail::Plan(m) => Fail::Plan(format!("law: {m}")),
                        other => other,
                    })
                }),
        );
    }
    None
}

/// `law`: one law for every leg or a sequence (lift, traverse, descent).
fn leg_laws(obj: &Bound<'_, PyAny>) -> Res<[Law<f64>; 3]> {
    if let Some(l) = one_law(obj) {
        let l = l?;
        return Ok([l; 3]);
    }
    let bad = || {
        Fail::arg("law must be a law name, a Law, or a sequence of three of them (lift, traverse, descent)")
    };
    let items: Vec<Bound<'_, PyAny>> = obj.extract().map_err(|_| bad())?;
    if items.len() != 3 {
        return Err(bad());
    }
    let mut out = [Law::Polynomial345; 3];
    for (dst, item) in out.iter_mut().zip(items.iter()) {
        *dst = one_law(item).ok_or_else(bad)??;
    }
    Ok(out)
}

/// A number for every leg or a sequence of three (lift, traverse, descent).
fn leg_values(obj: &Bound<'_, PyAny>, name: &str) -> Res<[f64; 3]> {
    if let Ok(v) = obj.extract::<f64>() {
        return Ok([v; 3]);
    }
    match obj.extract::<Vec<f64>>() {
        Ok(v) if v.len() == 3 => Ok([v[0], v[1], v[2]]),
        _ => Err(Fail::arg(format!(
            "{name} must be a number or a sequence of three numbers (lift, traverse, descent)"
        ))),
    }
}

/// Like [`leg_values`], with None for "no limit".
fn leg_options(obj: Option<&Bound<'_, PyAny>>, name: &str) -> Res<[Option<f64>; 3]> {
    let Some(obj) = obj else { return Ok([None; 3]) };
    if obj.is_none() {
        return Ok([None; 3]);
    }
    if let Ok(v) = obj.extract::<f64>() {
        return Ok([Some(v); 3]);
    }
    match obj.extract::<Vec<Option<f64>>>() {
        Ok(v) if v.len() == 3 => Ok([v[0], v[1], v[2]]),
        _ => Err(Fail::arg(format!(
            "{name} must be None, a number, or a sequence of three numbers or None (lift, traverse, descent)"
        ))),
    }
}

/// The move and the leg spec from the common arguments.
pub(crate) struct MoveArgs {
    pub(crate) robot: PyRobot,
    pub(crate) gate: GateMove<f64>,
    pub(crate) spec: GateSpec<f64>,
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn move_args(
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: f64,
    robot: Option<&PyRobot>,
    law: Option<&Bound<'_, PyAny>>,
    a_max: &Bound<'_, PyAny>,
    v_max: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<f64>,
    rotation_v_max: Option<f64>,
) -> Res<MoveArgs> {
    let gate = GateMove {
        pick: pose4(pick, "pick")?,
        place: pose4(place, "place")?,
        lift,
    };
    let laws = match law {
        Some(l) => leg_laws(l)?,
        None => [Law::corrected345(); 3],
    };
    let a = leg_values(a_max, "a_max")?;
    let v = leg_options(v_max, "v_max")?;
    let mut spec = GateSpec::uniform(laws[0], a[0]);
    for (i, leg) in [&mut spec.lift, &mut spec.traverse, &mut spec.descent]
        .into_iter()
        .enumerate()
    {
        leg.law = laws[i];
        leg.a_max = a[i];
        leg.v_max = v[i];
    }
    if let Some(r) = rotation_a_max {
        spec.rotation_a_max = r;
    }
    spec.rotation_v_max = rotation_v_max;
    Ok(MoveArgs {
        robot: robot.cloned().unwrap_or_default(),
        gate,
        spec,
    })
}

/// Arm limits: the robot's with the given overrides.
pub(crate) fn arm_limits(
    robot: &PyRobot,
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
) -> ArmLimits<f64> {
    let mut arms = robot.arm_limits;
    if let Some(v) = qd_max {
        arms.qd_max = v;
    }
    if let Some(v) = qdd_max {
        arms.qdd_max = v;
    }
    arms
}

/// The k_mix rule from the `k_mix` argument and the constraint arguments.
pub(crate) fn rule(
    robot: &PyRobot,
    k_mix: &Bound<'_, PyAny>,
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
    z_min: Option<f64>,
    radius: Option<f64>,
) -> Res<KMix<f64>> {
    let modes = || {
        let names: Vec<String> = KMixRule::ALL
            .into_iter()
            .filter(|r| r.chooses())
            .map(|r| format!("{:?}", r.name()))
            .collect();
        format!("a number in [k_mix_min, 1] or one of {}", names.join(", "))
    };
    let rule = if let Ok(k) = k_mix.extract::<f64>() {
        KMix::Fixed(k)
    } else if let Ok(s) = k_mix.extract::<String>() {
        match KMixRule::from_name(&s).filter(|r| r.chooses()) {
            Some(KMixRule::Constrained) => {
                let clearance = match (z_min, radius) {
                    (Some(z_min), r) => Some(Clearance {
                        z_min,
                        radius: r.unwrap_or(0.0),
                    }),
                    (None, Some(_)) => {
                        return Err(Fail::arg("radius needs z_min (the clearance height)"))
                    }
                    (None, None) => None,
                };
                KMix::Constrained(Constraints {
                    arms: arm_limits(robot, qd_max, qdd_max),
                    clearance,
                })
            }
            Some(KMixRule::Entropy) => KMix::Entropy,
            Some(KMixRule::EntropyLiteral) => KMix::EntropyLiteral,
            _ => return Err(Fail::arg(format!("k_mix must be {} (got {s:?})", modes()))),
        }
    } else {
        return Err(Fail::arg(format!("k_mix must be {}", modes())));
    };
    if rule.rule() != KMixRule::Constrained {
        for (name, given) in [
            ("qd_max", qd_max.is_some()),
            ("qdd_max", qdd_max.is_some()),
            ("z_min", z_min.is_some()),
            ("radius", radius.is_some()),
        ] {
            if given {
                return Err(Fail::arg(format!(
                    "{name} applies only to k_mix={:?}",
                    KMixRule::Constrained.name()
                )));
            }
        }
    }
    Ok(rule)
}

pub(crate) fn sweep_rows(n: usize) -> Res<Vec<SweepRow<f64>>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Fail::Memory(format!("cannot allocate {n} sweep rows")))?;
    v.resize(n, SweepRow::default());
    Ok(v)
}

pub(crate) fn sweep_dict<'py>(py: Python<'py>, rows: &[SweepRow<f64>]) -> Res<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = rows.len();
    type Column = (&'static str, fn(&SweepRow<f64>) -> f64);
    let cols: [Column; 5] = [
        ("k_mix", |r| r.k_mix),
        ("duration", |r| r.duration),
        ("peak_qd", |r| r.peak_qd),
        ("peak_qdd", |r| r.peak_qdd),
        ("score", |r| r.score),
    ];
    for (name, get) in cols {
        let col: Vec<f64> = rows.iter().map(get).collect();
        d.set_item(name, array(py, col, &[n])?).map_err(py_fail)?;
    }
    Ok(d)
}

/// A Python error raised while building a result (should not happen).
pub(crate) fn py_fail(e: PyErr) -> Fail {
    Fail::arg(e.to_string())
}
