//! numpy in, numpy out: shape-checked copies of the caller's arrays (so Rust can work
//! with the GIL released), and tables of result columns turned into dicts of arrays.

use numpy::ndarray::{Array1, Array2};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{Error, Result};

/// Reads `obj` (anything `numpy.asarray` accepts) as float64 rows of `K` numbers, shape
/// `(N, K)`.
pub(crate) fn rows<const K: usize>(what: &str, obj: &Bound<'_, PyAny>) -> Result<Vec<[f64; K]>> {
    let arr = as_f64(what, obj)?;
    let shape = arr.shape().to_vec();
    let view = arr.as_array();
    let (n, k) = match shape.as_slice() {
        [n, k] => (*n, *k),
        _ => return Err(shape_error::<K>(what, &shape)),
    };
    if k != K {
        return Err(shape_error::<K>(what, &shape));
    }
    // C-contiguous (the usual case): whole rows straight from the buffer.
    if let Some(flat) = view.as_slice() {
        return Ok(flat
            .chunks_exact(K)
            .map(|c| core::array::from_fn(|j| c[j]))
            .collect());
    }
    let mut out = Vec::with_capacity(n);
    for r in view.rows() {
        let mut row = [0.0; K];
        for (dst, src) in row.iter_mut().zip(r.iter()) {
            *dst = *src;
        }
        out.push(row);
    }
    Ok(out)
}

/// Numbers read in place: the caller's float64 buffer when it is C-contiguous (no copy;
/// the readonly borrow keeps Rust from writing it while the GIL is released), else a
/// converted copy.
pub(crate) enum Flat<'py> {
    /// The caller's own buffer.
    Borrowed(PyArrayLikeDyn<'py, f64, AllowTypeChange>),
    /// A copy (strided or converted input, or a scalar repeated).
    Owned(Vec<f64>),
}

impl Flat<'_> {
    /// The numbers, row-major.
    pub(crate) fn slice(&self) -> &[f64] {
        match self {
            Self::Borrowed(a) => a.as_slice().unwrap_or(&[]),
            Self::Owned(v) => v,
        }
    }
}

fn flat_of(arr: PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Flat<'_> {
    if arr.as_slice().is_ok() {
        Flat::Borrowed(arr)
    } else {
        Flat::Owned(flat(&arr))
    }
}

/// Like [`rows`], without the copy: `(N, K)` float64 in place, with N.
pub(crate) fn rows_in<'py, const K: usize>(
    what: &str,
    obj: &Bound<'py, PyAny>,
) -> Result<(usize, Flat<'py>)> {
    let arr = as_f64(what, obj)?;
    match *arr.shape() {
        [n, k] if k == K => Ok((n, flat_of(arr))),
        _ => Err(shape_error::<K>(what, arr.shape())),
    }
}

/// Like [`column`], without the copy: `(n,)` float64 in place, or a scalar repeated.
pub(crate) fn column_in<'py>(what: &str, obj: &Bound<'py, PyAny>, n: usize) -> Result<Flat<'py>> {
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(Flat::Owned(vec![x; n]));
    }
    let arr = as_f64(what, obj)?;
    match *arr.shape() {
        [m] if m == n => Ok(flat_of(arr)),
        [m] => Err(Error::input(
            what,
            format!("expected {n} values (one per sample), got {m}"),
        )),
        _ => Err(Error::input(
            what,
            format!("expected a 1-D array, got shape {}", fmt_shape(arr.shape())),
        )),
    }
}

/// Row `i` of `K` numbers of row-major `flat` (None past the end).
pub(crate) fn row<const K: usize>(flat: &[f64], i: usize) -> Option<[f64; K]> {
    let r = flat.get(K * i..K * i + K)?;
    Some(core::array::from_fn(|j| r[j]))
}

/// Reads a 1-D float64 array of any length.
pub(crate) fn vector(what: &str, obj: &Bound<'_, PyAny>) -> Result<Vec<f64>> {
    let arr = as_f64(what, obj)?;
    let shape = arr.shape().to_vec();
    if shape.len() != 1 {
        return Err(Error::input(
            what,
            format!("expected a 1-D array, got shape {}", fmt_shape(&shape)),
        ));
    }
    Ok(flat(&arr))
}

/// Reads a per-sample column of `n` values: a scalar is repeated, an array must have
/// shape `(n,)`.
pub(crate) fn column(what: &str, obj: &Bound<'_, PyAny>, n: usize) -> Result<Vec<f64>> {
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(vec![x; n]);
    }
    let v = vector(what, obj)?;
    if v.len() != n {
        return Err(Error::input(
            what,
            format!("expected {n} values (one per sample), got {}", v.len()),
        ));
    }
    Ok(v)
}

/// Reads a 2-D float64 array, returned with its shape (rows, cols), row-major.
pub(crate) fn matrix(what: &str, obj: &Bound<'_, PyAny>) -> Result<(usize, usize, Vec<f64>)> {
    let arr = as_f64(what, obj)?;
    let shape = arr.shape().to_vec();
    match shape.as_slice() {
        [r, c] => Ok((*r, *c, flat(&arr))),
        _ => Err(Error::input(
            what,
            format!("expected a 2-D array, got shape {}", fmt_shape(&shape)),
        )),
    }
}

