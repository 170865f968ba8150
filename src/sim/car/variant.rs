//! The key of a suspension variant: the two built-in central stages, or a semi-active variant
//! named by its entry of the study's `control_laws` (docs/control.md). The key stays `Copy`
//! (it keys the pieces, results and tables everywhere) by holding the name inline.
//!
//! Inside the code (and in the stored study) a variant is one key, written as its name. An
//! answer names it in two fields instead: `variant`, always a built-in one (the closed enum
//! of the released API: `electromechanical` for a controlled variant, which runs that car),
//! and `control_law` beside it, the law's name or nothing ([`built_in`], [`joined`]).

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

impl Serialize for ControlName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for ControlName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<ControlName, D::Error> {
        let name = Cow::<str>::deserialize(d)?;
        ControlName::new(&name).map_err(serde::de::Error::custom)
    }
}

impl utoipa::PartialSchema for ControlName {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .schema_type(Type::String)
            .description(Some(
                "The name of one of the study's `control_laws` (docs/control.md): \
                 `[a-z0-9-]{1,32}`, neither `spring` nor `electromechanical`.",
            ))
            .pattern(Some(NAME_PATTERN))
            .examples(["sky"])
            .into()
    }
}

impl utoipa::ToSchema for ControlName {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("ControlLawName")
    }
}

/// What a name of a variant may look like (a built-in one's, or a control law's).
pub const NAME_PATTERN: &str = "^[a-z0-9-]{1,32}$";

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

    /// The name of a controlled variant's law; `None` for a built-in variant.
    pub fn control_law(&self) -> Option<ControlName> {
        match self {
            Variant::Controlled(name) => Some(*name),
            _ => None,
        }
    }

    /// The built-in variant whose car this one runs: a controlled variant runs the
    /// electromechanical car.
    pub fn built_in(&self) -> Variant {
        match self {
            Variant::Controlled(_) => Variant::Electromechanical,
            v => *v,
        }
    }
}

/// `serialize_with` of an answer's `variant`: the built-in variant's name, never a law's
/// (the law is named by the `control_law` beside it).
pub fn built_in<S: Serializer>(variant: &Variant, s: S) -> Result<S::Ok, S::Error> {
    variant.built_in().serialize(s)
}

/// The variant an answer's `variant` and `control_law` name together, and the law again
/// (to be kept beside it). Rows stored before `control_law` existed held the law's name in
/// `variant`; they read as the same controlled variant.
pub fn joined(
    variant: Variant,
    law: Option<ControlName>,
) -> Result<(Variant, Option<ControlName>), String> {
    match (variant, law) {
        (v, None) => Ok((v, v.control_law())),
        (Variant::Electromechanical, Some(name)) => Ok((Variant::Controlled(name), Some(name))),
        (Variant::Controlled(a), Some(b)) if a == b => Ok((variant, law)),
        (v, Some(name)) => Err(format!(
            "control law {:?} beside variant {:?}: a control law runs the electromechanical car",
            name.as_str(),
            v.name()
        )),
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

/// The released schema: the closed enum of the built-in variants, in inputs and answers alike
/// (an answer names a controlled variant by its `control_law`, [`built_in`]).
impl utoipa::PartialSchema for Variant {
    fn schema() -> RefOr<Schema> {
        let names = Variant::ALL.map(|v| v.name().to_string());
        ObjectBuilder::new()
            .schema_type(Type::String)
            .description(Some(
                "Suspension variant of the central stage (docs/model.md §2).",
            ))
            .enum_values(Some(names))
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
    fn an_answer_names_a_controlled_variant_in_two_fields_that_join_back() {
        let sky = Variant::parse("sky").unwrap();
        let name = sky.control_law();
        assert_eq!(name.map(|n| n.as_str().to_string()), Some("sky".into()));
        assert_eq!(sky.built_in(), Variant::Electromechanical);
        assert_eq!(Variant::Spring.built_in(), Variant::Spring);
        assert_eq!(Variant::Spring.control_law(), None);
        let e = Variant::Electromechanical;
        assert_eq!(joined(e, name), Ok((sky, name)));
        assert_eq!(
            joined(sky, None),
            Ok((sky, name)),
            "stored before control_law"
        );
        assert_eq!(joined(sky, name), Ok((sky, name)));
        assert_eq!(joined(e, None), Ok((e, None)));
        assert!(joined(Variant::Spring, name).is_err());
        let other = ControlName::new("other").ok();
        assert!(joined(sky, other).is_err());
    }

    #[test]
    fn bad_names_say_why() {
        for bad in ["", "Sky", "sky_1", &"x".repeat(33)] {
            assert!(Variant::parse(bad).is_err(), "{bad:?}");
        }
        assert!(ControlName::new("spring").unwrap_err().contains("built-in"));
    }
}
