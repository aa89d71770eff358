//! poise-py: the Python module `poise` (native part `poise._poise`).
//!
//! ```text
//!  numpy arrays (N×2 / N×3, SI, TS frame)  ──shape check + copy──►  Vec<[f64; K]>
//!        └─► py.detach (GIL released): the core crate, sample by sample
//!              └─► columns ──► dict[str, ndarray]  (poise/__init__.py: DataFrame, names)
//!  core errors ──► InputError / SettingsError / FileError with the core's message
//! ```
//!
//! No model arithmetic lives here: every number comes from the core crates.
#![forbid(unsafe_code)]

mod arrays;
mod assess;
mod batch;
mod chunked;
mod error;
mod fpe;
mod ik;
mod io;
mod recording;
mod saddle;
mod saddle_columns;
mod settings;
mod verdicts;
mod zmp;

use pyo3::prelude::*;

/// The documented default settings of `which` as a dict.
#[pyfunction]
fn default_settings<'py>(py: Python<'py>, which: &str) -> PyResult<Bound<'py, PyAny>> {
    if let Some(d) = saddle::saddle_defaults(py, which)? {
        return Ok(d);
    }
    let d =
        match which {
            "assessor" => settings::to_dict(py, which, &poise::AssessorSettings::default())?,
            "front_end" => settings::to_dict(py, which, &poise::FrontEndSettings::default())?,
            "subject" => settings::to_dict(py, which, &poise::Subject::default())?,
        "ik" => settings::to_dict(py, which, &poise_ik::IkSettings::default())?,
        "step" => settings::to_dict(py, which, &poise_fpe::StepSettings::default())?,
            _ => return Err(error::Error::settings(
                "which",
                format!(
                    "no settings named {which:?}; known: saddle, gait, assessor, front_end, subject, ik, step"
                ),
            )
            .into()),
        };
    Ok(d)
}

/// Name lists of the code columns (`class`, `phase`, `side`).
#[pyfunction]
fn code_names(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    Ok(verdicts::names(py)?)
}

/// The native module; `python/poise/__init__.py` re-exports it.
#[pymodule]
fn _poise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    error::register(m)?;
    m.add_function(wrap_pyfunction!(default_settings, m)?)?;
    m.add_function(wrap_pyfunction!(code_names, m)?)?;
    saddle::register(m)?;
    assess::register(m)?;
    io::register(m)?;
    fpe::register(m)?;
    ik::register(m)?;
    zmp::register(m)?;
    Ok(())
}
