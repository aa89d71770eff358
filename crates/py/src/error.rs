//! Errors: every failure of the core becomes a Python exception carrying the core's own
//! message, prefixed with the input and the sample it concerns. Nothing panics across the
//! boundary.
//!
//! Python hierarchy (all importable from `poise`):
//!
//! ```text
//! ValueError
//! └── PoiseError            anything poise refuses
//!     ├── InputError        an input array: shape, NaN/∞, a core error at sample i
//!     │   └── MissingMarkerError   a required marker role is absent from the recording
//!     ├── SettingsError     a settings dict: unknown key, wrong type, validate() failure
//!     └── FileError         a file that cannot be read, parsed or written
//! ```

use std::fmt::Display;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    poise,
    PoiseError,
    PyValueError,
    "Base class of every error raised by poise."
);
create_exception!(
    poise,
    InputError,
    PoiseError,
    "An input array is unusable: wrong shape, not finite, or refused by the core at a given sample."
);
create_exception!(
    poise,
    MissingMarkerError,
    InputError,
    "A marker role the engine requires is not in the recording."
);
create_exception!(
    poise,
    SettingsError,
    PoiseError,
    "A settings mapping is unusable: unknown key, wrong type, or a value validate() rejects."
);
create_exception!(
    poise,
    FileError,
    PoiseError,
    "A file cannot be read, parsed or written."
);

/// The crate's error: which exception, and its full message.
#[derive(Debug)]
pub(crate) enum Error {
    /// → `InputError`.
    Input(String),
    /// → `MissingMarkerError`.
    MissingMarker(String),
    /// → `SettingsError`.
    Settings(String),
    /// → `FileError`.
    File(String),
    /// A Python error raised while talking to Python (passed through).
    Python(PyErr),
}

impl Error {
    /// An input error about argument `what`.
    pub(crate) fn input(what: &str, msg: impl Display) -> Self {
        Self::Input(format!("{what}: {msg}"))
    }

    /// A core error at sample `index` of the arrays.
    pub(crate) fn at(index: usize, msg: impl Display) -> Self {
        Self::Input(format!("sample {index}: {msg}"))
    }

    /// A settings error for the settings argument `what`.
    pub(crate) fn settings(what: &str, msg: impl Display) -> Self {
        Self::Settings(format!("{what}: {msg}"))
    }

    /// A file error about `path`.
    pub(crate) fn file(path: &str, msg: impl Display) -> Self {
        Self::File(format!("{path}: {msg}"))
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Self::Python(e)
    }
}

impl From<Error> for PyErr {
    fn from(e: Error) -> Self {
        match e {
            Error::Input(m) => InputError::new_err(m),
            Error::MissingMarker(m) => MissingMarkerError::new_err(m),
            Error::Settings(m) => SettingsError::new_err(m),
            Error::File(m) => FileError::new_err(m),
            Error::Python(e) => e,
        }
    }
}

/// Settings errors of the core crates (a field name and a reason).
macro_rules! from_settings_error {
    ($($ty:ty),* $(,)?) => {$(
        impl From<$ty> for Error {
            fn from(e: $ty) -> Self {
                Self::Settings(e.to_string())
            }
        }
    )*};
}
#[allow(unused_imports)]
pub(crate) use from_settings_error;

from_settings_error!(poise_saddle::SettingsError);

/// Result of the bindings.
pub(crate) type Result<T, E = Error> = std::result::Result<T, E>;

/// Registers the exception classes on the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PoiseError", py.get_type::<PoiseError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("MissingMarkerError", py.get_type::<MissingMarkerError>())?;
    m.add("SettingsError", py.get_type::<SettingsError>())?;
    m.add("FileError", py.get_type::<FileError>())?;
    Ok(())
}
