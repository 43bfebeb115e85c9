//! Gate moves: `rrss.plan_gate`, `rrss.sweep_kmix`, `rrss.fastest_feasible`,
//! `rrss.GatePlan` and its fixed-period sampling.

use crate::convert::{array, floats, sample_count, zeros};
use crate::error::{Fail, Res};
use crate::law::{law_from, PyLaw};
use crate::robot::PyRobot;
use nalgebra::Vector4;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rrss_core::kmix::{self, DEFAULT_DK};
use rrss_core::scaling::fastest;
use rrss_core::setpoint::Setpoints;
use rrss_core::{
    ArmLimits, ArmPeaks, Clearance, Constraints, Error, GateLegs, GateMove, GatePlan, GateSpec,
    KMix, Law, Limit, Profile, Robot, SweepRow,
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
struct MoveArgs {
    robot: PyRobot,
    gate: GateMove<f64>,
    spec: GateSpec<f64>,
}

#[allow(clippy::too_many_arguments)]
fn move_args(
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

/// Plans the legs; an error about a limit says which leg (or the
/// rotation) it belongs to.
fn plan_legs(gate: &GateMove<f64>, spec: &GateSpec<f64>) -> Res<GateLegs<f64>> {
    GateLegs::plan(gate, spec).map_err(|e| leg_context(e, spec))
}

/// Attributes a core error on `a_max` or `v_max` to the leg whose limit
/// the core rejects (asking the core with each leg's limits alone, in
/// the order the core plans them), e.g. `rotation_v_max` for the turn.
fn leg_context(e: Error, spec: &GateSpec<f64>) -> Fail {
    let param = match e {
        Error::NonFinite(p @ ("a_max" | "v_max")) | Error::NotPositive(p @ ("a_max" | "v_max")) => {
            p
        }
        _ => return e.into(),
    };
    // (leg index or None for the rotation, law, a_max, v_max), in the
    // order GateLegs::plan checks them.
    let checks = [
        (Some(0), spec.lift.law, spec.lift.a_max, spec.lift.v_max),
        (
            Some(1),
            spec.traverse.law,
            spec.traverse.a_max,
            spec.traverse.v_max,
        ),
        (
            None,
            spec.traverse.law,
            spec.rotation_a_max,
            spec.rotation_v_max,
        ),
        (
            Some(2),
            spec.descent.law,
            spec.descent.a_max,
            spec.descent.v_max,
        ),
    ];
    for (leg, law, a_max, v_max) in checks {
        if Profile::from_acceleration(law, 0.0, a_max, v_max).err() == Some(e) {
            return Fail::arg(match leg {
                Some(i) => {
                    let name = ["lift", "traverse", "descent"][i];
                    format!("{e} ({name} leg, {param}[{i}])")
                }
                None => format!("rotation_{e}"),
            });
        }
    }
    e.into()
}

/// Arm limits: the robot's with the given overrides.
fn arm_limits(robot: &PyRobot, qd_max: Option<f64>, qdd_max: Option<f64>) -> ArmLimits<f64> {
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
fn rule(
    robot: &PyRobot,
    k_mix: &Bound<'_, PyAny>,
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
    z_min: Option<f64>,
    radius: Option<f64>,
) -> Res<KMix<f64>> {
    const MODES: &str =
        "a number in [k_mix_min, 1] or one of \"constrained\", \"entropy\", \"entropy-literal\"";
    let rule = if let Ok(k) = k_mix.extract::<f64>() {
        KMix::Fixed(k)
    } else if let Ok(s) = k_mix.extract::<String>() {
        match s.as_str() {
            "constrained" => {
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
            "entropy" => KMix::Entropy,
            "entropy-literal" => KMix::EntropyLiteral,
            other => return Err(Fail::arg(format!("k_mix must be {MODES} (got {other:?})"))),
        }
    } else {
        return Err(Fail::arg(format!("k_mix must be {MODES}")));
    };
    if !matches!(rule, KMix::Constrained(_)) {
        for (name, given) in [
            ("qd_max", qd_max.is_some()),
            ("qdd_max", qdd_max.is_some()),
            ("z_min", z_min.is_some()),
            ("radius", radius.is_some()),
        ] {
            if given {
                return Err(Fail::arg(format!(
                    "{name} applies only to k_mix=\"constrained\""
                )));
            }
        }
    }
    Ok(rule)
}

fn sweep_rows(n: usize) -> Res<Vec<SweepRow<f64>>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Fail::Memory(format!("cannot allocate {n} sweep rows")))?;
    v.resize(n, SweepRow::default());
    Ok(v)
}

fn sweep_dict<'py>(py: Python<'py>, rows: &[SweepRow<f64>]) -> Res<Bound<'py, PyDict>> {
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
fn py_fail(e: PyErr) -> Fail {
    Fail::arg(e.to_string())
}

fn limit_arg(l: Limit) -> &'static str {
    match l {
        Limit::ArmVelocity => "qd_max",
        Limit::ArmAcceleration => "qdd_max",
        Limit::Clearance => "z_min",
    }
}

