//! `rrss.GatePlan`, `rrss.ArmPeaks` and `rrss.Fastest`: a planned gate
//! move, its evaluation at times and its fixed-period sampling.

use crate::convert::{array, floats, zeros};
use crate::error::{Fail, Res};
use crate::gate_args::sweep_dict;
use crate::robot::PyRobot;
use crate::sample;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrss_core::{ArmPeaks, GatePlan, GateSpec, SweepRow, Trajectory};

/// Peak active-arm angular velocity and acceleration over a plan, from the
/// analytic kinematics (paper eq. 4-6).
#[pyclass(frozen, name = "ArmPeaks", module = "rrss")]
#[derive(Clone)]
pub struct PyArmPeaks {
    pub(crate) inner: ArmPeaks<f64>,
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
    pub(crate) plan: GatePlan<f64>,
    pub(crate) peaks: ArmPeaks<f64>,
    pub(crate) robot: PyRobot,
    pub(crate) spec: GateSpec<f64>,
    pub(crate) sweep: Option<Vec<SweepRow<f64>>>,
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
        evaluate(py, &self.plan, t)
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
        sample::sample(py, &self.robot.inner, &self.plan, dt, positions_only)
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

/// Pose, velocity and acceleration of `path` at times `t` (s, a number or
/// an array): three arrays of shape ``t.shape + (4,)``, what the
/// ``evaluate`` methods return.
pub(crate) fn evaluate<'py, P: Trajectory<f64> + Sync>(
    py: Python<'py>,
    path: &P,
    t: &Bound<'py, PyAny>,
) -> Res<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let t = floats(t, "t")?;
    if let Some(i) = t.data.iter().position(|x| !x.is_finite()) {
        return Err(Fail::arg(format!(
            "t must be finite (got {} at index {i})",
            t.data[i]
        )));
    }
    let n = t.data.len() * 4;
    let (p, v, a) = py.detach(|| -> Res<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let (mut p, mut v, mut a) = (
            zeros(n, "pose")?,
            zeros(n, "velocity")?,
            zeros(n, "acceleration")?,
        );
        for (i, &ti) in t.data.iter().enumerate() {
            let s = path.state(ti);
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

/// The result of :func:`fastest_feasible`.
#[pyclass(frozen, name = "Fastest", module = "rrss")]
pub struct PyFastest {
    /// Factor applied to every acceleration limit.
    #[pyo3(get)]
    pub(crate) scale: f64,
    /// The limit that binds: "qd_max" or "qdd_max".
    #[pyo3(get)]
    pub(crate) binding: &'static str,
    pub(crate) plan: PyGatePlan,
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
