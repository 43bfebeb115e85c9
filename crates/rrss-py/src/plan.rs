//! `rrss.GatePlan`, `rrss.ArmPeaks` and `rrss.Fastest`: a planned gate
//! move, its evaluation at times and its fixed-period sampling.
//!
//! Every class is a value: immutable, compared with `==`, pickled as the
//! inputs it was planned from (planned again when unpickled: the same
//! plan bit for bit) with the results that cost a search (peaks, the
//! sweep, the scale of `fastest_feasible`), and `copy`/`deepcopy` return
//! the object itself.

use crate::convert::{array, floats, zeros, Num, Whole};
use crate::dynamics::PyMotorDuty;
use crate::error::{Fail, Res};
use crate::gate_args::sweep_dict;
use crate::law::PyLaw;
use crate::optimal::{bound_of, PyTimeOptimal};
use crate::robot::PyRobot;
use crate::sample::{self, Units};
use crate::signals::Signals;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use rrss_core::kmix::clearance_z;
use rrss_core::plan::{MotorDuty, Peak};
use rrss_core::{
    arm_peaks, ArmLimits, ArmPeaks, Clearance, Constraints, GateLegs, GateMove, GatePlan, GateSpec,
    LegSpec, Limit, Robot, SweepRow, Trajectory,
};

/// A peak as plain values: (value, chain, time).
type PeakState = (f64, u8, f64);

/// Pickled form of [`ArmPeaks`]: qd, its chain and time, qdd, its chain
/// and time, and the optional jerk and torque peaks.
type PeaksState = (
    f64,
    u8,
    f64,
    f64,
    u8,
    f64,
    Option<PeakState>,
    Option<PeakState>,
);

/// Peak active-arm angular velocity, acceleration and jerk and peak motor
/// torque over a plan, from the analytic kinematics (paper eq. 4-6) and
/// the inverse dynamics, refined between samples.
#[pyclass(frozen, eq, from_py_object, name = "ArmPeaks", module = "rrss")]
#[derive(Clone, PartialEq)]
pub struct PyArmPeaks {
    pub(crate) inner: ArmPeaks<f64>,
}

impl PyArmPeaks {
    fn state(&self) -> PeaksState {
        let p = &self.inner;
        let peak = |p: Option<Peak<f64>>| p.map(|p| (p.value, p.chain, p.time));
        (
            p.qd,
            p.qd_chain,
            p.qd_time,
            p.qdd,
            p.qdd_chain,
            p.qdd_time,
            peak(p.qddd),
            peak(p.torque),
        )
    }

    fn from_state(s: PeaksState) -> Self {
        let peak = |p: Option<PeakState>| p.map(|(value, chain, time)| Peak { value, chain, time });
        PyArmPeaks {
            inner: ArmPeaks {
                qd: s.0,
                qd_chain: s.1,
                qd_time: s.2,
                qdd: s.3,
                qdd_chain: s.4,
                qdd_time: s.5,
                qddd: peak(s.6),
                torque: peak(s.7),
            },
        }
    }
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
    /// Peak |angular jerk| over all arms (rad/s^3; between the instants
    /// where a law's acceleration jumps, where the jerk is an impulse).
    /// Measured on every plan the module makes; None only in a plan
    /// pickled by an older version that did not measure it.
    #[getter]
    fn qddd(&self) -> Option<f64> {
        self.inner.qddd.map(|p| p.value)
    }
    /// Chain (1 to 4) with the peak angular jerk (None as :attr:`qddd`).
    #[getter]
    fn qddd_chain(&self) -> Option<u8> {
        self.inner.qddd.map(|p| p.chain)
    }
    /// Time of the peak angular jerk (s; None as :attr:`qddd`).
    #[getter]
    fn qddd_time(&self) -> Option<f64> {
        self.inner.qddd.map(|p| p.time)
    }
    /// Peak |motor torque| over the four motors (N m at the motor shaft,
    /// :meth:`Robot.inverse_dynamics`); None as :attr:`qddd`.
    #[getter]
    fn torque(&self) -> Option<f64> {
        self.inner.torque.map(|p| p.value)
    }
    /// Motor (chain 1 to 4) with the peak torque (None as :attr:`qddd`).
    #[getter]
    fn torque_chain(&self) -> Option<u8> {
        self.inner.torque.map(|p| p.chain)
    }
    /// Time of the peak motor torque (s; None as :attr:`qddd`).
    #[getter]
    fn torque_time(&self) -> Option<f64> {
        self.inner.torque.map(|p| p.time)
    }
    /// Pickling: the peaks' values.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let state = slf.get().state().into_pyobject(slf.py())?;
        let args = PyTuple::new(slf.py(), [state])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// The peaks of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, state: PeaksState) -> Self {
        Self::from_state(state)
    }
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        let opt = |v: Option<Peak<f64>>| v.map_or("None".to_string(), |p| format!("{:?}", p.value));
        format!(
            "ArmPeaks(qd={:?}, qd_chain={}, qd_time={:?}, qdd={:?}, qdd_chain={}, qdd_time={:?}, qddd={}, torque={})",
            p.qd,
            p.qd_chain,
            p.qd_time,
            p.qdd,
            p.qdd_chain,
            p.qdd_time,
            opt(p.qddd),
            opt(p.torque)
        )
    }
}