/// The paper's standard cycle path, 25 mm up, 300 mm across, 25 mm down:
/// ``(pick, place, lift)`` with pick = (-0.15, 0, z, 0), place =
/// (0.15, 0, z, 0) (m, rad) and lift = 0.025 m, at the work plane
/// ``work_plane_z`` (m; default: the default robot's, -0.45).
#[pyfunction]
#[pyo3(signature = (work_plane_z=None))]
pub fn standard_move<'py>(
    py: Python<'py>,
    work_plane_z: Option<f64>,
) -> Res<(Bound<'py, PyAny>, Bound<'py, PyAny>, f64)> {
    let z = work_plane_z.unwrap_or_else(|| Robot::<f64>::default().limits().work_plane_z);
    if !z.is_finite() {
        return Err(Fail::arg(
            "work_plane_z must be finite (got NaN or infinity)",
        ));
    }
    let g = GateMove::standard(z);
    Ok((
        array(py, g.pick.as_slice().to_vec(), &[4])?,
        array(py, g.place.as_slice().to_vec(), &[4])?,
        g.lift,
    ))
}

/// Plans a gate (up, across, down) move from ``pick`` to ``place`` (poses
/// (x, y, z, theta), m and rad) lifting by ``lift`` (m), with the legs
/// overlapped by k_mix (interpolation superposition, paper eq. 18-20).
///
/// ``law`` (default "345-corrected"), ``a_max`` (peak Cartesian
/// acceleration, m/s^2) and ``v_max`` (peak velocity, m/s, default none)
/// are one value for every leg or a sequence (lift, traverse, descent).
/// ``rotation_a_max`` (rad/s^2, default 100) and ``rotation_v_max``
/// (rad/s) limit the turn of theta during the traverse.
///
/// ``k_mix`` chooses the overlap: a number in [k_mix_min, 1] (1 is the
/// plain Adept gate); "constrained" (default), the shortest move on the
/// grid whose arm peaks stay within ``qd_max`` (rad/s) and ``qdd_max``
/// (rad/s^2) (default: the robot's ``arm_limits``) and, with ``z_min`` (m), whose path
/// stays at or above z_min farther than ``radius`` (m, default 0) from the
/// pick and place points; "entropy", the entropy-weight method's best
/// compromise (largest composite index); "entropy-literal", the paper's
/// printed rule (smallest index). The grid runs from k_mix_min to 1 in
/// steps of ``dk`` (default 0.01). ``robot`` defaults to ``Robot()``.
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, v_max=None, rotation_a_max=None,
    rotation_v_max=None, k_mix=None, qd_max=None, qdd_max=None, z_min=None, radius=None, dk=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_gate(
    py: Python<'_>,
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: f64,
    a_max: &Bound<'_, PyAny>,
    robot: Option<PyRef<'_, PyRobot>>,
    law: Option<&Bound<'_, PyAny>>,
    v_max: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<f64>,
    rotation_v_max: Option<f64>,
    k_mix: Option<&Bound<'_, PyAny>>,
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
    z_min: Option<f64>,
    radius: Option<f64>,
    dk: Option<f64>,
) -> Res<PyGatePlan> {
    let m = move_args(
        pick,
        place,
        lift,
        robot.as_deref(),
        law,
        a_max,
        v_max,
        rotation_a_max,
        rotation_v_max,
    )?;
    let rule = match k_mix {
        Some(k) => rule(&m.robot, k, qd_max, qdd_max, z_min, radius)?,
        None => rule(
            &m.robot,
            &PyString::new(py, "constrained").into_any(),
            qd_max,
            qdd_max,
            z_min,
            radius,
        )?,
    };
    let dk = dk.unwrap_or(DEFAULT_DK);
    py.detach(|| -> Res<PyGatePlan> {
        let legs = plan_legs(&m.gate, &m.spec)?;
        let mut rows = match rule {
            KMix::Entropy | KMix::EntropyLiteral => sweep_rows(kmix::grid_len(&legs, dk)?)?,
            _ => Vec::new(),
        };
        let sel = kmix::select(&m.robot.inner, &legs, &rule, dk, &mut rows)?;
        Ok(PyGatePlan {
            plan: sel.plan,
            peaks: sel.peaks,
            robot: m.robot,
            spec: m.spec,
            sweep: if rows.is_empty() { None } else { Some(rows) },
        })
    })
}

