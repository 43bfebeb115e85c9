//! numpy arrays in and out.

use crate::error::{Fail, Res};
use nalgebra::Vector4;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::prelude::*;
use numpy::{AllowTypeChange, PyArrayDescr, PyArrayDescrMethods, PyArrayLike};
use pyo3::prelude::*;

/// Most samples one call may produce (per column), so that a tiny period
/// cannot exhaust memory (an allocation failure would abort the process).
pub const MAX_SAMPLES: usize = 10_000_000;

/// A float64 copy of an array-like argument, in C order, with its shape.
pub struct Floats {
    pub data: Vec<f64>,
    pub shape: Vec<usize>,
}

/// The float64 view of any array-like (number, sequence, ndarray of any
/// real dtype), naming the Python argument `name` on failure.
fn array_like<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> Res<PyArrayLike<'py, f64, IxDyn, AllowTypeChange>> {
    // numpy would drop the imaginary part of a complex array (with a
    // ComplexWarning); refuse it instead.
    if is_complex(obj) {
        return Err(Fail::arg(format!(
            "{name} must be real numbers (got a complex array)"
        )));
    }
    obj.extract().map_err(|e: PyErr| {
        Fail::arg(format!(
            "{name} must be a number or an array of real numbers ({e})"
        ))
    })
}

/// An empty vector with room for `n` values, or a MemoryError naming `what`.
pub fn with_capacity<T>(n: usize, what: &str) -> Res<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| Fail::Memory(format!("cannot allocate {n} values for {what}")))?;
    Ok(v)
}

/// Converts any array-like to a float64 copy in C order.
pub fn floats(obj: &Bound<'_, PyAny>, name: &str) -> Res<Floats> {
    let arr = array_like(obj, name)?;
    let view = arr.as_array();
    let mut data = with_capacity(view.len(), name)?;
    data.extend(view.iter().copied());
    Ok(Floats {
        shape: view.shape().to_vec(),
        data,
    })
}

/// True for a numpy array or scalar of a complex dtype.
fn is_complex(obj: &Bound<'_, PyAny>) -> bool {
    obj.getattr(pyo3::intern!(obj.py(), "dtype"))
        .ok()
        .and_then(|d| d.cast_into::<PyArrayDescr>().ok())
        .is_some_and(|d| d.kind() == b'c')
}

/// Rows of 4 values: a `(4,)` vector or an `(N, 4)` array.
pub struct Rows {
    pub rows: Vec<Vector4<f64>>,
    /// True for a `(4,)` input: the output drops the row axis.
    pub single: bool,
}

impl Rows {
    /// Shape of an output with `tail` values per row.
    pub fn shape(&self, tail: &[usize]) -> Vec<usize> {
        let mut s = if self.single {
            vec![]
        } else {
            vec![self.rows.len()]
        };
        s.extend_from_slice(tail);
        s
    }
}

/// Reads a `(4,)` or `(N, 4)` argument.
pub fn rows4(obj: &Bound<'_, PyAny>, name: &str) -> Res<Rows> {
    let arr = array_like(obj, name)?;
    let view = arr.as_array();
    let single = match view.shape() {
        [4] => true,
        [_, 4] => false,
        other => {
            return Err(Fail::arg(format!(
                "{name} must have shape (4,) or (N, 4), got shape {}",
                shape_str(other)
            )))
        }
    };
    let mut rows = with_capacity(view.len() / 4, name)?;
    let mut values = view.iter().copied();
    while let (Some(a), Some(b), Some(c), Some(d)) =
        (values.next(), values.next(), values.next(), values.next())
    {
        rows.push(Vector4::new(a, b, c, d));
    }
    Ok(Rows { rows, single })
}

/// Reads an optional `(4,)` or `(N, 4)` argument that must match `like`
/// (a `(4,)` value is used for every row).
pub fn rows4_like(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    like: &Rows,
) -> Res<Vec<Vector4<f64>>> {
    let n = like.rows.len();
    let fill = |row: Vector4<f64>| -> Res<Vec<Vector4<f64>>> {
        let mut v = with_capacity(n, name)?;
        v.resize(n, row);
        Ok(v)
    };
    let Some(obj) = obj else {
        return fill(Vector4::zeros());
    };
    let r = rows4(obj, name)?;
    if r.single {
        fill(r.rows[0])
    } else if r.rows.len() == n && !like.single {
        Ok(r.rows)
    } else {
        Err(Fail::arg(format!(
            "{name} must have shape (4,) or the shape of the first argument ({} rows), got {} rows",
            if like.single { 1 } else { n },
            r.rows.len()
        )))
    }
}

/// `(3,)` style text of a shape.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [] => "()".into(),
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A zero-filled buffer of `n` floats, or a MemoryError naming `what`.
pub fn zeros(n: usize, what: &str) -> Res<Vec<f64>> {
    let mut v = with_capacity(n, what)?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Hands a buffer to numpy without copying it.
pub fn array<'py>(py: Python<'py>, data: Vec<f64>, shape: &[usize]) -> Res<Bound<'py, PyAny>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| Fail::arg(format!("internal shape error {}: {e}", shape_str(shape))))?;
    Ok(a.into_pyarray(py).into_any())
}

/// Checks a sampling period `dt` (s) and returns the sample count for a
/// duration `t_end`: samples at 0, dt, 2 dt, .. while `k dt <= t_end`
/// (up to a rounding margin of 1e-9 dt).
pub fn sample_count(dt: f64, t_end: f64, name: &str) -> Res<usize> {
    if !dt.is_finite() {
        return Err(Fail::arg(format!(
            "{name} must be finite (got NaN or infinity)"
        )));
    }
    if dt <= 0.0 {
        return Err(Fail::arg(format!("{name} must be greater than zero")));
    }
    let steps = (t_end / dt + 1e-9).floor();
    // NaN (never expected: t_end is a finite duration) counts as too many.
    if steps.is_nan() || steps >= MAX_SAMPLES as f64 {
        return Err(Fail::arg(format!(
            "{name} is too small: {steps:.3e} samples over {t_end} s exceed the limit of {MAX_SAMPLES}"
        )));
    }
    Ok(steps as usize + 1)
}

/// A Python float for shape `()`, an array otherwise.
pub fn scalar_or_array<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    shape: &[usize],
) -> Res<Bound<'py, PyAny>> {
    if shape.is_empty() {
        let v = data.first().copied().unwrap_or(f64::NAN);
        Ok(pyo3::types::PyFloat::new(py, v).into_any())
    } else {
        array(py, data, shape)
    }
}
