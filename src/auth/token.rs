//! API tokens: `mdk_<id>_<secret>`, where `id` is 8 random bytes (16 hex digits, public:
//! it finds the key) and `secret` 32 random bytes (64 hex digits, 256 bits). The store
//! keeps the SHA-256 of the whole token; a token is high-entropy, so a fast hash is
//! enough (a slow password hash protects guessable secrets, not random ones).

use std::fmt;

use sha2::{Digest, Sha256};

pub const PREFIX: &str = "mdk_";
const ID_BYTES: usize = 8;
const SECRET_BYTES: usize = 32;

/// A token in clear: shown once when created, never logged (its `Debug` hides it).
#[derive(Clone, PartialEq, Eq)]
pub struct Token(String);

impl fmt::Debug for Token {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Token({PREFIX}{}_…)", self.id())
    }
}

impl Token {
    /// A new token from the operating system's random source.
    pub fn generate() -> Result<Token, getrandom::Error> {
        let mut bytes = [0u8; ID_BYTES + SECRET_BYTES];
        getrandom::fill(&mut bytes)?;
        let (id, secret) = bytes.split_at(ID_BYTES);
        Ok(Token(format!("{PREFIX}{}_{}", hex(id), hex(secret))))
    }

    /// A token as a client sent it, if it has the shape of one (else it names no key).
    pub fn parse(text: &str) -> Option<Token> {
        let rest = text.strip_prefix(PREFIX)?;
        let (id, secret) = rest.split_once('_')?;
        let lower_hex = |s: &str, n: usize| {
            s.len() == 2 * n && s.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
        };
        (lower_hex(id, ID_BYTES) && lower_hex(secret, SECRET_BYTES)).then(|| Token(text.into()))
    }

    /// The public part that finds the key in the store.
    pub fn id(&self) -> &str {
        &self.0[PREFIX.len()..PREFIX.len() + 2 * ID_BYTES]
    }

    /// SHA-256 of the whole token, hex: what the store keeps.
    pub fn hash(&self) -> String {
        hex(&Sha256::digest(self.0.as_bytes()))
    }

    /// The token itself, for the one place that shows it.
    pub fn expose(&self) -> &str {
        &self.0
    }
}

/// Equality of two hashes in time that depends only on their length, so that the time of
/// an answer tells nothing about how much of a guess was right.
pub fn constant_time_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let diff = a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y));
    std::hint::black_box(diff) == 0
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_generated_token_parses_back_and_hides_its_secret() {
        let token = Token::generate().unwrap();
        assert_eq!(token.expose().len(), PREFIX.len() + 16 + 1 + 64);
        assert_eq!(Token::parse(token.expose()), Some(token.clone()));
        let shown = format!("{token:?}");
        assert!(!shown.contains(&token.expose()[21..]), "{shown}");
        assert_ne!(Token::generate().unwrap(), token);
    }

    #[test]
    fn malformed_tokens_are_refused() {
        for text in [
            "",
            "mdk_",
            "mdk_0123456789abcdef",
            "abc_0123456789abcdef_00",
            &format!("mdk_0123456789ABCDEF_{}", "0".repeat(64)),
            &format!("mdk_0123456789abcdef_{}", "0".repeat(63)),
        ] {
            assert_eq!(Token::parse(text), None, "{text}");
        }
    }

    #[test]
    fn hashes_compare_equal_only_when_equal() {
        assert!(constant_time_eq("abcd", "abcd"));
        assert!(!constant_time_eq("abcd", "abce"));
        assert!(!constant_time_eq("abcd", "abc"));
    }
}
