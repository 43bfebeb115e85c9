//! `rrss.Law`, `rrss.Profile`, `rrss.Coefficients`: the motion laws.

use crate::convert::{check_duration, floats, opt, scalar_or_array, zeros, Num, MAX_DURATION};
use crate::error::{g, Fail, Res};
use crate::signals::Signals;
use pyo3::prelude::*;
use pyo3::types::{PyTuple, PyType};
use rrss_core::motion::law::LAW_NAMES;
use rrss_core::{Law, Profile};

/// Four arrays (or floats) returned together.
type Four<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
);

/// Looks a law up by name, with the optional lambda1 of the 345-corrected law.
pub fn law_from(name: &str, lambda1: Option<f64>) -> Res<Law<f64>> {
    let law = Law::<f64>::from_name(name).ok_or_else(|| {
        Fail::arg(format!(
            "name must be one of {} (got {name:?})",
            LAW_NAMES.map(|n| format!("{n:?}")).join(", ")
        ))
    })?;
    let law = match (law, lambda1) {
        (law, None) => law,
        (Law::Corrected345 { .. }, Some(lambda1)) => Law::Corrected345 { lambda1 },
        (_, Some(_)) => {
            return Err(Fail::arg(format!(
                "lambda1 applies only to the \"345-corrected\" law, not to {name:?}"
            )))
        }
    };
    law.validate()?;
    Ok(law)
}

/// A point-to-point motion law.
///
/// ``name`` is one of :data:`rrss.LAW_NAMES`: ``"345"``, ``"4567"``,
/// ``"cycloidal"``, ``"modified-sine"``, ``"modified-trapezoid"``,
/// ``"constant-acceleration"``, ``"345-corrected"`` (the paper's
/// 345-corrected trapezoid; ``lambda1`` in [0, 1] is the share of the
/// distance covered by its 3-4-5 pieces, default 0.2023, i.e. the 3-4-5
/// pieces take half the move time). ``lambda1`` is an error for the
/// other laws. Laws are values: equal when name and lambda1 are, and
/// pickled and copied as such.
#[pyclass(frozen, eq, from_py_object, name = "Law", module = "rrss")]
#[derive(Clone, PartialEq)]
pub struct PyLaw {
    pub inner: Law<f64>,
}

#[pymethods]
impl PyLaw {
    #[new]
    #[pyo3(signature = (name, lambda1=None))]
    fn new(name: &str, lambda1: Option<Num>) -> Res<Self> {
        Ok(PyLaw {
            inner: law_from(name, opt(lambda1))?,
        })
    }

    /// Pickling: ``Law(name, lambda1)``.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let me = slf.get();
        let args = (me.inner.name(), me.lambda1()).into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }

    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }

    /// The law's name (one of :data:`rrss.LAW_NAMES`).
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    /// lambda1 of the 345-corrected law (share of the distance in 3-4-5
    /// pieces, in [0, 1]); None for the other laws.
    #[getter]
    fn lambda1(&self) -> Option<f64> {
        match self.inner {
            Law::Corrected345 { lambda1 } => Some(lambda1),
            _ => None,
        }
    }

    /// True for the laws that insert a cruise at ``v_max`` when the
    /// velocity limit binds (345-corrected, constant-acceleration); the
    /// others are stretched in time instead.
    #[getter]
    fn has_cruise(&self) -> bool {
        self.inner.has_cruise()
    }

    /// The dimensionless coefficients Cv = v_peak T / L, Ca = a_peak T^2 / L
    /// and Cj = j_peak T^3 / L (None when the acceleration jumps), measured
    /// on the law's own profile.
    fn coefficients(&self) -> Res<PyCoefficients> {
        let c = self.inner.coefficients()?;
        Ok(PyCoefficients {
            cv: c.cv,
            ca: c.ca,
            cj: c.cj,
        })
    }

    /// Plans a move of ``distance`` (m or rad, >= 0) with exactly one of
    /// ``a_max`` (peak acceleration, m/s^2 or rad/s^2, > 0: the shortest
    /// move) or ``duration`` (s, >= 0), and an optional peak-velocity limit
    /// ``v_max`` (m/s or rad/s, > 0). A move longer than
    /// :data:`rrss.MAX_DURATION` is a PlanError naming ``a_max`` (or
    /// ``v_max``, or ``duration``).
    #[pyo3(signature = (distance, *, a_max=None, duration=None, v_max=None))]
    fn plan(
        &self,
        distance: Num,
        a_max: Option<Num>,
        duration: Option<Num>,
        v_max: Option<Num>,
    ) -> Res<PyProfile> {
        let how = match (opt(a_max), opt(duration)) {
            (Some(a), None) => By::Acceleration(a),
            (None, Some(t)) => By::Duration(t),
            (Some(_), Some(_)) => return Err(Fail::arg("give a_max or duration, not both")),
            (None, None) => return Err(Fail::arg("give a_max or duration (neither was given)")),
        };
        PyProfile::plan(self.inner, distance.0, how, opt(v_max))
    }

    fn __repr__(&self) -> String {
        match self.inner {
            Law::Corrected345 { lambda1 } => {
                format!("Law({:?}, lambda1={lambda1:?})", self.inner.name())
            }
            _ => format!("Law({:?})", self.inner.name()),
        }
    }
}