/// Sweeps k_mix over its grid (k_mix_min to 1 in steps of ``dk``, default
/// 0.01) for the gate move of ``pick``, ``place``, ``lift`` (arguments as
/// in :func:`plan_gate`). Returns a dict of float64 arrays, one entry per
/// grid point: ``k_mix``, ``duration`` (s), ``peak_qd`` (rad/s),
/// ``peak_qdd`` (rad/s^2) and ``score`` (the composite entropy-weight
/// index of paper eq. 25; larger is better).
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, v_max=None, rotation_a_max=None,
    rotation_v_max=None, dk=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_kmix<'py>(
    py: Python<'py>,
    pick: &Bound<'py, PyAny>,
    place: &Bound<'py, PyAny>,
    lift: f64,
    a_max: &Bound<'py, PyAny>,
    robot: Option<PyRef<'py, PyRobot>>,
    law: Option<&Bound<'py, PyAny>>,
    v_max: Option<&Bound<'py, PyAny>>,
    rotation_a_max: Option<f64>,
    rotation_v_max: Option<f64>,
    dk: Option<f64>,
) -> Res<Bound<'py, PyDict>> {
    let m = move_args(
        pick,
        place,
        lift,
        robot.as_deref(),
        law,
        a_max,
        v_max,
        rotation_a_max,
        rotation_v_max,
    )?;
    let dk = dk.unwrap_or(DEFAULT_DK);
    let rows = py.detach(|| -> Res<Vec<SweepRow<f64>>> {
        let legs = plan_legs(&m.gate, &m.spec)?;
        let mut rows = sweep_rows(kmix::grid_len(&legs, dk)?)?;
        let n = kmix::sweep(&m.robot.inner, &legs, dk, &mut rows)?;
        rows.truncate(n);
        Ok(rows)
    })?;
    sweep_dict(py, &rows)
}

/// The fastest feasible acceleration: the largest common factor ``scale``
/// of every acceleration limit (``a_max`` of each leg and
/// ``rotation_a_max``) for which the gate move at the fixed ``k_mix``
/// (default 1, the plain gate) keeps the arm limits ``qd_max`` (rad/s)
/// and ``qdd_max`` (rad/s^2) (default: the robot's ``arm_limits``). Velocity limits
/// are not allowed (a cruise does not scale). Other arguments as in
/// :func:`plan_gate`.
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, rotation_a_max=None, k_mix=1.0,
    qd_max=None, qdd_max=None))]
