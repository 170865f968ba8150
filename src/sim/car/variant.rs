//! The key of a suspension variant: the two built-in central stages, or a semi-active variant
//! named by its entry of the study's `control_laws` (docs/control.md). The key stays `Copy`
//! (it keys the pieces, results and tables everywhere) by holding the name inline.

use std::borrow::Cow;

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};

/// The longest name of a controlled variant.
pub const MAX_NAME: usize = 32;

/// The name of a controlled variant: `[a-z0-9-]{1,32}`, neither `spring` nor
/// `electromechanical`. Held inline (zero-padded bytes, then the length), so that it orders
/// as its text does.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ControlName {
    bytes: [u8; MAX_NAME],
    len: u8,
}

impl ControlName {
    /// The name, or why it cannot be one.
    pub fn new(name: &str) -> Result<ControlName, String> {
        if name.is_empty() || name.len() > MAX_NAME {
            return Err(format!(
                "{name:?} must have 1 to {MAX_NAME} characters, has {}",
                name.len()
            ));
        }
        if !name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
        {
            return Err(format!(
                "{name:?} may hold only lower-case letters, digits and hyphens ([a-z0-9-])"
            ));
        }
        if Variant::ALL.iter().any(|v| v.name() == name) {
            return Err(format!("{name:?} is a built-in variant's name"));
        }
        let mut bytes = [0; MAX_NAME];
        bytes[..name.len()].copy_from_slice(name.as_bytes());
        Ok(ControlName {
            bytes,
            len: name.len() as u8,
        })
    }

    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len as usize]).expect("checked ASCII")
    }
}

impl std::fmt::Debug for ControlName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

/// Suspension variant of the central stage (docs/model.md §2, docs/control.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Variant {
    /// Coil springs k2 with hydraulic dampers c2.
    Spring,
    /// Spring k2 in parallel with a permanent-magnet DC machine (the paper's Fig. 1).
    Electromechanical,
    /// The electromechanical car with the load resistance set by a control law.
    Controlled(ControlName),
}

impl Variant {
    /// The built-in variants, those a study runs by default.
    pub const ALL: [Variant; 2] = [Variant::Spring, Variant::Electromechanical];

    pub fn name(&self) -> &str {
        match self {
            Variant::Spring => "spring",
            Variant::Electromechanical => "electromechanical",
            Variant::Controlled(name) => name.as_str(),
        }
    }

    /// The variant of a name: a built-in one, or else a controlled one (which a study has
    /// only if its `control_laws` name it).
    pub fn parse(name: &str) -> Result<Variant, String> {
        match Variant::ALL.into_iter().find(|v| v.name() == name) {
            Some(v) => Ok(v),
            None => ControlName::new(name).map(Variant::Controlled).map_err(|e| {
                format!("unknown variant {e}; the variants are `spring`, `electromechanical` and those `control_laws` name")
            }),
        }
    }

    /// Whether the variant has the electromechanical absorbers (its own or controlled).
    pub fn has_absorbers(&self) -> bool {
        !matches!(self, Variant::Spring)
    }
}

impl Serialize for Variant {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Variant {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Variant, D::Error> {
        let name = Cow::<str>::deserialize(d)?;
        Variant::parse(&name).map_err(serde::de::Error::custom)
    }
}

impl utoipa::PartialSchema for Variant {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .schema_type(Type::String)
            .description(Some(
                "Suspension variant: `spring`, `electromechanical`, or the name of one of the \
                 study's `control_laws` (`[a-z0-9-]{1,32}`).",
            ))
            .pattern(Some("^[a-z0-9-]{1,32}$"))
            .examples(["electromechanical"])
            .into()
    }
}

impl utoipa::ToSchema for Variant {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_order_as_text() {
        for text in ["spring", "electromechanical", "sky-1", "a"] {
            let v: Variant = serde_json::from_str(&format!("{text:?}")).unwrap();
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("{text:?}"));
        }
        let (a, ab) = (Variant::parse("a").unwrap(), Variant::parse("ab").unwrap());
        assert!(Variant::Electromechanical < a && a < ab);
    }

    #[test]
    fn bad_names_say_why() {
        for bad in ["", "Sky", "sky_1", &"x".repeat(33)] {
            assert!(Variant::parse(bad).is_err(), "{bad:?}");
        }
        assert!(ControlName::new("spring").unwrap_err().contains("built-in"));
    }
}
