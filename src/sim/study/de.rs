//! A JSON value read into a serde type, with errors that say their kind.
//!
//! serde_json's own deserializer reports every failure as one `serde_json::Error`, so an
//! unknown field and a wrong value could only be told apart by the text of the message. This
//! deserializer walks the same [`Value`] the same way (its messages are serde_json's, word
//! for word, because it builds them with serde_json's error), but its error keeps the
//! [`InputKind`]: serde calls `unknown_field` for a key a type denies, and that is recorded.

use std::fmt;

use serde::de::value::StringDeserializer;
use serde::de::{
    self, DeserializeSeed, EnumAccess, IntoDeserializer, MapAccess, SeqAccess, Unexpected,
    VariantAccess, Visitor,
};
use serde_json::{Map, Value};
use serde_path_to_error::{Path, Segment};

use crate::sim::error::{InputError, InputKind, path_segment};

/// Read `value` into `T`; the error names the field's path (`track.components[1].a`, empty
/// for the value itself; a missing field's own path, `track.height_m`).
pub fn from_value<T: de::DeserializeOwned>(value: Value) -> Result<T, InputError> {
    read(value).map_err(|(field, e)| e.at(&field))
}

/// Read `value` into `T`; the error with the path of the value it is about ([`field_of`]).
pub fn read<T: de::DeserializeOwned>(value: Value) -> Result<T, (String, KindedError)> {
    serde_path_to_error::deserialize(Json(value)).map_err(|e| (field_of(e.path()), e.into_inner()))
}

/// serde_path_to_error's path as a field path: keys joined by dots, indices in brackets, and
/// nothing for the value itself (which it spells `.`). A key that is no segment of a path
/// ([`path_segment`]: empty, or dotted) ends it at the object that holds the key, so that no
/// path has an empty segment or reads as another; the reason names that key.
fn field_of(path: &Path) -> String {
    let mut field = String::new();
    for segment in path {
        let key = match segment {
            Segment::Seq { index } => {
                field.push_str(&format!("[{index}]"));
                continue;
            }
            Segment::Map { key } | Segment::Enum { variant: key } => path_segment(key),
            Segment::Unknown => None,
        };
        let Some(key) = key else { break };
        if !field.is_empty() {
            field.push('.');
        }
        field.push_str(key);
    }
    field
}

/// A serde_json error with its kind, and the field it found missing (serde reports a missing
/// field on the object that lacks it; the error names the field itself).
#[derive(Debug)]
pub struct KindedError {
    kind: InputKind,
    json: serde_json::Error,
    missing: Option<&'static str>,
}

impl KindedError {
    /// The error as the field `field`'s (a missing field's, as the field under `field`).
    pub fn at(self, field: &str) -> InputError {
        let field = match (self.missing, field) {
            (Some(missing), "") => missing.to_string(),
            (Some(missing), _) => format!("{field}.{missing}"),
            (None, _) => field.to_string(),
        };
        InputError::new(field, self.json.to_string()).of_kind(self.kind)
    }

    fn bad(json: serde_json::Error) -> KindedError {
        KindedError {
            kind: InputKind::BadValue,
            json,
            missing: None,
        }
    }
}

impl fmt::Display for KindedError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.json.fmt(f)
    }
}

impl std::error::Error for KindedError {}

impl de::Error for KindedError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self::bad(serde_json::Error::custom(msg))
    }

    fn invalid_type(unexp: Unexpected, exp: &dyn de::Expected) -> Self {
        Self::bad(serde_json::Error::invalid_type(unexp, exp))
    }

    fn invalid_value(unexp: Unexpected, exp: &dyn de::Expected) -> Self {
        Self::bad(serde_json::Error::invalid_value(unexp, exp))
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        KindedError {
            kind: InputKind::UnknownField,
            json: serde_json::Error::unknown_field(field, expected),
            missing: None,
        }
    }

    fn missing_field(field: &'static str) -> Self {
        KindedError {
            missing: Some(field),
            ..Self::bad(serde_json::Error::missing_field(field))
        }
    }
}

type Result<T, E = KindedError> = std::result::Result<T, E>;

/// A JSON value as a deserializer (what `serde_json::Value` is for serde_json's error).
struct Json(Value);

impl Json {
    fn unexpected(&self) -> Unexpected<'_> {
        match &self.0 {
            Value::Null => Unexpected::Unit,
            Value::Bool(b) => Unexpected::Bool(*b),
            Value::Number(n) => match (n.as_u64(), n.as_i64()) {
                (Some(u), _) => Unexpected::Unsigned(u),
                (None, Some(i)) => Unexpected::Signed(i),
                _ => Unexpected::Float(n.as_f64().unwrap_or(f64::NAN)),
            },
            Value::String(s) => Unexpected::Str(s),
            Value::Array(_) => Unexpected::Seq,
            Value::Object(_) => Unexpected::Map,
        }
    }
}

