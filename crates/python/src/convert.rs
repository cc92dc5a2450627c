//! Conversions between Python values and the JSON the Rust crates read and write.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// `json.dumps(default=...)` hook: numpy arrays and scalars become lists and numbers.
#[pyfunction]
#[pyo3(name = "_json_default")]
pub fn json_default<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if obj.hasattr("tolist")? {
        return obj.call_method0("tolist");
    }
    Err(PyTypeError::new_err(format!(
        "Object of type {} is not JSON serializable",
        obj.get_type().name()?
    )))
}

/// The JSON text of a Python value (dicts, lists, numbers, strings, numpy arrays). NaN and
/// infinities raise `ValueError` (JSON has no such numbers).
pub fn to_json(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    kwargs.set_item("default", wrap_pyfunction!(json_default, py)?)?;
    json.call_method("dumps", (obj,), Some(&kwargs))?.extract()
}

/// A Python value from JSON text (`json.loads`).
pub fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (PyString::new(py, text),))
}

/// `ValueError` with the message of a Rust error.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A file path given as `str` or `os.PathLike`; `None` for anything else.
pub fn as_path(obj: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(s.extract()?));
    }
    if obj.hasattr("__fspath__")? {
        let p = obj.call_method0("__fspath__")?;
        return Ok(Some(p.extract()?));
    }
    Ok(None)
}

/// `obj` as JSON text when it is a dict (or another mapping), else `TypeError` naming what
/// `what` accepts.
pub fn dict_json(py: Python<'_>, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<String> {
    let mapping = obj.is_instance_of::<PyDict>()
        || obj.is_instance(&py.import("collections.abc")?.getattr("Mapping")?)?;
    if !mapping {
        return Err(PyTypeError::new_err(format!(
            "{what}, got {}",
            obj.get_type().name()?
        )));
    }
    to_json(py, obj)
}