#[allow(clippy::too_many_arguments)]
pub fn fastest_feasible(
    py: Python<'_>,
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: f64,
    a_max: &Bound<'_, PyAny>,
    robot: Option<PyRef<'_, PyRobot>>,
    law: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<f64>,
    k_mix: f64,
    qd_max: Option<f64>,
    qdd_max: Option<f64>,
) -> Res<PyFastest> {
    let m = move_args(
        pick,
        place,
        lift,
        robot.as_deref(),
        law,
        a_max,
        None,
        rotation_a_max,
        None,
    )?;
    let limits = arm_limits(&m.robot, qd_max, qdd_max);
    py.detach(|| -> Res<PyFastest> {
        let f = fastest(&m.robot.inner, &m.gate, &m.spec, k_mix, &limits)
            .map_err(|e| leg_context(e, &m.spec))?;
        Ok(PyFastest {
            scale: f.scale,
            binding: limit_arg(f.binding),
            plan: PyGatePlan {
                plan: f.plan,
                peaks: f.peaks,
                robot: m.robot,
                spec: f.spec,
                sweep: None,
            },
        })
    })
}

/// Peak active-arm angular velocity and acceleration over a plan, from the
/// analytic kinematics (paper eq. 4-6).
#[pyclass(frozen, name = "ArmPeaks", module = "rrss")]
#[derive(Clone)]
pub struct PyArmPeaks {
    inner: ArmPeaks<f64>,
}

#[pymethods]
impl PyArmPeaks {
    /// Peak |angular velocity| over all arms (rad/s).
    #[getter]
    fn qd(&self) -> f64 {
        self.inner.qd
    }
    /// Chain (1 to 4) with the peak angular velocity.
    #[getter]
    fn qd_chain(&self) -> u8 {
        self.inner.qd_chain
    }
    /// Time of the peak angular velocity (s).
    #[getter]
    fn qd_time(&self) -> f64 {
        self.inner.qd_time
    }
    /// Peak |angular acceleration| over all arms (rad/s^2).
    #[getter]
    fn qdd(&self) -> f64 {
        self.inner.qdd
    }
    /// Chain (1 to 4) with the peak angular acceleration.
    #[getter]
    fn qdd_chain(&self) -> u8 {
        self.inner.qdd_chain
    }
    /// Time of the peak angular acceleration (s).
    #[getter]
    fn qdd_time(&self) -> f64 {
        self.inner.qdd_time
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "ArmPeaks(qd={}, qd_chain={}, qd_time={}, qdd={}, qdd_chain={}, qdd_time={})",
            p.qd, p.qd_chain, p.qd_time, p.qdd, p.qdd_chain, p.qdd_time
        )
    }
}

/// A planned gate move (made by :func:`plan_gate` or
/// :func:`fastest_feasible`): three legs overlapped by ``k_mix``, with the
/// robot it was planned for.
#[pyclass(frozen, name = "GatePlan", module = "rrss")]
pub struct PyGatePlan {
    plan: GatePlan<f64>,
    peaks: ArmPeaks<f64>,
    robot: PyRobot,
    spec: GateSpec<f64>,
    sweep: Option<Vec<SweepRow<f64>>>,
}

