//! numpy arrays and numbers in and out, with the type checks of every
//! argument: a wrong Python type is a `TypeError`, a bad value a
//! `PlanError` ([`crate::error`]).

use crate::error::{Fail, Res};
use nalgebra::Vector4;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::prelude::*;
use numpy::{AllowTypeChange, PyArrayDescr, PyArrayDescrMethods, PyArrayLike, PyUntypedArray};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyFloat, PyString};
use pyo3::Borrowed;

/// Most samples one call may produce (per column), so that a tiny period
/// cannot exhaust memory (an allocation failure would abort the process).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Longest plan (s) the module makes or samples: a move, a gate, a cycle
/// or a sequence that would take longer is refused (`rrss.MAX_DURATION`).
/// A million seconds (11.6 days) is far beyond any pick-and-place move;
/// beyond it the limits given are surely a mistake (`a_max=1e-300` plans
/// a move of 1e150 s).
pub const MAX_DURATION: f64 = 1e6;

/// A float64 copy of an array-like argument, in C order, with its shape.
pub struct Floats {
    pub data: Vec<f64>,
    pub shape: Vec<usize>,
}

/// What a value that should be real numbers is instead, for a TypeError
/// (None when it is real numbers: an int, float or a numpy array or
/// scalar of an integer or float dtype).
fn not_real(dtype: &Bound<'_, PyArrayDescr>) -> Option<String> {
    match dtype.kind() {
        b'i' | b'u' | b'f' => None,
        b'b' => Some("booleans".into()),
        b'c' => Some("complex numbers".into()),
        _ => Some(format!("values of dtype {}", dtype_str(dtype))),
    }
}

fn dtype_str(dtype: &Bound<'_, PyArrayDescr>) -> String {
    dtype
        .str()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// The Python type name of `obj`, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// The float64 view of any array-like (number, sequence, ndarray of an
/// integer or float dtype), naming the Python argument `name` on failure:
/// a TypeError for None, text, booleans, complex or object values
/// (numpy would turn the text "0.1" into 0.1 and drop an imaginary part),
/// a PlanError for a ragged sequence.
fn array_like<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    what: &str,
) -> Res<PyArrayLike<'py, f64, IxDyn, AllowTypeChange>> {
    let expected = format!("{name} must be {what}");
    if obj.is_none()
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyBool>()
    {
        return Err(Fail::type_of(format!("{expected}, not {}", type_name(obj))));
    }
    let array = if obj.is_instance_of::<PyUntypedArray>() {
        obj.clone()
    } else {
        let asarray = obj.py().import("numpy")?.getattr("asarray")?;
        asarray
            .call1((obj,))
            .map_err(|e| Fail::arg(format!("{expected} ({e})")))?
    };
    let dtype = array.cast::<PyUntypedArray>().map(|a| a.dtype());
    match dtype {
        Ok(dtype) => {
            if let Some(what) = not_real(&dtype) {
                let of = if obj.is_instance_of::<PyUntypedArray>() {
                    "an array of".to_string()
                } else {
                    format!("a {} of", type_name(obj))
                };
                return Err(Fail::type_of(format!("{expected}, not {of} {what}")));
            }
        }
        Err(_) => return Err(Fail::type_of(format!("{expected}, not {}", type_name(obj)))),
    }
    array
        .extract()
        .map_err(|e: PyErr| Fail::arg(format!("{expected} ({e})")))
}

/// A real number argument: an int, a float or a numpy integer or float
/// scalar. Booleans (`True` would be 1.0), text and other types are a
/// TypeError (pyo3 adds a note naming the argument).
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl<'a, 'py> FromPyObject<'a, 'py> for Num {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_exact_instance_of::<PyFloat>() {
            return Ok(Num(obj.extract::<f64>()?));
        }
        if let Some(what) = not_a_number(&obj) {
            return Err(Fail::type_of(format!("expected a real number, not {what}")).into());
        }
        Ok(Num(obj.extract::<f64>()?))
    }
}

/// An integer argument; booleans are a TypeError.
#[derive(Clone, Copy, Debug)]
pub struct Whole(pub i64);

impl<'a, 'py> FromPyObject<'a, 'py> for Whole {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Some(what) = not_a_number(&obj) {
            return Err(Fail::type_of(format!("expected an integer, not {what}")).into());
        }
        Ok(Whole(obj.extract::<i64>()?))
    }
}