/// Dimensionless coefficients of a law (see :meth:`Law.coefficients`).
#[pyclass(frozen, eq, name = "Coefficients", module = "rrss")]
#[derive(Clone, PartialEq)]
pub struct PyCoefficients {
    /// Cv = v_peak T / L.
    #[pyo3(get)]
    cv: f64,
    /// Ca = a_peak T^2 / L.
    #[pyo3(get)]
    ca: f64,
    /// Cj = j_peak T^3 / L, or None when the acceleration jumps.
    #[pyo3(get)]
    cj: Option<f64>,
}

#[pymethods]
impl PyCoefficients {
    /// Pickling: the three values.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let c = slf.get();
        let state = PyTuple::new(slf.py(), [(c.cv, c.ca, c.cj).into_pyobject(slf.py())?])?;
        Ok((slf.get_type().getattr("_from_state")?, state))
    }

    /// The coefficients of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(_cls: &Bound<'_, PyType>, state: (f64, f64, Option<f64>)) -> Self {
        let (cv, ca, cj) = state;
        PyCoefficients { cv, ca, cj }
    }

    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }

    fn __repr__(&self) -> String {
        let cj = self.cj.map_or("None".to_string(), |c| format!("{c:?}"));
        format!("Coefficients(cv={:?}, ca={:?}, cj={cj})", self.cv, self.ca)
    }
}

/// How a profile was planned: by its peak acceleration or its duration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum By {
    Acceleration(f64),
    Duration(f64),
}

/// A planned point-to-point move of one law over one distance (made by
/// :meth:`Law.plan`). Equal to another profile of the same motion;
/// pickled as the arguments it was planned from.
#[pyclass(frozen, name = "Profile", module = "rrss")]
pub struct PyProfile {
    pub inner: Profile<f64>,
    /// What it was planned from (for pickling).
    how: By,
    v_max: Option<f64>,
}

impl PyProfile {
    /// The profile of `law` over `distance`, planned `how`, refused when
    /// longer than [`MAX_DURATION`].
    fn plan(law: Law<f64>, distance: f64, how: By, v_max: Option<f64>) -> Res<Self> {
        let inner = match how {
            By::Acceleration(a) => Profile::from_acceleration(law, distance, a, v_max)?,
            By::Duration(t) => {
                if t > MAX_DURATION {
                    return Err(Fail::arg(format!(
                        "duration must not exceed rrss.MAX_DURATION = {} s (got {} s)",
                        g(MAX_DURATION),
                        g(t)
                    )));
                }
                Profile::from_duration(law, distance, t, v_max)?
            }
        };
        if let (By::Acceleration(a), false) = (how, inner.duration() <= MAX_DURATION) {
            // Blame v_max when the move is short enough without it.
            let free = Profile::from_acceleration(law, distance, a, None);
            let arg = match v_max {
                Some(v) if free.is_ok_and(|f| f.duration() <= MAX_DURATION) => {
                    format!("v_max = {}", g(v))
                }
                _ => format!("a_max = {}", g(a)),
            };
            check_duration(inner.duration(), &arg, "the move")?;
        }
        Ok(PyProfile { inner, how, v_max })
    }
}