/// Reads a 3-D float64 array of shape `(A, B, k)`, returned as (A, B, row-major data).
pub(crate) fn cube(
    what: &str,
    obj: &Bound<'_, PyAny>,
    k: usize,
) -> Result<(usize, usize, Vec<f64>)> {
    let (a, b, data) = cube_in(what, obj, k)?;
    let data = match data {
        Flat::Owned(v) => v,
        Flat::Borrowed(_) => data.slice().to_vec(),
    };
    Ok((a, b, data))
}

/// Like [`cube`], without the copy: `(frames, count, k)` float64 in place (a copy only
/// when the input is strided or not float64).
pub(crate) fn cube_in<'py>(
    what: &str,
    obj: &Bound<'py, PyAny>,
    k: usize,
) -> Result<(usize, usize, Flat<'py>)> {
    let arr = as_f64(what, obj)?;
    let shape = arr.shape().to_vec();
    match shape.as_slice() {
        [a, b, kk] if *kk == k => Ok((*a, *b, flat_of(arr))),
        _ => Err(Error::input(
            what,
            format!(
                "expected shape (frames, count, {k}), got {}",
                fmt_shape(&shape)
            ),
        )),
    }
}

/// Checks that every array has `n` rows.
pub(crate) fn same_length(n: usize, others: &[(&str, usize)]) -> Result<()> {
    for (what, len) in others {
        if *len != n {
            return Err(Error::input(
                what,
                format!("has {len} rows, the first array has {n}: one row per sample"),
            ));
        }
    }
    Ok(())
}

/// The array's numbers in row-major order (one memcpy when it is C-contiguous).
fn flat(arr: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> Vec<f64> {
    let view = arr.as_array();
    match view.as_slice() {
        Some(s) => s.to_vec(),
        None => view.iter().copied().collect(),
    }
}

fn as_f64<'py>(
    what: &str,
    obj: &Bound<'py, PyAny>,
) -> Result<PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    obj.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|_| {
            Error::input(
                what,
                format!(
                    "expected an array of numbers, got {}",
                    obj.get_type()
                        .name()
                        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
                ),
            )
        })
}

fn shape_error<const K: usize>(what: &str, shape: &[usize]) -> Error {
    Error::input(
        what,
        format!("expected shape (N, {K}), got {}", fmt_shape(shape)),
    )
}

fn fmt_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// One output column.
pub(crate) enum Col {
    /// `(N,)` float64.
    F(Vec<f64>),
    /// `(N, K)` float64, row-major, with K.
    Fk(Vec<f64>, usize),
    /// `(N,)` bool.
    B(Vec<bool>),
    /// `(N,)` int64.
    I(Vec<i64>),
    /// `(N,)` int8 codes into a list of names (the Python side maps them to strings).
    Code(Vec<i8>),
    /// A Python list of strings.
    S(Vec<String>),
}

/// Named result columns, in order; becomes a `dict[str, numpy.ndarray]`.
#[derive(Default)]
pub(crate) struct Table {
    cols: Vec<(&'static str, Col)>,
}

impl Table {
    /// Adds a column.
    pub(crate) fn put(&mut self, name: &'static str, col: Col) -> &mut Self {
        self.cols.push((name, col));
        self
    }

    /// Adds an `(N,)` column.
    pub(crate) fn f(&mut self, name: &'static str, v: Vec<f64>) -> &mut Self {
        self.put(name, Col::F(v))
    }

    /// Adds an `(N, K)` column from rows.
    pub(crate) fn fk<const K: usize>(&mut self, name: &'static str, v: Vec<[f64; K]>) -> &mut Self {
        self.put(name, Col::Fk(v.into_flattened(), K)) // same buffer, no copy
    }

    /// Adds a bool column.
    pub(crate) fn b(&mut self, name: &'static str, v: Vec<bool>) -> &mut Self {
        self.put(name, Col::B(v))
    }

    /// The dict of arrays.
    pub(crate) fn into_dict(self, py: Python<'_>) -> Result<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for (name, col) in self.cols {
            match col {
                Col::F(v) => d.set_item(name, Array1::from(v).into_pyarray(py))?,
                Col::Fk(v, k) => {
                    let n = v.len() / k.max(1);
                    let a = Array2::from_shape_vec((n, k), v).map_err(|e| Error::input(name, e))?;
                    d.set_item(name, a.into_pyarray(py))?;
                }
                Col::B(v) => d.set_item(name, Array1::from(v).into_pyarray(py))?,
                Col::I(v) => d.set_item(name, Array1::from(v).into_pyarray(py))?,
                Col::Code(v) => d.set_item(name, Array1::from(v).into_pyarray(py))?,
                Col::S(v) => d.set_item(name, v)?,
            }
        }
        Ok(d)
    }
}

/// Flattens row-major `(rows, cols)` data into a 2-D array.
pub(crate) fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<f64>,
) -> Result<Bound<'py, numpy::PyArray2<f64>>> {
    let a = Array2::from_shape_vec((rows, cols), v).map_err(|e| Error::input("result", e))?;
    Ok(a.into_pyarray(py))
}
