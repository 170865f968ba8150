//! JSON read with every key of every object once. JSON parsers disagree on duplicate keys
//! (serde keeps the last, others the first), so `{"body.mass": -1, "body.mass": 30000}` would
//! mean different things to different readers: a study document naming a key twice is
//! refused, by the API (400) and the command line alike, naming the key's full path.

use std::cell::RefCell;
use std::fmt;

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

use crate::sim::InputError;

/// Why a duplicate key is refused, after the key's path.
pub const DUPLICATE_REASON: &str = "the key appears twice in the same object; JSON readers \
                                    disagree on which one counts, so each key may appear once";

#[derive(Debug, thiserror::Error)]
pub enum StrictJsonError {
    /// `field` is the key's full path (`track.components[1].a`).
    #[error("{field}: {DUPLICATE_REASON}")]
    DuplicateKey { field: String },
    #[error("malformed JSON: {0}")]
    Malformed(serde_json::Error),
}

impl From<StrictJsonError> for InputError {
    fn from(e: StrictJsonError) -> InputError {
        match e {
            StrictJsonError::DuplicateKey { field } => InputError::new(field, DUPLICATE_REASON),
            malformed @ StrictJsonError::Malformed(_) => InputError::new("", malformed.to_string()),
        }
    }
}

/// Parse `text` as one JSON value, refusing duplicate keys.
pub fn parse(text: &[u8]) -> Result<Value, StrictJsonError> {
    let duplicate = RefCell::new(None);
    let mut reader = serde_json::Deserializer::from_slice(text);
    let parsed = Strict {
        path: String::new(),
        duplicate: &duplicate,
    }
    .deserialize(&mut reader)
    .and_then(|value| reader.end().map(|()| value));
    match (parsed, duplicate.into_inner()) {
        (Ok(value), _) => Ok(value),
        (Err(_), Some(field)) => Err(StrictJsonError::DuplicateKey { field }),
        (Err(e), None) => Err(StrictJsonError::Malformed(e)),
    }
}

/// A JSON value read with its path, so that a duplicate key can be named in full.
struct Strict<'a> {
    path: String,
    duplicate: &'a RefCell<Option<String>>,
}

impl<'a> Strict<'a> {
    fn child(&self, segment: fmt::Arguments) -> Strict<'a> {
        Strict {
            path: format!("{}{segment}", self.path),
            duplicate: self.duplicate,
        }
    }
}

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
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

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        // JSON text cannot spell a non-finite number; serde_json reads 1e999 as an error.
        Ok(Number::from_f64(v).map_or(Value::Null, Value::Number))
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

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::with_capacity(seq.size_hint().unwrap_or(0));
        while let Some(item) =
            seq.next_element_seed(self.child(format_args!("[{}]", items.len())))?
        {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let dot = if self.path.is_empty() { "" } else { "." };
            let child = self.child(format_args!("{dot}{key}"));
            if out.contains_key(&key) {
                *self.duplicate.borrow_mut() = Some(child.path);
                return Err(de::Error::custom("duplicate key"));
            }
            let value = map.next_value_seed(child)?;
            out.insert(key, value);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn duplicate(text: &str) -> Option<String> {
        match parse(text.as_bytes()) {
            Err(StrictJsonError::DuplicateKey { field }) => Some(field),
            _ => None,
        }
    }

    #[test]
    fn duplicate_keys_are_named_by_their_full_path() {
        assert_eq!(duplicate(r#"{"a":1,"a":2}"#).as_deref(), Some("a"));
        let nested = r#"{"vehicle":{"overrides":{"body.mass":-1,"body.mass":3}}}"#;
        assert_eq!(
            duplicate(nested).as_deref(),
            Some("vehicle.overrides.body.mass")
        );
        let in_list = r#"{"track":{"components":[{"a":1},{"a":1,"a":0}]}}"#;
        assert_eq!(duplicate(in_list).as_deref(), Some("track.components[1].a"));
    }

    #[test]
    fn the_same_key_in_different_objects_is_fine() {
        let text = r#"{"a":{"x":1},"b":{"x":1},"c":[{"x":1},{"x":2}]}"#;
        let value = parse(text.as_bytes()).unwrap();
        assert_eq!(value, serde_json::from_str::<Value>(text).unwrap());
    }

    #[test]
    fn malformed_json_and_trailing_text_are_malformed() {
        for text in [r#"{"a":"#, r#"{"a":1} x"#, "", "NaN"] {
            assert!(
                matches!(parse(text.as_bytes()), Err(StrictJsonError::Malformed(_))),
                "{text:?}"
            );
        }
    }
}
