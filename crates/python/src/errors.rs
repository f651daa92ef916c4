//! The two Python exceptions of the package: `ValueError` for bad input (exit status 2 of
//! the command line) and `ConvergenceError`, a `RuntimeError`, for numerical failures
//! (exit status 1), each with the message the command line prints after `error: `.

use microkin_app::inputs::Rejection;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

pyo3::create_exception!(
    microkin,
    ConvergenceError,
    PyRuntimeError,
    "A numerical failure: the input was valid but a solver did not converge, an equilibrium \
     was unstable or singular, a target was unreachable. The message says what failed and \
     what to try (the command line exits with status 1)."
);

/// A bad-input error.
pub(crate) fn bad_input(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A numerical failure.
pub(crate) fn numerical(message: impl Into<String>) -> PyErr {
    ConvergenceError::new_err(message.into())
}

/// The Python error of a command-line rejection: status 2 bad input, else numerical.
pub(crate) fn rejected(rejection: Rejection) -> PyErr {
    if rejection.status == 2 {
        bad_input(rejection.message)
    } else {
        numerical(rejection.message)
    }
}

/// The Python error of a library error that knows whether it is bad input.
pub(crate) fn classified(is_bad_input: bool, message: String) -> PyErr {
    if is_bad_input {
        bad_input(message)
    } else {
        numerical(message)
    }
}
