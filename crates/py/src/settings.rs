//! Settings mapped by serde: a Python mapping is laid over the core's documented
//! `Default` (serialised to JSON values), then deserialised and validated by the core.
//! Unknown keys are refused with the list of known ones, so a typo never passes silently.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

use crate::error::{Error, Result};

/// `T::default()` with the keys of `overrides` (a dict, or `None`) laid over it.
pub(crate) fn merged<T>(what: &str, overrides: Option<&Bound<'_, PyAny>>) -> Result<T>
where
    T: Serialize + DeserializeOwned + Default,
{
    merged_onto(what, T::default(), overrides)
}

/// `base` with the keys of `overrides` laid over it (nested dicts merge key by key).
pub(crate) fn merged_onto<T>(what: &str, base: T, overrides: Option<&Bound<'_, PyAny>>) -> Result<T>
where
    T: Serialize + DeserializeOwned,
{
    let Some(obj) = overrides.filter(|o| !o.is_none()) else {
        return Ok(base);
    };
    let mut value = serde_json::to_value(&base).map_err(|e| Error::settings(what, e))?;
    let over = to_json(what, obj)?;
    lay_over(what, &mut value, over)?;
    serde_json::from_value(value).map_err(|e| Error::settings(what, e))
}

/// The settings as a Python dict (the documented defaults, for `poise.default_settings`).
pub(crate) fn to_dict<'py, T: Serialize>(
    py: Python<'py>,
    what: &str,
    s: &T,
) -> Result<Bound<'py, PyAny>> {
    let v = serde_json::to_value(s).map_err(|e| Error::settings(what, e))?;
    to_py(py, &v)
}

fn lay_over(path: &str, base: &mut Value, over: Value) -> Result<()> {
    match (base, over) {
        (Value::Object(b), Value::Object(o)) => {
            for (k, v) in o {
                let sub = format!("{path}.{k}");
                match b.get_mut(&k) {
                    Some(slot) => lay_over(&sub, slot, v)?,
                    None => {
                        let known: Vec<&str> = b.keys().map(String::as_str).collect();
                        return Err(Error::settings(
                            &sub,
                            format!("unknown setting; known: {}", known.join(", ")),
                        ));
                    }
                }
            }
            Ok(())
        }
        (slot, v) => {
            *slot = v;
            Ok(())
        }
    }
}

/// A Python value as JSON: dict, list/tuple, str, bool, int, float, None.
pub(crate) fn to_json(what: &str, obj: &Bound<'_, PyAny>) -> Result<Value> {
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>()
        && let Ok(i) = obj.extract::<i64>()
    {
        return Ok(Value::from(i));
    }
    if obj.is_instance_of::<PyFloat>()
        || obj.hasattr("__float__")? && !obj.is_instance_of::<PyString>()
    {
        let x: f64 = obj.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| Error::settings(what, format!("{x} is not a finite number")));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_string_lossy().into_owned()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut m = Map::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| Error::settings(what, "keys must be strings"))?;
            let sub = format!("{what}.{key}");
            m.insert(key, to_json(&sub, &v)?);
        }
        return Ok(Value::Object(m));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() || obj.hasattr("tolist")? {
        let items: Vec<Bound<'_, PyAny>> = if obj.hasattr("tolist")? {
            obj.call_method0("tolist")?.extract()?
        } else {
            obj.extract()?
        };
        return items
            .iter()
            .map(|v| to_json(what, v))
            .collect::<Result<Vec<_>>>()
            .map(Value::Array);
    }
    Err(Error::settings(
        what,
        format!("cannot use a {} as a setting", obj.get_type().name()?),
    ))
}

/// A JSON value as a Python object.
pub(crate) fn to_py<'py>(py: Python<'py>, v: &Value) -> Result<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match n.as_i64() {
            Some(i) => i.into_pyobject(py).map_err(PyErr::from)?.into_any(),
            None => n
                .as_f64()
                .unwrap_or(f64::NAN)
                .into_pyobject(py)
                .map_err(PyErr::from)?
                .into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let items = a.iter().map(|x| to_py(py, x)).collect::<Result<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}
