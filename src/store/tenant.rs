//! The tenant a study belongs to: the team whose key submitted it, or [`Tenant::DEFAULT`]
//! while the service has no keys. Its own type, so that a tenant is never mixed up with a
//! key's name or id (text too), and checked where it is made: [`Tenant::new`] (which serde
//! goes through as well) is the only way to one, so no code path holds a tenant that could
//! not name a key's team.

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Longest key or tenant name.
pub const MAX_NAME: usize = 64;

/// A name a key or a tenant may not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{text:?}: 1–{MAX_NAME} characters of letters, digits, '.', '_' and '-'")]
pub struct NameError {
    pub text: String,
}

/// Names appear in logs, the audit log and URLs: letters, digits, `.`, `_`, `-`; the rule of
/// key names and tenants alike.
pub fn check_name(text: &str) -> Result<(), NameError> {
    let ok = !text.is_empty()
        && text.len() <= MAX_NAME
        && text
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'-'));
    match ok {
        true => Ok(()),
        false => Err(NameError {
            text: text.to_string(),
        }),
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Tenant(Cow<'static, str>);

impl Tenant {
    /// The tenant of studies submitted while the service is open (no key exists).
    pub const DEFAULT: Tenant = Tenant(Cow::Borrowed("default"));

    /// `name` as a tenant, if [`check_name`] allows it.
    pub fn new(name: impl Into<String>) -> Result<Tenant, NameError> {
        let name = name.into();
        check_name(&name)?;
        Ok(Tenant(Cow::Owned(name)))
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl TryFrom<String> for Tenant {
    type Error = NameError;

    fn try_from(name: String) -> Result<Tenant, NameError> {
        Tenant::new(name)
    }
}

impl FromStr for Tenant {
    type Err = NameError;

    fn from_str(name: &str) -> Result<Tenant, NameError> {
        Tenant::new(name)
    }
}

impl fmt::Display for Tenant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `pad`, so that a table's `{:<24}` lays it out as it would the text.
        f.pad(&self.0)
    }
}

/// The name, as text.
impl Serialize for Tenant {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

/// Text checked by [`Tenant::new`].
impl<'de> Deserialize<'de> for Tenant {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Tenant, D::Error> {
        let name = String::deserialize(deserializer)?;
        Tenant::new(name).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tenant_is_made_only_of_a_name_a_key_may_have() {
        assert_eq!(Tenant::new("team-a.ci_2").unwrap().as_str(), "team-a.ci_2");
        assert_eq!(Tenant::new("default").unwrap(), Tenant::DEFAULT);
        for bad in ["", "team a", "équipe", "a/b", &"x".repeat(MAX_NAME + 1)] {
            let refused = NameError { text: bad.into() };
            assert_eq!(Tenant::new(bad), Err(refused.clone()), "{bad:?}");
            assert_eq!(bad.parse::<Tenant>(), Err(refused), "{bad:?}");
        }
        assert!(Tenant::new("x".repeat(MAX_NAME)).is_ok());
    }

    #[test]
    fn serde_reads_and_writes_the_name_and_goes_through_the_check() {
        let tenant: Tenant = serde_json::from_str("\"team-a\"").unwrap();
        assert_eq!(serde_json::to_string(&tenant).unwrap(), "\"team-a\"");
        let refused = serde_json::from_str::<Tenant>("\"team a\"").unwrap_err();
        assert!(refused.to_string().contains("1–64 characters"), "{refused}");
        assert!(serde_json::from_str::<Tenant>("7").is_err());
    }
}
