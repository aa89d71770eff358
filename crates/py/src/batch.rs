//! Running a per-sample core function over N samples with the GIL released, and what to
//! do with a sample the core refuses: raise (default) or leave a NaN row and say why.

use std::fmt::Display;

use pyo3::prelude::*;

use crate::error::{Error, Result};

/// What a refused sample does (`errors=` argument).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OnError {
    /// Raise `InputError` naming the first refused sample and the core's message.
    Raise,
    /// Fill that sample's outputs with NaN; `valid` is false and `error` says why.
    Nan,
}

impl OnError {
    /// Parses the `errors=` argument.
    pub(crate) fn parse(s: &str) -> Result<Self> {
        match s {
            "raise" => Ok(Self::Raise),
            "nan" => Ok(Self::Nan),
            _ => Err(Error::input(
                "errors",
                format!("expected \"raise\" or \"nan\", got {s:?}"),
            )),
        }
    }
}

/// Per-sample results: `None` where the core refused the sample, with its message.
pub(crate) struct Batch<T> {
    /// One entry per sample.
    pub(crate) items: Vec<Option<T>>,
    /// The core's message per sample (empty string where valid).
    pub(crate) errors: Vec<String>,
}

impl<T> Batch<T> {
    /// Whether each sample was evaluated.
    pub(crate) fn valid(&self) -> Vec<bool> {
        self.items.iter().map(Option::is_some).collect()
    }

    /// Maps each evaluated sample to `K` numbers, NaN where refused.
    pub(crate) fn rows<const K: usize>(&self, f: impl Fn(&T) -> [f64; K]) -> Vec<[f64; K]> {
        self.items
            .iter()
            .map(|x| x.as_ref().map_or([f64::NAN; K], &f))
            .collect()
    }

    /// Maps each evaluated sample to a number, NaN where refused.
    pub(crate) fn col(&self, f: impl Fn(&T) -> f64) -> Vec<f64> {
        self.items
            .iter()
            .map(|x| x.as_ref().map_or(f64::NAN, &f))
            .collect()
    }

    /// Maps each evaluated sample to a bool, false where refused.
    pub(crate) fn flag(&self, f: impl Fn(&T) -> bool) -> Vec<bool> {
        self.items
            .iter()
            .map(|x| x.as_ref().is_some_and(&f))
            .collect()
    }
}

/// Runs `f` on samples `0..n` with the GIL released.
///
/// # Errors
/// With [`OnError::Raise`], the first refused sample as `InputError("sample i: ...")`.
pub(crate) fn run<T, E, F>(py: Python<'_>, n: usize, on_error: OnError, f: F) -> Result<Batch<T>>
where
    T: Send,
    E: Display,
    F: Fn(usize) -> std::result::Result<T, E> + Send + Sync,
{
    py.detach(|| {
        let mut items = Vec::with_capacity(n);
        let mut errors = Vec::with_capacity(n);
        for i in 0..n {
            match f(i) {
                Ok(x) => {
                    items.push(Some(x));
                    errors.push(String::new());
                }
                Err(e) => match on_error {
                    OnError::Raise => return Err(Error::at(i, e)),
                    OnError::Nan => {
                        items.push(None);
                        errors.push(e.to_string());
                    }
                },
            }
        }
        Ok(Batch { items, errors })
    })
}

/// Like [`run`], but hands each result to `push` as it comes (`None` where refused)
/// instead of holding every result: for results much larger than their columns.
/// Returns the sink, whether each sample was evaluated, and the core's messages.
///
/// # Errors
/// With [`OnError::Raise`], the first refused sample as `InputError("sample i: ...")`.
pub(crate) fn run_into<T, E, F, S>(
    py: Python<'_>,
    n: usize,
    on_error: OnError,
    f: F,
    mut sink: S,
    push: impl Fn(&mut S, Option<&T>) + Send + Sync,
) -> Result<(S, Vec<bool>, Vec<String>)>
where
    E: Display,
    F: Fn(usize) -> std::result::Result<T, E> + Send + Sync,
    S: Send,
{
    py.detach(move || {
        let mut valid = Vec::with_capacity(n);
        let mut errors = Vec::with_capacity(n);
        for i in 0..n {
            match f(i) {
                Ok(x) => {
                    push(&mut sink, Some(&x));
                    valid.push(true);
                    errors.push(String::new());
                }
                Err(e) => match on_error {
                    OnError::Raise => return Err(Error::at(i, e)),
                    OnError::Nan => {
                        push(&mut sink, None);
                        valid.push(false);
                        errors.push(e.to_string());
                    }
                },
            }
        }
        Ok((sink, valid, errors))
    })
}
