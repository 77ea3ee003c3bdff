//! ftma's errors as the Python exceptions a user expects.

use pyo3::exceptions::{PyFileNotFoundError, PyKeyError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// An ftma error as the Python exception a user expects: an unknown property is a
/// `KeyError`, a missing aircraft or file `FileNotFoundError`, bad values or files `ValueError`, a
/// trim that does not converge `RuntimeError`.
pub fn py_err(e: ftma::Error) -> PyErr {
    match e {
        ftma::Error::UnknownProperty(p) => PyKeyError::new_err(format!("unknown property: {p}")),
        ftma::Error::AircraftNotFound(a) => PyFileNotFoundError::new_err(format!("aircraft not found: {a}")),
        e @ ftma::Error::Trim(_) => PyRuntimeError::new_err(e.to_string()),
        e @ ftma::Error::Io { .. } if matches!(&e, ftma::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound) => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        e => PyValueError::new_err(e.to_string()),
    }
}
