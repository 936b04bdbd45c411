//! Plain data between Python and `serde_json::Value`, for the scene validator: Python's
//! dicts, lists, tuples, strings, numbers, bools and None walked into a `Value` (and back),
//! and JSON text read strictly (as Python's reader would take it, or not at all).
//!
//! The validator walks `Value` trees so that each error names its field path; these give it
//! one without a round trip through JSON text.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::fmt;

/// How deeply scene data may nest, in containers (the schema itself needs 9, to a curve's arc
/// centre; the rest is room for newer keys). `groovers.scene` reads it as `_native.MAX_NESTING`.
pub const MAX_NESTING: usize = 32;

/// `obj` as a `Value`, or a `TypeError` for anything that is not plain data: non-finite
/// floats, integers beyond f64, strings that are not valid Unicode, other types, containers
/// nested deeper than [`MAX_NESTING`] (which is also how a container that holds itself ends);
/// the caller's `groovers.scene._plain` then names the field.
pub(crate) fn from_py(obj: &Bound<'_, PyAny>) -> PyResult<Value> {
    from_py_within(obj, MAX_NESTING)
}

/// [`from_py`] with `room` more levels of containers allowed.
fn from_py_within(obj: &Bound<'_, PyAny>, room: usize) -> PyResult<Value> {
    // Dispatch on cheap type checks (a failed cast makes an error object), the commonest
    // kinds of scene data first.
    if let Ok(f) = obj.cast_exact::<PyFloat>() {
        return finite(f.value());
    }
    if let Ok(list) = obj.cast_exact::<PyList>() {
        let room = inner(room)?;
        return list
            .iter()
            .map(|x| from_py_within(&x, room))
            .collect::<PyResult<_>>()
            .map(Value::Array);
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(obj.is_truthy()?));
    }
    if obj.is_instance_of::<PyInt>() {
        // As serde_json reads JSON text: non-negative integers as u64, negative ones as i64.
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        if let Ok(n) = obj.extract::<i64>() {
            return Ok(Value::from(n));
        }
        let x = obj
            .extract::<f64>()
            .map_err(|_| not_plain("an integer beyond f64"))?;
        return finite(x);
    }
    if obj.is_instance_of::<PyFloat>() {
        return finite(obj.extract::<f64>()?);
    }
    if let Ok(s) = obj.cast::<PyString>() {
        let text = s
            .to_str()
            .map_err(|_| not_plain("a string that is not valid Unicode"))?;
        return Ok(Value::String(text.to_owned()));
    }
    if obj.is_instance_of::<PyDict>() {
        let dict = obj.cast::<PyDict>()?;
        let room = inner(room)?;
        let mut map = Map::new();
        for (k, v) in dict.iter() {
            let key = k
                .cast::<PyString>()
                .map_err(|_| not_plain("a key that is not a string"))?
                .to_str()
                .map_err(|_| not_plain("a key that is not valid Unicode"))?;
            map.insert(key.to_owned(), from_py_within(&v, room)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let room = inner(room)?;
        let items = obj.try_iter()?;
        return items
            .map(|x| from_py_within(&x?, room))
            .collect::<PyResult<_>>()
            .map(Value::Array);
    }
    Err(not_plain(&format!("a {}", obj.get_type().name()?)))
}

/// The room left inside one more container, or a `TypeError` where there is none.
fn inner(room: usize) -> PyResult<usize> {
    room.checked_sub(1)
        .ok_or_else(|| not_plain("data nested too deeply"))
}

fn finite(x: f64) -> PyResult<Value> {
    Number::from_f64(x)
        .map(Value::Number)
        .ok_or_else(|| not_plain("a non-finite number"))
}

pub(crate) fn not_plain(what: &str) -> PyErr {
    PyTypeError::new_err(format!("scene data: not plain data ({what})"))
}

/// `value` as Python data: dicts (in order), lists, strings, ints, floats, bools and None.
pub(crate) fn to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                // Numbers in a Value are finite (serde_json refuses others).
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// JSON text as a `Value` if it is an object that Python's reader would take as the same
/// plain data; None otherwise (syntax errors, duplicate keys, non-finite or out-of-range
/// numbers, lone surrogates, containers nested `max_depth` deep), which the caller leaves to
/// the Python reader to report with its own messages.
pub(crate) fn strict_json(text: &str, max_depth: usize) -> Option<Value> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = Strict {
        depth: 0,
        max_depth,
    }
    .deserialize(&mut de)
    .ok()?;
    de.end().ok()?;
    value.is_object().then_some(value)
}

/// A `Value` deserializer that refuses duplicate keys and deep nesting.
#[derive(Clone, Copy)]
struct Strict {
    depth: usize,
    max_depth: usize,
}

impl Strict {
    fn child<E: de::Error>(self) -> Result<Self, E> {
        if self.depth >= self.max_depth {
            return Err(E::custom("nested too deeply"));
        }
        Ok(Strict {
            depth: self.depth + 1,
            ..self
        })
    }
}

impl<'de> DeserializeSeed<'de> for Strict {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("JSON data")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom("non-finite number"))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let child = self.child()?;
        let mut items = Vec::with_capacity(seq.size_hint().unwrap_or(0));
        while let Some(item) = seq.next_element_seed(child)? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Value, A::Error> {
        let child = self.child()?;
        let mut map = Map::new();
        while let Some(key) = access.next_key::<String>()? {
            let value = access.next_value_seed(child)?;
            if map.insert(key, value).is_some() {
                return Err(de::Error::custom("duplicate key"));
            }
        }
        Ok(Value::Object(map))
    }
}

#[cfg(test)]
mod tests {
    use super::strict_json;

    #[test]
    fn strict_json_takes_plain_objects_only() {
        assert!(strict_json(r#"{"a": [1, -2, 0.5, "x", null, true]}"#, 32).is_some());
        for bad in [
            r#"{"a": 1, "a": 2}"#,
            r#"{"a": NaN}"#,
            r#"{"a": 1e400}"#,
            r#"{"a": "\ud800"}"#,
            r#"{"a": [[[1]]]}"#,
            "[1]",
            "{",
        ] {
            assert!(strict_json(bad, 3).is_none(), "{bad}");
        }
    }
}
