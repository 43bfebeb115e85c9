//! The robot's dynamic model as Python dicts (`Robot.motor`,
//! `Robot.bodies` and the `motor=` / `bodies=` keywords of `Robot`), and
//! what a move asks of the motors: `rrss.MotorDuty` (the core's
//! [`MotorDuty`]).

use crate::convert::{array, type_name, Num};
use crate::error::{Fail, Res};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};
use rrss_core::plan::MotorDuty;
use rrss_core::{Bodies, Motor};

/// The fields of a motor by their names (the robot file's `[motor]` keys).
pub(crate) fn motor_fields(m: &mut Motor<f64>) -> [(&'static str, &mut f64); 6] {
    [
        ("rotor_inertia", &mut m.rotor_inertia),
        ("rated_torque", &mut m.rated_torque),
        ("peak_torque", &mut m.peak_torque),
        ("max_speed", &mut m.max_speed),
        ("viscous", &mut m.viscous),
        ("coulomb", &mut m.coulomb),
    ]
}

/// The fields of the bodies by their names (the robot file's `[bodies]` keys).
pub(crate) fn bodies_fields(b: &mut Bodies<f64>) -> [(&'static str, &mut f64); 10] {
    [
        ("platform_mass", &mut b.platform_mass),
        ("platform_inertia", &mut b.platform_inertia),
        ("payload_mass", &mut b.payload_mass),
        ("arm_mass", &mut b.arm_mass),
        ("arm_com", &mut b.arm_com),
        ("arm_inertia", &mut b.arm_inertia),
        ("fork_inertia", &mut b.fork_inertia),
        ("rod_mass", &mut b.rod_mass),
        ("rod_platform_share", &mut b.rod_platform_share),
        ("gravity", &mut b.gravity),
    ]
}

/// Sets the `fields` named by the keys of `obj` (argument `name`, a dict
/// of numbers) to its values. A key that is not a field is a PlanError
/// naming it and listing the fields; a value that is not a number, or an
/// argument that is not a dict, a TypeError. Values are checked by the
/// core afterwards.
pub(crate) fn set_fields<const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    fields: [(&'static str, &mut f64); N],
) -> Res<()> {
    let names = fields
        .iter()
        .map(|(k, _)| format!("{k:?}"))
        .collect::<Vec<_>>()
        .join(", ");
    let keys = || names.as_str();
    let dict = obj.cast::<PyDict>().map_err(|_| {
        Fail::type_of(format!(
            "{name} must be a dict of numbers with keys among {}, not {}",
            keys(),
            type_name(obj)
        ))
    })?;
    let mut fields = fields;
    for (k, v) in dict.iter() {
        let key = k
            .cast::<PyString>()
            .map_err(|_| {
                Fail::type_of(format!(
                    "{name} keys must be text (among {}), not {}",
                    keys(),
                    type_name(&k)
                ))
            })?
            .to_str()
            .map_err(|e| Fail::arg(format!("{name}: {e}")))?
            .to_string();
        let Some(slot) = fields.iter_mut().find(|(f, _)| *f == key) else {
            return Err(Fail::arg(format!(
                "{name}[{key:?}] is not a parameter of the {name}; the keys are {}",
                keys()
            )));
        };
        let Num(value) = v.extract::<Num>().map_err(|_| {
            Fail::type_of(format!(
                "{name}[{key:?}] must be a real number, not {}",
                type_name(&v)
            ))
        })?;
        *slot.1 = value;
    }
    Ok(())
}

/// `fields` as a dict of floats.
pub(crate) fn fields_dict<'py, const N: usize>(
    py: Python<'py>,
    fields: [(&'static str, &mut f64); N],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in fields {
        d.set_item(k, *v)?;
    }
    Ok(d)
}

/// `v` as a numpy array of shape (4,).
fn vec4<'py>(py: Python<'py>, v: &nalgebra::Vector4<f64>) -> Res<Bound<'py, PyAny>> {
    array(py, v.as_slice().to_vec(), &[4])
}

/// Pickled form of a [`MotorDuty`] and the motor it is rated against:
/// duration, peak torque, its time, the integral of the squared torque,
/// peak speed, and the motor's six parameters in the order of
/// [`motor_fields`].
type DutyState = (f64, [f64; 4], [f64; 4], [f64; 4], [f64; 4], [f64; 6]);

/// What a move or a cycle asks of each of the four motors (made by
/// :meth:`GatePlan.motor_duty`, :meth:`Cycle.motor_duty` and
/// :meth:`Cycle.fastest`): peak and RMS torque (N m at the motor shaft)
/// and peak speed (rad/s), with their use of the robot's motor ratings
/// (:attr:`Robot.motor`), the check a servo vendor's sizing tool makes.
///
/// Peaks come from the plan's analytic arm motion, refined between
/// samples; the RMS torque ``sqrt(integral of tau^2 dt / duration)``
/// from Gauss-Legendre quadrature on the same sampling. A value like
/// the other classes (``==``, pickling, copying).
#[pyclass(frozen, eq, from_py_object, name = "MotorDuty", module = "rrss")]
#[derive(Clone, PartialEq)]
pub struct PyMotorDuty {
    pub(crate) duty: MotorDuty<f64>,
    /// The motor whose ratings `use` compares with.
    pub(crate) motor: Motor<f64>,
}

impl PyMotorDuty {
    fn state(&self) -> DutyState {
        let d = &self.duty;
        let a = |v: &nalgebra::Vector4<f64>| [v[0], v[1], v[2], v[3]];
        let mut m = self.motor;
        (
            d.duration,
            a(&d.peak_torque),
            a(&d.peak_torque_time),
            a(&d.torque_squared),
            a(&d.peak_speed),
            motor_fields(&mut m).map(|(_, v)| *v),
        )
    }
}

#[pymethods]
impl PyMotorDuty {
    /// Length of the stretch of time (s): the move, or the whole cycle
    /// with its dwells.
    #[getter]
    fn duration(&self) -> f64 {
        self.duty.duration
    }
    /// Peak |torque| of each motor (N m), shape (4,).
    #[getter]
    fn peak_torque<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        vec4(py, &self.duty.peak_torque)
    }
    /// When each motor's peak torque is reached (s from the start), shape (4,).
    #[getter]
    fn peak_torque_time<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        vec4(py, &self.duty.peak_torque_time)
    }
    /// RMS torque of each motor over the stretch (N m), shape (4,): the
    /// value to compare with the motor's rated (continuous) torque.
    #[getter]
    fn rms_torque<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        vec4(py, &self.duty.rms_torque())
    }
    /// Integral of each motor's squared torque over the stretch
    /// (N^2 m^2 s), shape (4,).
    #[getter]
    fn torque_squared<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        vec4(py, &self.duty.torque_squared)
    }
    /// Peak |speed| of each motor (rad/s, the arm's through the gear),
    /// shape (4,).
    #[getter]
    fn peak_speed<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyAny>> {
        vec4(py, &self.duty.peak_speed)
    }
    /// The use of the motor's ratings (1 is at the rating): dict of
    /// arrays of shape (4,), ``peak_torque`` (over the motor's
    /// ``peak_torque``), ``rms_torque`` (over its ``rated_torque``) and
    /// ``speed`` (peak speed over its ``max_speed``).
    #[getter]
    #[pyo3(name = "use")]
    fn use_of<'py>(&self, py: Python<'py>) -> Res<Bound<'py, PyDict>> {
        let u = self.duty.use_of(&self.motor);
        let d = PyDict::new(py);
        for (k, v) in [
            ("peak_torque", u.peak_torque),
            ("rms_torque", u.rms_torque),
            ("speed", u.speed),
        ] {
            d.set_item(k, vec4(py, &v)?)?;
        }
        Ok(d)
    }
    /// The motor the use is of (as :attr:`Robot.motor`).
    #[getter]
    fn motor<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut m = self.motor;
        fields_dict(py, motor_fields(&mut m))
    }
    /// Pickling: the duty's values and the motor.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let state = slf.get().state().into_pyobject(slf.py())?;
        let args = PyTuple::new(slf.py(), [state])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }
    /// The duty of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, state: DutyState) -> Self {
        let (duration, peak, peak_time, squared, speed, motor) = state;
        let v = nalgebra::Vector4::from;
        let mut m = Motor::default();
        for ((_, dst), src) in motor_fields(&mut m).into_iter().zip(motor) {
            *dst = src;
        }
        PyMotorDuty {
            duty: MotorDuty {
                duration,
                peak_torque: v(peak),
                peak_torque_time: v(peak_time),
                torque_squared: v(squared),
                peak_speed: v(speed),
            },
            motor: m,
        }
    }
    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }
    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }
    fn __repr__(&self) -> String {
        let d = &self.duty;
        let l =
            |v: nalgebra::Vector4<f64>| format!("[{:?}, {:?}, {:?}, {:?}]", v[0], v[1], v[2], v[3]);
        format!(
            "MotorDuty(duration={:?}, peak_torque={}, rms_torque={}, peak_speed={})",
            d.duration,
            l(d.peak_torque),
            l(d.rms_torque()),
            l(d.peak_speed)
        )
    }
}
