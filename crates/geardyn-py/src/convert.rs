//! Values across the boundary: Python objects → TOML values (scenario
//! documents and overrides), TOML and JSON → Python objects, tables →
//! dicts of float64 numpy arrays.
use crate::errors::InputError;
use geardyn::table::Table;
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A Python value as a TOML value; `at` is its dotted path for messages.
///
/// `bool` → Boolean, `int` → Integer (64-bit), `float` → Float, `str` →
/// String, `list`/`tuple` → Array, `dict` (string keys) → Table; numpy
/// scalars and arrays go through `.tolist()`.
pub fn to_toml(value: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    let here = if at.is_empty() { "the scenario" } else { at };
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| {
                InputError::new_err(format!("{here}: integer {value} does not fit in 64 bits"))
            });
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_table(d, at)?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, item) in value.try_iter()?.enumerate() {
            a.push(to_toml(&item?, &format!("{at}[{i}]"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    if value.hasattr("tolist")? {
        // numpy scalars and arrays (and anything else array-like that says so)
        let plain = value.call_method0("tolist")?;
        if !plain.is(value) {
            return to_toml(&plain, at);
        }
    }
    Err(PyTypeError::new_err(format!(
        "{here}: a {} is not a scenario value (use bool, int, float, str, list or dict)",
        value.get_type().name()?
    )))
}

/// A Python dict (string keys) as a TOML table; `at` is its dotted path.
pub fn dict_to_table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}: key {k} is not a string",
                if at.is_empty() { "the scenario" } else { at }
            ))
        })?;
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        t.insert(key, to_toml(&v, &path)?);
    }
    Ok(t)
}

/// A TOML value as a Python object (dates as ISO strings).
pub fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

/// A TOML table as a Python dict.
pub fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, toml_to_py(py, v)?)?;
    }
    Ok(d)
}

/// A JSON value as a Python object: numbers stay `int` or `float` as the
/// library serialised them (bit for bit); `null` (also a non-finite float,
/// as in the CLI's `--json`) is `None`.
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        J::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        J::String(s) => s.into_pyobject(py)?.into_any(),
        J::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        J::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A table as a dict `{column name: float64 array}` in column order (each
/// column copied once into a numpy-owned buffer).
pub fn table_to_dict<'py>(py: Python<'py>, t: Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let names = t.names().to_vec();
    for (name, column) in names.into_iter().zip(into_columns(t)) {
        d.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(d)
}

/// The columns of a table by value (`Table` lends its columns as slices).
fn into_columns(t: Table) -> Vec<Vec<f64>> {
    t.columns().to_vec()
}

/// Named tables as `{table name: {column: array}}`, in the result's order.
pub fn tables_to_dict<'py>(
    py: Python<'py>,
    tables: Vec<(String, Table)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, t) in tables {
        d.set_item(name, table_to_dict(py, t)?)?;
    }
    Ok(d)
}