/// What `obj` is when it is a boolean or text rather than a number.
fn not_a_number(obj: &Bound<'_, PyAny>) -> Option<String> {
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyString>() || obj.is_none() {
        return Some(type_name(obj));
    }
    // numpy scalars and 0-d arrays: their dtype.
    let dtype = obj.getattr(pyo3::intern!(obj.py(), "dtype")).ok()?;
    let dtype = dtype.cast_into::<PyArrayDescr>().ok()?;
    not_real(&dtype).map(|what| format!("{} ({what})", type_name(obj)))
}

/// `Option<Num>` as `Option<f64>`.
pub fn opt(v: Option<Num>) -> Option<f64> {
    v.map(|n| n.0)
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
    floats_of(obj, name, "a number or an array of real numbers")
}

/// [`floats`], with `what` the argument must be in messages ("a pose
/// (x, y, z, theta)").
pub fn floats_of(obj: &Bound<'_, PyAny>, name: &str, what: &str) -> Res<Floats> {
    let arr = array_like(obj, name, what)?;
    let view = arr.as_array();
    let mut data = with_capacity(view.len(), name)?;
    data.extend(view.iter().copied());
    Ok(Floats {
        shape: view.shape().to_vec(),
        data,
    })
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
    let arr = array_like(
        obj,
        name,
        "an array of real numbers of shape (4,) or (N, 4)",
    )?;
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

/// An optional `(4,)` or `(N, 4)` argument matched to the rows of
/// another: one row for all (a `(4,)` value, or the default) or one per
/// row.
pub enum Each {
    /// The same row for every row.
    One(Vector4<f64>),
    /// One row per row.
    Rows(Vec<Vector4<f64>>),
}

impl Each {
    /// The value for row `i`.
    #[inline]
    pub fn at(&self, i: usize) -> &Vector4<f64> {
        match self {
            Each::One(v) => v,
            Each::Rows(rows) => &rows[i],
        }
    }
}

/// Reads an optional `(4,)` or `(N, 4)` argument that must match `like`
/// (a `(4,)` value is used for every row; None is zero), without
/// repeating a single row.
pub fn rows4_each(obj: Option<&Bound<'_, PyAny>>, name: &str, like: &Rows) -> Res<Each> {
    let n = like.rows.len();
    let Some(obj) = obj else {
        return Ok(Each::One(Vector4::zeros()));
    };
    let r = rows4(obj, name)?;
    if r.single {
        Ok(Each::One(r.rows[0]))
    } else if r.rows.len() == n && !like.single {
        Ok(Each::Rows(r.rows))
    } else {
        Err(Fail::arg(format!(
            "{name} must have shape (4,) or the shape of the first argument ({} rows), got {} rows",
            if like.single { 1 } else { n },
            r.rows.len()
        )))
    }
}

/// Reads an optional `(4,)` or `(N, 4)` argument that must match `like`
/// (a `(4,)` value is used for every row).
pub fn rows4_like(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    like: &Rows,
) -> Res<Vec<Vector4<f64>>> {
    match rows4_each(obj, name, like)? {
        Each::Rows(rows) => Ok(rows),
        Each::One(row) => {
            let mut v = with_capacity(like.rows.len(), name)?;
            v.resize(like.rows.len(), row);
            Ok(v)
        }
    }
}

/// Rows `r` of a column of `width` floats per row, zeroed as the column
/// grows to them (chunks come in order): the output of a batch reserved
/// (with [`with_capacity`]) and touched chunk by chunk, so that the page
/// faults of a large output come between the checks for Ctrl-C too.
pub fn part<'a>(
    column: &'a mut Vec<f64>,
    width: usize,
    r: &std::ops::Range<usize>,
) -> &'a mut [f64] {
    column.resize(width * r.end, 0.0);
    &mut column[width * r.start..]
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
            "{name} is too small: {steps:.3e} samples over {} s exceed the limit of {MAX_SAMPLES}",
            crate::error::g(t_end)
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

/// Refuses a plan of `duration` (s) longer than [`MAX_DURATION`]: a
/// PlanError that names `arg`, the argument that made it so long, and
/// says what (`what`, e.g. "the move") would take how long.
pub fn check_duration(duration: f64, arg: &str, what: &str) -> Res<()> {
    if duration <= MAX_DURATION {
        return Ok(());
    }
    Err(Fail::arg(format!(
        "{arg}: {what} would take {} s, longer than the longest plan, rrss.MAX_DURATION = {} s",
        crate::error::g(duration),
        crate::error::g(MAX_DURATION)
    )))
}