#[pymethods]
impl PyProfile {
    /// Pickling: the law, distance, a_max or duration, and v_max it was
    /// planned from (planned again by `_from_state`: the same profile).
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let p = slf.get();
        let (a_max, duration) = match p.how {
            By::Acceleration(a) => (Some(a), None),
            By::Duration(t) => (None, Some(t)),
        };
        let law = PyLaw {
            inner: p.inner.law(),
        };
        let state = (law, p.inner.distance(), a_max, duration, p.v_max).into_pyobject(slf.py())?;
        let args = PyTuple::new(slf.py(), [state])?;
        Ok((slf.get_type().getattr("_from_state")?, args))
    }

    /// The profile of a pickled state (see `__reduce__`).
    #[classmethod]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        state: (PyLaw, f64, Option<f64>, Option<f64>, Option<f64>),
    ) -> Res<Self> {
        let (law, distance, a_max, duration, v_max) = state;
        let how = match (a_max, duration) {
            (Some(a), None) => By::Acceleration(a),
            (None, Some(t)) => By::Duration(t),
            _ => return Err(Fail::arg("state: a pickled Profile has a_max or duration")),
        };
        Self::plan(law.inner, distance, how, v_max)
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __copy__(slf: Bound<'_, Self>) -> Bound<'_, Self> {
        slf
    }

    fn __deepcopy__<'py>(slf: Bound<'py, Self>, _memo: &Bound<'py, PyAny>) -> Bound<'py, Self> {
        slf
    }

    /// The law of the move.
    #[getter]
    fn law(&self) -> PyLaw {
        PyLaw {
            inner: self.inner.law(),
        }
    }

    /// Distance of the move (m or rad).
    #[getter]
    fn distance(&self) -> f64 {
        self.inner.distance()
    }

    /// Duration of the move (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Position, velocity, acceleration and jerk ``(s, v, a, j)`` (m, m/s,
    /// m/s^2, m/s^3, or rad and its derivatives) at times ``t`` (s, a
    /// number or an array of any shape; floats out for a number, arrays of
    /// the shape of ``t`` otherwise). Before 0 the move rests at 0, from
    /// ``duration`` on at ``distance``.
    fn evaluate<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> Res<Four<'py>> {
        let t = floats(t, "t")?;
        if let Some(i) = t.data.iter().position(|x| !x.is_finite()) {
            return Err(Fail::arg(format!(
                "t must be finite (got {} at index {i})",
                t.data[i]
            )));
        }
        let p = self.inner;
        let n = t.data.len();
        let cols = py.detach(|| -> Res<[Vec<f64>; 4]> {
            let mut c = [
                zeros(n, "s")?,
                zeros(n, "v")?,
                zeros(n, "a")?,
                zeros(n, "j")?,
            ];
            Signals::new().chunks(n, |range| {
                for i in range {
                    let m = p.state(t.data[i]);
                    c[0][i] = m.s;
                    c[1][i] = m.v;
                    c[2][i] = m.a;
                    c[3][i] = m.j;
                }
                Ok(())
            })?;
            Ok(c)
        })?;
        let [s, v, a, j] = cols;
        Ok((
            scalar_or_array(py, s, &t.shape)?,
            scalar_or_array(py, v, &t.shape)?,
            scalar_or_array(py, a, &t.shape)?,
            scalar_or_array(py, j, &t.shape)?,
        ))
    }

    /// Peak magnitudes ``(v, a, j)`` over the move (m/s, m/s^2, m/s^3);
    /// ``j`` is None when the acceleration jumps.
    fn peaks(&self) -> (f64, f64, Option<f64>) {
        let p = self.inner.peaks();
        (p.v, p.a, p.j)
    }

    fn __repr__(&self) -> String {
        format!(
            "Profile(law={:?}, distance={:?}, duration={:?})",
            self.law().__repr__(),
            self.inner.distance(),
            self.inner.duration()
        )
    }
}
