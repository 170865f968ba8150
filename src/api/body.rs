//! Reading a JSON request body: `application/json` only, and every key of every object once.
//!
//! The media type is checked because a `text/plain` or form POST is a "simple" cross-origin
//! request that a browser sends from any page without a CORS preflight: refusing it (415)
//! means no other web page can submit studies through a visitor's browser. Duplicate keys are
//! refused (400) because JSON parsers disagree on them (serde keeps the last, others the first),
//! so `{"body.mass": -1, "body.mass": 30000}` would mean different things to different readers.

use std::cell::RefCell;
use std::fmt;

use axum::http::{HeaderMap, header};
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

use super::problem::ApiError;
use crate::sim::InputError;

/// The one media type the JSON routes read (parameters such as `charset` are allowed).
pub const JSON: &str = "application/json";

/// Refuse a body that does not say it is JSON (415 naming `Content-Type`).
pub fn require_json(headers: &HeaderMap) -> Result<(), ApiError> {
    let found = headers
        .get(header::CONTENT_TYPE)
        .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned());
    let essence = found.as_deref().map(|v| {
        v.split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase()
    });
    if essence.as_deref() == Some(JSON) {
        Ok(())
    } else {
        Err(ApiError::UnsupportedMediaType { found })
    }
}

/// Parse `body` as JSON, refusing duplicate keys (400 naming the key's full path).
pub fn strict_json(body: &[u8]) -> Result<Value, ApiError> {
    let duplicate = RefCell::new(None);
    let mut reader = serde_json::Deserializer::from_slice(body);
    let parsed = Strict {
        path: String::new(),
        duplicate: &duplicate,
    }
    .deserialize(&mut reader)
    .and_then(|value| reader.end().map(|()| value));
    match (parsed, duplicate.into_inner()) {
        (Ok(value), _) => Ok(value),
        (Err(_), Some(field)) => Err(ApiError::DuplicateKey { field }),
        (Err(e), None) => Err(ApiError::MalformedBody(InputError::new(
            "",
            format!("malformed JSON: {e}"),
        ))),
    }
}

/// A JSON object body read into `T` by the same rules as a study (`application/json`, no
/// duplicate keys, an object and nothing else); a bad field is 400 naming its path.
pub fn object<T: serde::de::DeserializeOwned>(
    headers: &HeaderMap,
    body: &[u8],
) -> Result<T, ApiError> {
    require_json(headers)?;
    let value = strict_json(body)?;
    if !value.is_object() {
        return Err(ApiError::MalformedBody(InputError::new(
            "",
            "the body must be a JSON object",
        )));
    }
    serde_path_to_error::deserialize(value).map_err(|e| ApiError::BadParameter {
        field: e.path().to_string(),
        reason: e.inner().to_string(),
    })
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
        match strict_json(text.as_bytes()) {
            Err(ApiError::DuplicateKey { field }) => Some(field),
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
        let value = strict_json(text.as_bytes()).unwrap();
        assert_eq!(value, serde_json::from_str::<Value>(text).unwrap());
    }

    #[test]
    fn malformed_json_and_trailing_text_are_malformed() {
        for text in [r#"{"a":"#, r#"{"a":1} x"#, "", "NaN"] {
            assert!(
                matches!(
                    strict_json(text.as_bytes()),
                    Err(ApiError::MalformedBody(_))
                ),
                "{text:?}"
            );
        }
    }

    #[test]
    fn only_application_json_is_json() {
        let with = |value: &str| {
            let mut headers = HeaderMap::new();
            headers.insert(header::CONTENT_TYPE, value.parse().unwrap());
            require_json(&headers).is_ok()
        };
        assert!(with("application/json"));
        assert!(with("Application/JSON; charset=utf-8"));
        for other in [
            "text/plain",
            "application/x-www-form-urlencoded",
            "multipart/form-data; boundary=x",
            "application/jsonx",
        ] {
            assert!(!with(other), "{other}");
        }
        assert!(require_json(&HeaderMap::new()).is_err());
    }
}
