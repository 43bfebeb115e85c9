//! `rrss.TimeOptimal`: the time-optimal traversal of a plan's path, the
//! core's [`time_optimal`], kept as the plan, the limits and the node
//! buffer of the core.
//!
//! The core's [`TimeOptimal`] borrows the plan and the nodes, so this
//! class owns both: the nodes of the first run give the bound, its grid
//! and timing; evaluating or sampling runs the core again on a copy of
//! the buffer (the same inputs give the same nodes, bit for bit) and
//! hands that [`TimeOptimal`], a [`rrss_core::Trajectory`], to the
//! sampler. Nothing of the algorithm is written here.

use crate::convert::{array, with_capacity, Num, Whole};
use crate::error::{g, Fail, Res};
use crate::plan::{evaluate, PyGatePlan};
use crate::sample::{self, Units};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};
use rrss_core::plan::time_optimal::{Node, DEFAULT_NODES};
use rrss_core::{time_optimal, ArmLimits, Error, Limit, TimeOptimal};

/// Most nodes a bound may have (each holds 27 numbers, and the time
/// grows with their count).
const MAX_NODES: usize = 1_000_000;

/// Pickled form: the plan, the limits (qd_max, qdd_max, torque_max) and
/// the number of nodes.
type OptimalState = (PyGatePlan, (f64, f64, Option<f64>), usize);

/// The time-optimal traversal of a plan's path (made by
/// :meth:`GatePlan.time_optimal`): the shortest time in which the robot
/// can follow the same curve of poses, corners included, from rest to
/// rest within the arm velocity and acceleration limits and, if set, the
/// motor torque limit (TOPP-RA on a grid of ``nodes`` points of the
/// path's arc length). It bounds every plan on that path from below:
/// :attr:`ratio` says how much time the smooth plan leaves.
///
/// Its timing is bang-bang in the path acceleration (constant between
/// nodes, jumping at them): it is **not jerk-limited** and not a
/// trajectory for the drives as it is; :meth:`sample` and
/// :meth:`evaluate` give its setpoints like a plan's, to study the
/// bound. The jerk limit is not a constraint of the bound, nor is the
/// motors' viscous friction. A value like the other classes (``==``,
/// pickling computes it again from the plan, copying).
#[pyclass(frozen, name = "TimeOptimal", module = "rrss")]
pub struct PyTimeOptimal {
    plan: PyGatePlan,
    limits: ArmLimits<f64>,
    nodes: Vec<Node<f64>>,
}

/// The core's failure of [`time_optimal`] as a message naming the
/// argument: the limit no timing keeps, or the node count.
fn optimal_failed(e: Error, limits: &ArmLimits<f64>, nodes: usize) -> Fail {
    match e {
        Error::Infeasible { limit } => {
            let value = match limit {
                Limit::MotorTorque => limits.torque_max.unwrap_or(f64::NAN),
                Limit::ArmVelocity => limits.qd_max,
                _ => limits.qdd_max,
            };
            Fail::arg(format!(
                "{} = {}: no timing of the plan's path keeps the {limit}{}",
                limit.param(),
                g(value),
                if limit == Limit::MotorTorque {
                    " (the weight alone exceeds it somewhere on the path)"
                } else {
                    ""
                }
            ))
        }
        Error::BufferTooSmall { needed } => Fail::arg(format!(
            "nodes must be at least {needed} for this plan (two per piece of the plan and one), got {nodes}"
        )),
        other => other.into(),
    }
}

impl PyTimeOptimal {
    /// The bound of `plan`'s path within `limits` on `n` nodes.
    pub(crate) fn compute(
        py: Python<'_>,
        plan: PyGatePlan,
        limits: ArmLimits<f64>,
        n: i64,
    ) -> Res<Self> {
        let n = match usize::try_from(n) {
            Ok(n) if n <= MAX_NODES => n,
            Ok(_) => {
                return Err(Fail::arg(format!(
                    "nodes must not exceed {MAX_NODES} (got {n})"
                )))
            }
            Err(_) => {
                return Err(Fail::arg(format!(
                    "nodes must be a count of grid points, not negative (got {n})"
                )))
            }
        };
        limits.validate()?;
        let mut nodes = with_capacity(n, "the nodes")?;
        nodes.resize(n, Node::default());
        let (robot, path) = (plan.robot.inner, plan.plan);
        py.detach(|| time_optimal(&robot, &path, &limits, &mut nodes).map(|_| ()))
            .map_err(|e| optimal_failed(e, &limits, n))?;
        Ok(PyTimeOptimal {
            plan,
            limits,
            nodes,
        })
    }

    /// Calls `f` with the core's [`TimeOptimal`], computed again (without
    /// the GIL) on a copy of the node buffer.
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&TimeOptimal<'_, f64>) -> Res<R>) -> Res<R> {
        let mut nodes = with_capacity(self.nodes.len(), "the nodes")?;
        nodes.resize(self.nodes.len(), Node::default());
        let (robot, plan, limits) = (&self.plan.robot.inner, &self.plan.plan, &self.limits);
        let buffer: &mut [Node<f64>] = &mut nodes;
        let bound = py
            .detach(move || time_optimal(robot, plan, limits, buffer))
            .map_err(|e| optimal_failed(e, limits, self.nodes.len()))?;
        f(&bound)
    }

    fn duration_s(&self) -> f64 {
        self.nodes.last().map_or(0.0, |n| n.t)
    }
}

