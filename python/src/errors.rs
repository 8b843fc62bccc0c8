//! The package's exceptions, defined in Python (`gspm/_errors.py`, so that `InvalidInput` is
//! both a `gspm.Error` and a `ValueError`), raised from here.

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An instance of `gspm._errors.<class>(message, **kwargs)` as the error to raise.
pub fn raise(
    py: Python<'_>,
    class: &str,
    message: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyErr {
    let made = py
        .import("gspm._errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call((message,), kwargs));
    match made {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

/// Bad input, with the command line's message (its exit code 2).
pub fn invalid(py: Python<'_>, message: impl std::fmt::Display) -> PyErr {
    raise(py, "InvalidInput", &message.to_string(), None)
}

/// A JSON text as Python objects (`json.loads`).
pub fn json_value<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}
