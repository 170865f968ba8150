//! The tenant a study belongs to: the team whose key submitted it, or
//! [`super::DEFAULT_TENANT`] while the service has no keys. Its own type, so that a tenant is
//! never mixed up with a key's name or id (text too); the names a key may give are checked
//! where keys are made.

use std::fmt;

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Tenant(String);

impl Tenant {
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl From<&str> for Tenant {
    fn from(name: &str) -> Tenant {
        Tenant(name.to_string())
    }
}

impl From<String> for Tenant {
    fn from(name: String) -> Tenant {
        Tenant(name)
    }
}

impl fmt::Display for Tenant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