#[pymethods]
impl PyTimeOptimal {
    /// The time-optimal duration (s): the bound of every plan on the path.
    #[getter]
    fn duration(&self) -> f64 {
        self.duration_s()
    }
    /// The plan's duration over the bound's (>= 1): how much longer the
    /// smooth plan takes than the fastest traversal of its path.
    #[getter]
    fn ratio(&self) -> f64 {
        self.plan.plan.duration() / self.duration_s()
    }
    /// The plan whose path the bound follows.
    #[getter]
    fn plan(&self) -> PyGatePlan {
        self.plan.duplicate()
    }
    /// The limits of the bound: dict of ``qd_max`` (rad/s) and
    /// ``qdd_max`` (rad/s^2), and when set ``torque_max`` (N m at the
    /// motor shaft).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("qd_max", self.limits.qd_max)?;
        d.set_item("qdd_max", self.limits.qdd_max)?;
        if let Some(t) = self.limits.torque_max {
            d.set_item("torque_max", t)?;
        }
        Ok(d)
    }
    /// The grid and the timing at its nodes, a dict of arrays of shape
    /// (nodes,): ``s`` (the path's arc length from the start, m, the
    /// rotation counted at the platform radius r2), ``s_dot2`` (the
    /// squared path speed s'^2, m^2/s^2), ``s_ddot`` (the path
    /// acceleration s'' from this node to the next, m/s^2; 0 at the last),
    /// ``t`` (the bound's time at the node, s) and ``plan_time`` (the
    /// plan's own time at the same point of the path, s).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyDict>> {
        let n = self.nodes.len();
        type Column = (&'static str, fn(&Node<f64>) -> f64);
        let cols: [Column; 5] = [
            ("s", |n| n.s),
            ("s_dot2", |n| n.x),
            ("s_ddot", |n| n.u),
            ("t", |n| n.t),
            ("plan_time", |n| n.tau),
        ];
        let d = PyDict::new(py);
        for (name, get) in cols {
            let col: Vec<f64> = self.nodes.iter().map(get).collect();
            d.set_item(name, array(py, col, &[n])?)?;
        }
        Ok(d)
    }
    /// Pose, velocity and acceleration ``(pose, velocity, acceleration)``
    /// (m, rad and their derivatives) of the time-optimal timing at times
    /// ``t`` (s, a number or an array): arrays of shape ``t.shape +
    /// (4,)``, at rest at the pick pose before 0 and at the place pose
    /// from :attr:`duration` on.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> Res<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        self.with(py, |bound| evaluate(py, bound, t))
    }
    /// Samples the time-optimal timing at the period ``dt`` (s), as
    /// :meth:`GatePlan.sample` (the same columns, units and
    /// ``torques``): setpoints of a bang-bang path acceleration, not
    /// jerk-limited (see the class).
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
        let robot = &self.plan.robot.inner;
        self.with(py, |bound| {
            sample::sample(py, robot, bound, dt.0, positions_only, units, torques)
        })
    }
    /// Pickling: the plan, the limits and the number of nodes (computed
    /// again on loading, the same bits).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let b = slf.get();
        let l = &b.limits;
        let state: OptimalState = (
            b.plan.duplicate(),
            (l.qd_max, l.qdd_max, l.torque_max),
            b.nodes.len(),
        );
        let args = PyTuple::new(py, [state.into_pyobject(py)?])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// The bound of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        state: (Bound<'_, PyGatePlan>, (f64, f64, Option<f64>), usize),
    ) -> Res<Self> {
        let (plan, (qd_max, qdd_max, torque_max), n) = state;
        let limits = ArmLimits {
            qd_max,
            qdd_max,
            qddd_max: None,
            torque_max,
        };
        Self::compute(py, plan.get().duplicate(), limits, n as i64)
    }
    fn __eq__(&self, other: &Self) -> bool {
        self.plan == other.plan && self.limits == other.limits && self.nodes == other.nodes
    }
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }
    fn __repr__(&self) -> String {
        format!(
            "TimeOptimal(duration={:?}, ratio={:?}, nodes={}, plan={})",
            self.duration_s(),
            self.ratio(),
            self.nodes.len(),
            self.plan.__repr__()
        )
    }
}

/// The arguments of :meth:`GatePlan.time_optimal`: the limits (the plan's
/// with the overrides; the jerk limit is not a constraint of the bound)
/// and the node count.
pub(crate) fn bound_of(
    py: Python<'_>,
    plan: &PyGatePlan,
    qd_max: Option<Num>,
    qdd_max: Option<Num>,
    torque_max: Option<Num>,
    nodes: Option<Whole>,
) -> Res<PyTimeOptimal> {
    let mut limits = plan.limits.arms;
    limits.qddd_max = None;
    if let Some(Num(v)) = qd_max {
        limits.qd_max = v;
    }
    if let Some(Num(v)) = qdd_max {
        limits.qdd_max = v;
    }
    if let Some(Num(v)) = torque_max {
        limits.torque_max = Some(v);
    }
    let n = nodes.map_or(DEFAULT_NODES as i64, |w| w.0);
    PyTimeOptimal::compute(py, plan.duplicate(), limits, n)
}
