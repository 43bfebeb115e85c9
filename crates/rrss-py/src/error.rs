//! The one place where failures become Python exceptions.
//!
//! Every failure of the module is a [`Fail`]: a message that names the bad
//! argument. Errors of `rrss-core` keep their `Display` text (which names
//! the parameter or the chain); argument errors detected here name the
//! Python argument. `Fail` converts into `rrss.PlanError`, a `ValueError`
//! subclass, and nowhere else is an exception type chosen (except
//! `MemoryError` when an output array cannot be allocated).

use pyo3::exceptions::{PyMemoryError, PyValueError};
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
    /// An output buffer could not be allocated: `MemoryError(message)`.
    Memory(String),
}

impl Fail {
    /// An argument error detected by the binding, naming the Python argument.
    pub fn arg(message: impl Into<String>) -> Self {
        Fail::Plan(message.into())
    }

    /// A core error on row `row` of a batch argument `name`.
    pub fn at_row(error: rrss_core::Error, name: &str, row: usize) -> Self {
        Fail::Plan(format!("{} (at {name}[{row}])", describe(&error)))
    }

    /// A core error in the context of argument `name` (e.g. a leg of a gate move).
    pub fn within(error: rrss_core::Error, context: &str) -> Self {
        Fail::Plan(format!("{context}: {}", describe(&error)))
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

impl From<rrss_core::Error> for Fail {
    fn from(error: rrss_core::Error) -> Self {
        Fail::Plan(describe(&error))
    }
}

impl From<Fail> for PyErr {
    fn from(fail: Fail) -> PyErr {
        match fail {
            Fail::Plan(message) => PlanError::new_err(message),
            Fail::Memory(message) => PyMemoryError::new_err(message),
        }
    }
}

/// Result of the binding's functions.
pub type Res<T> = Result<T, Fail>;
