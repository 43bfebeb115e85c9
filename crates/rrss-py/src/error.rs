//! The one place where failures become Python exceptions.
//!
//! Every failure of the module is a [`Fail`]: a message that names the bad
//! argument. Errors of `rrss-core` keep their `Display` text (which names
//! the parameter or the chain); argument errors detected here name the
//! Python argument. A bad value becomes `rrss.PlanError`, a `ValueError`
//! subclass; an argument of the wrong Python type a `TypeError`; an output
//! that cannot be allocated a `MemoryError`; an exception raised by Python
//! itself while the binding waits (`KeyboardInterrupt` from the signal
//! handler, [`crate::signals`]) passes through unchanged. Nowhere else is
//! an exception type chosen.

use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    rrss,
    PlanError,
    PyValueError,
    "A plan, pose or argument was rejected. The message names the bad argument or parameter\n(for a chain of the robot: its number, 1 to 4)."
);

/// A failure on its way to Python.
#[derive(Debug)]
pub enum Fail {
    /// Becomes `rrss.PlanError(message)`.
    Plan(String),
    /// An argument of the wrong Python type: `TypeError(message)`.
    Type(String),
    /// An output buffer could not be allocated: `MemoryError(message)`.
    Memory(String),
    /// An exception Python raised (a signal handler's `KeyboardInterrupt`).
    Python(PyErr),
}

impl Fail {
    /// An argument error detected by the binding, naming the Python argument.
    pub fn arg(message: impl Into<String>) -> Self {
        Fail::Plan(message.into())
    }

    /// An argument of the wrong Python type, naming the argument.
    pub fn type_of(message: impl Into<String>) -> Self {
        Fail::Type(message.into())
    }

    /// A core error on row `row` of a batch argument `name`.
    pub fn at_row(error: rrss_core::Error, name: &str, row: usize) -> Self {
        Fail::Plan(format!("{} (at {name}[{row}])", describe(&error)))
    }

    /// A core error in the context of argument `name` (e.g. a leg of a gate move).
    pub fn within(error: rrss_core::Error, context: &str) -> Self {
        Fail::Plan(format!("{context}: {}", describe(&error)))
    }

    /// The same failure with `more` appended to its message (a clause
    /// saying where or why).
    pub fn and(self, more: &str) -> Self {
        match self {
            Fail::Plan(m) => Fail::Plan(format!("{m}; {more}")),
            other => other,
        }
    }
}

/// The core's sentence about `error`; for a parameter of a leg of a gate
/// move (`descent.a_max`), also the Python argument it came from: the
/// gate functions take `law`, `a_max` and `v_max` as one value or a
/// sequence (lift, traverse, descent), so `a_max[2]`.
fn describe(error: &rrss_core::Error) -> String {
    match error.param() {
        Some(rrss_core::Param {
            leg: Some(leg),
            name,
        }) => {
            // lambda1 is a parameter of the leg's law.
            let arg = if name == "lambda1" { "law" } else { name };
            format!("{error} ({arg}[{}], the {leg} leg)", leg.index())
        }
        _ => error.to_string(),
    }
}

/// A number for messages, short: six significant digits (like C's `%g`),
/// so that 1.2e150 is not printed with 150 digits.
pub fn g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{}", x + 0.0);
    }
    let exponent = x.abs().log10().floor() as i32;
    let trim = |s: String| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (-5..6).contains(&exponent) {
        let decimals = (5 - exponent).max(0) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.5e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim(mantissa.to_string()))
    }
}

/// A pose `(x, y, z, theta)` for messages.
pub fn pose_str(p: &nalgebra::Vector4<f64>) -> String {
    format!("({}, {}, {}, {})", g(p.x), g(p.y), g(p.z), g(p.w))
}

impl From<rrss_core::Error> for Fail {
    fn from(error: rrss_core::Error) -> Self {
        Fail::Plan(describe(&error))
    }
}

impl From<Fail> for PyErr {
    fn from(fail: Fail) -> PyErr {
        match fail {
            Fail::Plan(message) => PlanError::new_err(message),
            Fail::Type(message) => PyTypeError::new_err(message),
            Fail::Memory(message) => PyMemoryError::new_err(message),
            Fail::Python(err) => err,
        }
    }
}

impl From<PyErr> for Fail {
    fn from(err: PyErr) -> Self {
        Fail::Python(err)
    }
}

/// Result of the binding's functions.
pub type Res<T> = Result<T, Fail>;
