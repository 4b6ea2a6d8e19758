//! `fit`, `validate` and `identify`: coefficients from data and models
//! against flight records.

use pyo3::prelude::*;

/// Adds this module's functions to `_core`.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