#[pymethods]
impl PyGatePlan {
    /// The overlap ratio k_mix.
    #[getter]
    fn k_mix(&self) -> f64 {
        self.plan.k_mix()
    }
    /// Lower bound of k_mix for these legs, max(0, 1 - T2 / (T1 + T3)).
    #[getter]
    fn k_mix_min(&self) -> f64 {
        self.plan.legs().k_mix_min()
    }
    /// Total time T_sum (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.plan.duration()
    }
    /// Durations (T1, T2, T3) of the lift, traverse and descent (s).
    #[getter]
    fn leg_durations(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.plan.legs().durations();
        (a, b, c)
    }
    /// Start times (0, t21, t32) of the three legs (s).
    #[getter]
    fn starts(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.plan.starts();
        (a, b, c)
    }
    /// Peak accelerations (lift, traverse, descent) the legs were planned with (m/s^2).
    #[getter]
    fn a_max(&self) -> (f64, f64, f64) {
        (
            self.spec.lift.a_max,
            self.spec.traverse.a_max,
            self.spec.descent.a_max,
        )
    }
    /// Peak angular acceleration of the rotation (rad/s^2).
    #[getter]
    fn rotation_a_max(&self) -> f64 {
        self.spec.rotation_a_max
    }
    /// Start pose (x, y, z, theta) (m, rad).
    #[getter]
    fn pick<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        array(py, self.plan.legs().gate.pick.as_slice().to_vec(), &[4])
    }
    /// End pose (x, y, z, theta) (m, rad).
    #[getter]
    fn place<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        array(py, self.plan.legs().gate.place.as_slice().to_vec(), &[4])
    }
    /// Lift height above the pick pose (m).
    #[getter]
    fn lift(&self) -> f64 {
        self.plan.legs().gate.lift
    }
    /// The robot the plan was made for.
    #[getter]
    fn robot(&self) -> PyRobot {
        self.robot.clone()
    }
    /// Peak arm angular velocity and acceleration over the move.
    #[getter]
    fn peaks(&self) -> PyArmPeaks {
        PyArmPeaks { inner: self.peaks }
    }
    /// The k_mix sweep behind an entropy choice (dict of arrays as returned
    /// by :func:`sweep_kmix`), or None for the other rules.
    #[getter]
    fn sweep<'py>(&self, py: Python<'py>) -> Res<Option<Bound<'py, PyDict>>> {
        self.sweep
            .as_deref()
            .map(|rows| sweep_dict(py, rows))
            .transpose()
    }

    /// Pose, velocity and acceleration ``(pose, velocity, acceleration)``
    /// (m, rad; m/s, rad/s; m/s^2, rad/s^2) at times ``t`` (s, a number or
    /// an array): arrays of shape ``t.shape + (4,)``. Before 0 the move
    /// rests at the pick pose, from ``duration`` on at the place pose.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> Res<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let t = floats(t, "t")?;
        if let Some(i) = t.data.iter().position(|x| !x.is_finite()) {
            return Err(Fail::arg(format!(
                "t must be finite (got {} at index {i})",
                t.data[i]
            )));
        }
        let plan = self.plan;
        let n = t.data.len() * 4;
        let (p, v, a) = py.detach(|| -> Res<(Vec<f64>, Vec<f64>, Vec<f64>)> {
            let (mut p, mut v, mut a) = (
                zeros(n, "pose")?,
                zeros(n, "velocity")?,
                zeros(n, "acceleration")?,
            );
            for (i, &ti) in t.data.iter().enumerate() {
                let s = plan.state(ti);
                p[4 * i..4 * i + 4].copy_from_slice(s.pose.as_slice());
                v[4 * i..4 * i + 4].copy_from_slice(s.velocity.as_slice());
                a[4 * i..4 * i + 4].copy_from_slice(s.acceleration.as_slice());
            }
            Ok((p, v, a))
        })?;
        let mut shape = t.shape.clone();
        shape.push(4);
        Ok((
            array(py, p, &shape)?,
            array(py, v, &shape)?,
            array(py, a, &shape)?,
        ))
    }

    /// Samples the move at the period ``dt`` (s) for the drives: setpoints
    /// at t = 0, dt, 2 dt, ... up to the first one at or after the end
    /// (which is the place pose at rest). One call returns every column as
    /// a dict of float64 arrays: ``t`` (n,), ``pose``, ``velocity``,
    /// ``acceleration`` (n, 4; m, rad and derivatives), ``q``, ``qd``,
    /// ``qdd`` (n, 4; arm angles in rad, rad/s, rad/s^2). With
    /// ``positions_only=True`` only ``t``, ``pose`` and ``q`` (faster).
    #[pyo3(signature = (dt, *, positions_only=false))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        dt: f64,
        positions_only: bool,
    ) -> Res<Bound<'py, PyDict>> {
        // The binding's own cap on the count (memory), before the core's stream.
        sample_count(dt, self.plan.duration(), "dt")?;
        let (robot, plan) = (self.robot.inner, self.plan);
        let cols = py.detach(|| -> Res<Vec<(&'static str, Vec<f64>, usize)>> {
            let stream = Setpoints::new(&robot, &plan, dt)?;
            let n = stream.count_total() as usize;
            let mut t = zeros(n, "t")?;
            let mut pose = zeros(4 * n, "pose")?;
            let mut q = zeros(4 * n, "q")?;
            if positions_only {
                let rows = t
                    .iter_mut()
                    .zip(pose.chunks_exact_mut(4))
                    .zip(q.chunks_exact_mut(4));
                for (i, ((t, pose), q)) in rows.enumerate() {
                    match stream.positions(i as u32) {
                        Ok((ti, x, a)) => {
                            *t = ti;
                            pose.copy_from_slice(x.as_slice());
                            q.copy_from_slice(a.as_slice());
                        }
                        Err(e) => return Err(at_time(e, i as f64 * dt)),
                    }
                }
                return Ok(vec![("t", t, 1), ("pose", pose, 4), ("q", q, 4)]);
            }
            let mut vel = zeros(4 * n, "velocity")?;
            let mut acc = zeros(4 * n, "acceleration")?;
            let mut qd = zeros(4 * n, "qd")?;
            let mut qdd = zeros(4 * n, "qdd")?;
            let rows = t.iter_mut().zip(
                pose.chunks_exact_mut(4).zip(vel.chunks_exact_mut(4)).zip(
                    acc.chunks_exact_mut(4)
                        .zip(q.chunks_exact_mut(4))
                        .zip(qd.chunks_exact_mut(4).zip(qdd.chunks_exact_mut(4))),
                ),
            );
            for (i, (sp, (t, ((pose, vel), ((acc, q), (qd, qdd)))))) in stream.zip(rows).enumerate()
            {
                match sp {
                    Ok(sp) => {
                        *t = sp.t;
                        pose.copy_from_slice(sp.cartesian.pose.as_slice());
                        vel.copy_from_slice(sp.cartesian.velocity.as_slice());
                        acc.copy_from_slice(sp.cartesian.acceleration.as_slice());
                        q.copy_from_slice(sp.joints.q.as_slice());
                        qd.copy_from_slice(sp.joints.qd.as_slice());
                        qdd.copy_from_slice(sp.joints.qdd.as_slice());
                    }
                    Err(e) => return Err(at_time(e, i as f64 * dt)),
                }
            }
            Ok(vec![
                ("t", t, 1),
                ("pose", pose, 4),
                ("velocity", vel, 4),
                ("acceleration", acc, 4),
                ("q", q, 4),
                ("qd", qd, 4),
                ("qdd", qdd, 4),
            ])
        })?;
        let d = PyDict::new(py);
        for (name, data, width) in cols {
            let n = data.len() / width;
            let shape: &[usize] = if width == 1 { &[n] } else { &[n, width] };
            d.set_item(name, array(py, data, shape)?).map_err(py_fail)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "GatePlan(k_mix={}, duration={}, leg_durations={:?})",
            self.plan.k_mix(),
            self.plan.duration(),
            self.plan.legs().durations()
        )
    }
}

/// A core error at sample time `t`.
#[cold]
fn at_time(e: rrss_core::Error, t: f64) -> Fail {
    Fail::arg(format!("{e} (at t = {t} s)"))
}

/// The result of :func:`fastest_feasible`.
#[pyclass(frozen, name = "Fastest", module = "rrss")]
pub struct PyFastest {
    /// Factor applied to every acceleration limit.
    #[pyo3(get)]
    scale: f64,
    /// The limit that binds: "qd_max" or "qdd_max".
    #[pyo3(get)]
    binding: &'static str,
    plan: PyGatePlan,
}

#[pymethods]
impl PyFastest {
    /// The plan at the scaled limits (its ``a_max`` are the scaled values).
    #[getter]
    fn plan(&self) -> PyGatePlan {
        PyGatePlan {
            plan: self.plan.plan,
            peaks: self.plan.peaks,
            robot: self.plan.robot.clone(),
            spec: self.plan.spec,
            sweep: None,
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "Fastest(scale={}, binding={:?}, a_max={:?}, duration={})",
            self.scale,
            self.binding,
            self.plan.a_max(),
            self.plan.duration()
        )
    }
}