impl<'de> de::Deserializer<'de> for Json {
    type Error = KindedError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.0 {
            Value::Null => visitor.visit_unit(),
            Value::Bool(b) => visitor.visit_bool(b),
            Value::Number(n) => match (n.as_u64(), n.as_i64()) {
                (Some(u), _) => visitor.visit_u64(u),
                (None, Some(i)) => visitor.visit_i64(i),
                _ => visitor.visit_f64(n.as_f64().unwrap_or(f64::NAN)),
            },
            Value::String(s) => visitor.visit_string(s),
            Value::Array(items) => visit_array(items, visitor),
            Value::Object(map) => visit_object(map, visitor),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        match self.0 {
            Value::Null => visitor.visit_none(),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value> {
        let single = "map with a single key";
        match self.0 {
            Value::String(variant) => visitor.visit_enum(Enum {
                variant,
                value: None,
            }),
            Value::Object(map) => {
                let mut entries = map.into_iter();
                match (entries.next(), entries.next()) {
                    (Some((variant, value)), None) => visitor.visit_enum(Enum {
                        variant,
                        value: Some(value),
                    }),
                    _ => Err(de::Error::invalid_value(Unexpected::Map, &single)),
                }
            }
            _ => Err(de::Error::invalid_type(self.unexpected(), &"string or map")),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value> {
        visitor.visit_unit()
    }

    // Everything else reads as `deserialize_any`: a visitor refuses what it does not take
    // with the same `Unexpected` serde_json's typed methods report.
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct seq tuple tuple_struct map struct identifier
    }
}

impl<'de> IntoDeserializer<'de, KindedError> for Json {
    type Deserializer = Json;

    fn into_deserializer(self) -> Json {
        self
    }
}

fn visit_array<'de, V: Visitor<'de>>(items: Vec<Value>, visitor: V) -> Result<V::Value> {
    let len = items.len();
    let mut seq = Seq(items.into_iter());
    let out = visitor.visit_seq(&mut seq)?;
    if seq.0.len() == 0 {
        Ok(out)
    } else {
        Err(de::Error::invalid_length(len, &"fewer elements in array"))
    }
}

fn visit_object<'de, V: Visitor<'de>>(map: Map<String, Value>, visitor: V) -> Result<V::Value> {
    let len = map.len();
    let mut entries = Entries {
        iter: map.into_iter(),
        value: None,
    };
    let out = visitor.visit_map(&mut entries)?;
    if entries.iter.len() == 0 {
        Ok(out)
    } else {
        Err(de::Error::invalid_length(len, &"fewer elements in map"))
    }
}

struct Seq(std::vec::IntoIter<Value>);

impl<'de> SeqAccess<'de> for Seq {
    type Error = KindedError;

    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>> {
        self.0.next().map(|v| seed.deserialize(Json(v))).transpose()
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

struct Entries {
    iter: serde_json::map::IntoIter,
    value: Option<Value>,
}

impl<'de> MapAccess<'de> for Entries {
    type Error = KindedError;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>> {
        let Some((key, value)) = self.iter.next() else {
            return Ok(None);
        };
        self.value = Some(value);
        let key: StringDeserializer<KindedError> = key.into_deserializer();
        seed.deserialize(key).map(Some)
    }

    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value> {
        match self.value.take() {
            Some(value) => seed.deserialize(Json(value)),
            None => Err(de::Error::custom("value is missing")),
        }
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.iter.len())
    }
}

/// An enum spelled `"variant"` or `{"variant": value}`.
struct Enum {
    variant: String,
    value: Option<Value>,
}

impl<'de> EnumAccess<'de> for Enum {
    type Error = KindedError;
    type Variant = Variant;

    fn variant_seed<V: DeserializeSeed<'de>>(self, seed: V) -> Result<(V::Value, Variant)> {
        let name: StringDeserializer<KindedError> = self.variant.into_deserializer();
        seed.deserialize(name).map(|v| (v, Variant(self.value)))
    }
}

/// The value of an enum's variant (`None` for a bare string).
struct Variant(Option<Value>);

impl Variant {
    /// The error for a variant spelled as something else than `expected`.
    fn not_a(self, expected: &'static str) -> KindedError {
        let found = self.0.map(Json);
        let unexpected = found
            .as_ref()
            .map_or(Unexpected::UnitVariant, Json::unexpected);
        de::Error::invalid_type(unexpected, &expected)
    }
}

impl<'de> VariantAccess<'de> for Variant {
    type Error = KindedError;

    fn unit_variant(self) -> Result<()> {
        match self.0 {
            None | Some(Value::Null) => Ok(()),
            _ => Err(self.not_a("unit variant")),
        }
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value> {
        match self.0 {
            Some(value) => seed.deserialize(Json(value)),
            None => Err(self.not_a("newtype variant")),
        }
    }

    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, visitor: V) -> Result<V::Value> {
        match self.0 {
            Some(Value::Array(items)) if items.is_empty() => visitor.visit_unit(),
            Some(Value::Array(items)) => visit_array(items, visitor),
            _ => Err(self.not_a("tuple variant")),
        }
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value> {
        match self.0 {
            Some(Value::Object(map)) => visit_object(map, visitor),
            _ => Err(self.not_a("struct variant")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::study::StudyRequest;

    /// The same document read by serde_json's deserializer and by this one.
    fn both(
        doc: &str,
    ) -> (
        Result<StudyRequest, String>,
        Result<StudyRequest, InputError>,
    ) {
        let value: Value = serde_json::from_str(doc).unwrap();
        let theirs = serde_path_to_error::deserialize::<_, StudyRequest>(value.clone())
            .map_err(|e| format!("{}: {}", e.path(), e.inner()));
        (theirs, from_value(value))
    }

    #[test]
    fn messages_are_serde_jsons_and_unknown_fields_say_so() {
        for doc in [
            r#"{"speeds_kmh": 60}"#,
            r#"{"speeds_kmh": [60, null]}"#,
            r#"{"samples": -1}"#,
            r#"{"samples": 1.5}"#,
            r#"{"band_hz": [1, 2, 3]}"#,
            r#"{"variants": ["Hydraulic"]}"#,
            r#"{"method": {"time": 1, "spectral": 2}}"#,
            r#"{"track": {"kind": "bump", "height_m": "high", "length_m": 1}}"#,
            r#"{"limits": {"kdx": 1}}"#,
            r#"{"track": {"kind": "random", "foo": [1]}}"#,
            r#"{"foo": [1]}"#,
            r#"{"optimize": {"parameters": [], "objective": "minimize"}}"#,
            r#"{"optimize": {"parameters": [], "objective": {"minimize": 1}}}"#,
            r#"{"optimize": {"parameters": [], "objective": {"least": "C1"}}}"#,
            r#"{"optimize": {"parameters": [], "objective": {"minimize": "C1"}, "subject_to": 5}}"#,
        ] {
            let (theirs, ours) = both(doc);
            let theirs = theirs.expect_err(doc);
            let ours = ours.expect_err(doc);
            let field = if ours.field.is_empty() {
                "."
            } else {
                &ours.field
            };
            assert_eq!(format!("{field}: {}", ours.reason), theirs, "{doc}");
            let unknown = theirs.contains("unknown field");
            assert_eq!(ours.kind == InputKind::UnknownField, unknown, "{doc}");
        }
    }

    #[test]
    fn a_missing_field_is_named_by_its_own_path() {
        for (doc, field) in [
            (
                r#"{"track": {"kind": "bump", "length_m": 1}}"#,
                "track.height_m",
            ),
            (
                r#"{"optimize": {"objective": {"minimize": "C1"}}}"#,
                "optimize.parameters",
            ),
        ] {
            let (theirs, ours) = both(doc);
            let ours = ours.expect_err(doc);
            assert_eq!(ours.field, field, "{doc}");
            let missing = field.rsplit('.').next().unwrap();
            assert_eq!(ours.reason, format!("missing field `{missing}`"), "{doc}");
            assert!(theirs.unwrap_err().ends_with(&ours.reason), "{doc}");
        }
        let car = from_value::<crate::sim::car::vehicle::VehicleParams>(Value::Object(Map::new()));
        assert_eq!(car.unwrap_err().field, "geometry");
    }

    #[test]
    fn a_key_that_is_no_path_segment_is_named_by_its_object() {
        for key in ["", "a.b", "a[0]"] {
            let doc = serde_json::json!({"limits": {key: 1}});
            let err = from_value::<StudyRequest>(doc).unwrap_err();
            assert_eq!(
                (err.field.as_str(), err.kind),
                ("limits", InputKind::UnknownField)
            );
            assert!(err.reason.contains(&format!("`{key}`")), "{err:?}");
        }
    }

    #[test]
    fn a_valid_document_reads_the_same() {
        let doc = r#"{"speeds_kmh": [60, 80], "variants": ["spring"], "seed": 3,
            "vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 3e4}},
            "track": {"kind": "bump", "height_m": 0.01, "length_m": 2, "start_m": null}}"#;
        let (theirs, ours) = both(doc);
        assert_eq!(ours.unwrap(), theirs.unwrap());
    }
}