/// `("a", "b")` as Python writes a tuple of strings.
fn names_tuple(names: &[&str]) -> String {
    match names {
        [] => "()".into(),
        [one] => format!("('{one}',)"),
        _ => format!(
            "({})",
            names
                .iter()
                .map(|n| format!("'{n}'"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The limits that may be set, in the order of [`ArmLimits::exceeded`],
/// then the clearance and the cycle's RMS torque: to read a pickled
/// limit name back.
const LIMITS: [Limit; 6] = [
    Limit::ArmVelocity,
    Limit::ArmAcceleration,
    Limit::ArmJerk,
    Limit::MotorTorque,
    Limit::Clearance,
    Limit::MotorRms,
];

/// A limit by its parameter's name (`qd_max`, ..).
pub(crate) fn limit_named(name: &str) -> Res<Limit> {
    LIMITS
        .into_iter()
        .find(|l| l.param().name == name)
        .ok_or_else(|| Fail::arg(format!("state: unknown limit {name:?}")))
}

/// Pickled form of a leg's spec: law, a_max, v_max.
type LegState = (PyLaw, f64, Option<f64>);

/// Pickled form of the limits: qd_max, qdd_max, qddd_max, torque_max and
/// the clearance (z_min, radius).
type LimitsState = (f64, f64, Option<f64>, Option<f64>, Option<(f64, f64)>);

/// Pickled form of a gate plan (see [`PyGatePlan::__reduce__`]).
type PlanState = (
    PyRobot,
    [f64; 4],
    [f64; 4],
    f64,
    [LegState; 3],
    (f64, Option<f64>),
    f64,
    PyArmPeaks,
    LimitsState,
    Option<Vec<(f64, f64, f64, f64, f64)>>,
);

/// A planned gate move (made by :func:`plan_gate` or
/// :func:`fastest_feasible`): three legs overlapped by ``k_mix``, with the
/// robot it was planned for and the limits it was chosen by or checked
/// against.
///
/// A value: ``==`` compares everything above; pickling keeps the inputs
/// (planned again on loading, the same plan bit for bit) with the peaks
/// and the sweep, so that plans can be returned from worker processes.
#[pyclass(frozen, name = "GatePlan", module = "rrss")]
pub struct PyGatePlan {
    pub(crate) plan: GatePlan<f64>,
    pub(crate) peaks: ArmPeaks<f64>,
    pub(crate) robot: PyRobot,
    pub(crate) spec: GateSpec<f64>,
    /// The limits the constrained rule kept, or the others are checked
    /// against (the robot's arm limits with the call's overrides).
    pub(crate) limits: Constraints<f64>,
    pub(crate) sweep: Option<Vec<SweepRow<f64>>>,
}

/// Share of a limit by which a peak may pass it and still count as
/// keeping it: rounding. The fastest-feasible scaling puts a peak on its
/// limit in closed form, which lands within a few units in the last place
/// of it, on either side.
const ROUNDING: f64 = 1e-12;

impl PyGatePlan {
    /// The parameter names of the limits the plan exceeds (by more than
    /// [`ROUNDING`]).
    fn exceeded(&self) -> Vec<&'static str> {
        let (a, p) = (&self.limits.arms, &self.peaks);
        let beyond = |limit: &Limit| {
            let (value, max) = match limit {
                Limit::ArmVelocity => (Some(p.qd), Some(a.qd_max)),
                Limit::ArmAcceleration => (Some(p.qdd), Some(a.qdd_max)),
                Limit::ArmJerk => (p.qddd.map(|x| x.value), a.qddd_max),
                Limit::MotorTorque => (p.torque.map(|x| x.value), a.torque_max),
                _ => (None, None),
            };
            match (value, max) {
                (Some(v), Some(m)) => v > m * (1.0 + ROUNDING),
                _ => true,
            }
        };
        let mut out: Vec<&'static str> = a
            .exceeded(p)
            .filter(beyond)
            .map(|l| l.param().name)
            .collect();
        if let Some(cl) = &self.limits.clearance {
            if clearance_z(&self.plan, cl).is_some_and(|z| z < cl.z_min) {
                out.push(Limit::Clearance.param().name);
            }
        }
        out
    }

    fn state(&self) -> PlanState {
        let gate = &self.plan.legs().gate;
        let leg = |l: &LegSpec<f64>| (PyLaw { inner: l.law }, l.a_max, l.v_max);
        let a = &self.limits.arms;
        (
            self.robot.clone(),
            gate.pick.into(),
            gate.place.into(),
            gate.lift,
            [
                leg(&self.spec.lift),
                leg(&self.spec.traverse),
                leg(&self.spec.descent),
            ],
            (self.spec.rotation_a_max, self.spec.rotation_v_max),
            self.plan.k_mix(),
            PyArmPeaks { inner: self.peaks },
            (
                a.qd_max,
                a.qdd_max,
                a.qddd_max,
                a.torque_max,
                self.limits.clearance.map(|c| (c.z_min, c.radius)),
            ),
            self.sweep.as_ref().map(|rows| {
                rows.iter()
                    .map(|r| (r.k_mix, r.duration, r.peak_qd, r.peak_qdd, r.score))
                    .collect()
            }),
        )
    }

    fn from_state(s: PlanState) -> Res<Self> {
        let (robot, pick, place, lift, legs, rotation, k_mix, peaks, limits, sweep) = s;
        let leg = |(law, a_max, v_max): &LegState| LegSpec {
            law: law.inner,
            a_max: *a_max,
            v_max: *v_max,
        };
        let spec = GateSpec {
            lift: leg(&legs[0]),
            traverse: leg(&legs[1]),
            descent: leg(&legs[2]),
            rotation_a_max: rotation.0,
            rotation_v_max: rotation.1,
        };
        let gate = GateMove {
            pick: pick.into(),
            place: place.into(),
            lift,
        };
        let plan = GatePlan::new(GateLegs::plan(&gate, &spec)?, k_mix)?;
        let (qd_max, qdd_max, qddd_max, torque_max, clearance) = limits;
        Ok(PyGatePlan {
            plan,
            // A plan pickled before every plan measured them.
            peaks: all_peaks(&robot.inner, &plan, peaks.inner)?,
            robot,
            spec,
            limits: Constraints {
                arms: ArmLimits {
                    qd_max,
                    qdd_max,
                    qddd_max,
                    torque_max,
                },
                clearance: clearance.map(|(z_min, radius)| Clearance { z_min, radius }),
            },
            sweep: sweep.map(|rows| {
                rows.into_iter()
                    .map(|(k_mix, duration, peak_qd, peak_qdd, score)| SweepRow {
                        k_mix,
                        duration,
                        peak_qd,
                        peak_qdd,
                        score,
                    })
                    .collect()
            }),
        })
    }

    /// A copy (the same values in a new object).
    pub(crate) fn duplicate(&self) -> Self {
        PyGatePlan {
            plan: self.plan,
            peaks: self.peaks,
            robot: self.robot.clone(),
            spec: self.spec,
            limits: self.limits,
            sweep: self.sweep.clone(),
        }
    }
}

impl PartialEq for PyGatePlan {
    fn eq(&self, other: &Self) -> bool {
        self.plan == other.plan
            && self.peaks == other.peaks
            && self.robot == other.robot
            && self.spec == other.spec
            && self.limits == other.limits
            && self.sweep == other.sweep
    }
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
    /// Peak arm angular velocity, acceleration and jerk and peak motor
    /// torque over the move.
    #[getter]
    fn peaks(&self) -> PyArmPeaks {
        PyArmPeaks { inner: self.peaks }
    }
    /// The limits the plan was chosen by (``k_mix="constrained"``,
    /// :func:`fastest_feasible`) or checked against (a fixed or an
    /// entropy k_mix): dict of ``qd_max`` (rad/s) and ``qdd_max``
    /// (rad/s^2), and when set ``qddd_max`` (rad/s^3), ``torque_max``
    /// (N m), ``z_min`` and ``radius`` (m, the clearance).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = &self.limits.arms;
        let d = PyDict::new(py);
        d.set_item("qd_max", a.qd_max)?;
        d.set_item("qdd_max", a.qdd_max)?;
        for (k, v) in [("qddd_max", a.qddd_max), ("torque_max", a.torque_max)] {
            if let Some(v) = v {
                d.set_item(k, v)?;
            }
        }
        if let Some(c) = &self.limits.clearance {
            d.set_item("z_min", c.z_min)?;
            d.set_item("radius", c.radius)?;
        }
        Ok(d)
    }
    /// The limits of :attr:`limits` the plan exceeds, by name
    /// (``"qd_max"``, ``"qdd_max"``, ``"qddd_max"``, ``"torque_max"``,
    /// ``"z_min"``), in that order, by more than rounding (a relative
    /// 1e-12: a scaled plan's peak lands on its limit within a few units
    /// in the last place); empty when it keeps them all (always for the
    /// constrained rule, :func:`fastest_feasible` and
    /// :func:`fastest_move`). A fixed k_mix is the caller's choice: it is
    /// reported, not refused.
    #[getter]
    fn violations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.exceeded())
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
    /// ``qdd`` (n, 4; arm angles and rates). With ``positions_only=True``
    /// only ``t``, ``pose`` and ``q`` (faster). ``units`` is the unit of
    /// the arm columns: ``"rad"`` (rad, rad/s, rad/s^2; default),
    /// ``"deg"``, or ``"counts"`` (drive positions in whole encoder
    /// counts, rates in counts/s and counts/s^2, through the robot's
    /// drive table :attr:`Robot.drive`; what the ``rrss`` command writes
    /// with ``--units counts``). With ``torques=True`` also
    /// ``motor_torque`` and ``arm_torque`` (n, 4): the torque
    /// feedforward of :meth:`Robot.inverse_dynamics` at each setpoint,
    /// in N m (positive drives alpha up); with ``units="counts"`` the
    /// motor torque is in per mille of the motor's rated torque
    /// (``Robot.motor["rated_torque"]``) in the drive's counting
    /// direction, ``1000 sign tau / rated_torque``, not rounded (the
    /// torque unit of CiA 402 drives, as the target torque 0x6071 and
    /// the torque offset 0x60B2), while the arm torque stays in N m. Not
    /// with ``positions_only=True``. Ctrl-C interrupts a long sample.
    #[pyo3(signature = (dt, *, positions_only=false, units="rad", torques=false))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        dt: Num,
        positions_only: bool,
        units: &str,
        torques: bool,
    ) -> Res<Bound<'py, PyDict>> {
        let units = Units::parse(units)?;
        sample::sample(
            py,
            &self.robot.inner,
            &self.plan,
            dt.0,
            positions_only,
            units,
            torques,
        )
    }

    /// What the move asks of each motor (:class:`MotorDuty`): peak and
    /// RMS torque (N m) and peak speed (rad/s) over the move, and their
    /// use of the robot's motor ratings.
    fn motor_duty(&self, py: Python<'_>) -> Res<PyMotorDuty> {
        let (robot, plan) = (self.robot.inner, self.plan);
        let duty = py.detach(|| MotorDuty::of_plan(&robot, &plan))?;
        Ok(PyMotorDuty {
            duty,
            motor: robot.dynamics().motor,
        })
    }

    /// The time-optimal traversal of the plan's path (:class:`TimeOptimal`):
    /// the shortest time any timing of the same curve of poses can take,
    /// from rest to rest, within the arm limits ``qd_max`` (rad/s),
    /// ``qdd_max`` (rad/s^2) and, if set, ``torque_max`` (N m at the motor
    /// shaft), each by default the plan's :attr:`limits` (a jerk limit is
    /// not a constraint of the bound). ``nodes`` is the number of grid
    /// points on the path (default 1000; at least two per piece of the
    /// plan and one). Its timing is bang-bang, not jerk-limited.
    #[pyo3(signature = (*, qd_max=None, qdd_max=None, torque_max=None, nodes=None))]
    fn time_optimal(
        &self,
        py: Python<'_>,
        qd_max: Option<Num>,
        qdd_max: Option<Num>,
        torque_max: Option<Num>,
        nodes: Option<Whole>,
    ) -> Res<PyTimeOptimal> {
        bound_of(py, self, qd_max, qdd_max, torque_max, nodes)
    }

    /// Pickling: the robot, the move, the legs' laws and limits, k_mix,
    /// the peaks, the limits and the sweep (see the class).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let state = slf.get().state().into_pyobject(py)?;
        let args = PyTuple::new(py, [state])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// The plan of a pickled state (see `__reduce__`), planned again.
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, state: PlanState) -> Res<Self> {
        Self::from_state(state)
    }
    fn __eq__(&self, other: &Self) -> bool {
        self == other
    }
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }

    pub(crate) fn __repr__(&self) -> String {
        let gate = &self.plan.legs().gate;
        let pose =
            |p: &nalgebra::Vector4<f64>| format!("({:?}, {:?}, {:?}, {:?})", p.x, p.y, p.z, p.w);
        let [t1, t2, t3] = self.plan.legs().durations();
        format!(
            "GatePlan(pick={}, place={}, lift={:?}, a_max={:?}, k_mix={:?}, duration={:?}, \
             leg_durations=({t1:?}, {t2:?}, {t3:?}), violations={})",
            pose(&gate.pick),
            pose(&gate.place),
            gate.lift,
            self.a_max(),
            self.plan.k_mix(),
            self.plan.duration(),
            names_tuple(&self.exceeded())
        )
    }
}

/// `peaks` of `plan` with the jerk and torque peaks that are missing (a
/// scan that did not follow them) measured by the core's [`arm_peaks`].
pub(crate) fn all_peaks(
    robot: &Robot<f64>,
    plan: &GatePlan<f64>,
    peaks: ArmPeaks<f64>,
) -> Res<ArmPeaks<f64>> {
    if peaks.qddd.is_some() && peaks.torque.is_some() {
        return Ok(peaks);
    }
    let all = arm_peaks(robot, plan)?;
    Ok(ArmPeaks {
        qddd: peaks.qddd.or(all.qddd),
        torque: peaks.torque.or(all.torque),
        ..peaks
    })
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
        Signals::new().chunks(t.data.len(), |range| {
            for i in range {
                let s = path.state(t.data[i]);
                p[4 * i..4 * i + 4].copy_from_slice(s.pose.as_slice());
                v[4 * i..4 * i + 4].copy_from_slice(s.velocity.as_slice());
                a[4 * i..4 * i + 4].copy_from_slice(s.acceleration.as_slice());
            }
            Ok(())
        })?;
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

/// The result of :func:`fastest_feasible` and :func:`fastest_move` (a
/// value like :class:`GatePlan`).
#[pyclass(frozen, name = "Fastest", module = "rrss")]
pub struct PyFastest {
    /// Factor applied to every acceleration limit.
    #[pyo3(get)]
    pub(crate) scale: f64,
    /// The limit that binds.
    pub(crate) binding: Limit,
    pub(crate) plan: PyGatePlan,
    /// Plans the search of :func:`fastest_move` scaled (None for
    /// :func:`fastest_feasible`).
    pub(crate) evaluations: Option<usize>,
}

#[pymethods]
impl PyFastest {
    /// The limit that binds: "qd_max", "qdd_max", "qddd_max" or
    /// "torque_max" (the last two only when they are set).
    #[getter]
    fn binding(&self) -> &'static str {
        self.binding.param().name
    }
    /// How many plans the search of :func:`fastest_move` scaled; None for
    /// :func:`fastest_feasible` (one).
    #[getter]
    fn evaluations(&self) -> Option<usize> {
        self.evaluations
    }
    /// The plan at the scaled limits (its ``a_max`` are the scaled values).
    #[getter]
    fn plan(&self) -> PyGatePlan {
        self.plan.duplicate()
    }
    /// Pickling: scale, binding and the plan.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let f = slf.get();
        let state = (
            f.scale,
            f.binding.param().name,
            f.plan.duplicate(),
            f.evaluations,
        )
            .into_pyobject(py)?;
        let args = PyTuple::new(py, [state])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// The result of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        state: (f64, String, Bound<'_, PyGatePlan>, Option<usize>),
    ) -> Res<Self> {
        let (scale, binding, plan, evaluations) = state;
        Ok(PyFastest {
            scale,
            binding: limit_named(&binding)?,
            plan: plan.get().duplicate(),
            evaluations,
        })
    }
    fn __eq__(&self, other: &Self) -> bool {
        self.scale == other.scale
            && self.binding == other.binding
            && self.plan == other.plan
            && self.evaluations == other.evaluations
    }
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }
    fn __repr__(&self) -> String {
        format!(
            "Fastest(scale={:?}, binding='{}', a_max={:?}, k_mix={:?}, duration={:?}, evaluations={})",
            self.scale,
            self.binding.param().name,
            self.plan.a_max(),
            self.plan.plan.k_mix(),
            self.plan.duration(),
            self.evaluations
                .map_or("None".to_string(), |n| n.to_string())
        )
    }
}
