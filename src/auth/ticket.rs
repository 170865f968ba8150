//! Short-lived signed tickets for what a browser opens by navigation (a report, a CSV
//! download), where it cannot send an `Authorization` header. A ticket names the key, the
//! study and an expiry, signed with HMAC-SHA-256 under a secret kept in the database (made
//! once, by the first node to need it, so that a ticket one HTTP node issued opens on
//! another behind the same load balancer): it opens
//! the read routes of that one study, with `GET`, for [`LIFETIME_S`] seconds, and stops
//! working when its key is revoked. It is no token: it never opens another study or route.

use sha2::{Digest, Sha256};
use uuid::Uuid;

use super::token::constant_time_eq;

pub const LIFETIME_S: u64 = 300;
const BLOCK: usize = 64;

pub struct Tickets {
    secret: [u8; 32],
}

/// What the store keeps the secret under.
pub const SECRET_NAME: &str = "ticket_hmac";

impl Tickets {
    pub fn new() -> Result<Tickets, getrandom::Error> {
        let mut secret = [0u8; 32];
        getrandom::fill(&mut secret)?;
        Ok(Tickets { secret })
    }

    /// The secret as stored (hex).
    pub fn secret_hex(&self) -> String {
        hex(&self.secret)
    }

    /// Tickets under a stored secret; `None` when the text is not 64 hex digits.
    pub fn from_hex(text: &str) -> Option<Tickets> {
        if text.len() != 64 || !text.is_ascii() {
            return None;
        }
        let mut secret = [0u8; 32];
        for (byte, pair) in secret.iter_mut().zip(text.as_bytes().chunks(2)) {
            *byte = u8::from_str_radix(std::str::from_utf8(pair).ok()?, 16).ok()?;
        }
        Some(Tickets { secret })
    }

    /// `<key id>.<expiry, Unix s>.<signature>`; `key_id` is `open` in the open mode.
    pub fn issue(&self, key_id: &str, study: Uuid, now_s: u64) -> (String, u64) {
        let expires = now_s + LIFETIME_S;
        let mac = self.sign(key_id, study, expires);
        (format!("{key_id}.{expires}.{mac}"), expires)
    }

    /// The key id of a valid, unexpired ticket for `study`.
    pub fn verify<'a>(&self, ticket: &'a str, study: Uuid, now_s: u64) -> Option<&'a str> {
        let mut parts = ticket.splitn(3, '.');
        let (key_id, expires, mac) = (parts.next()?, parts.next()?, parts.next()?);
        let expires: u64 = expires.parse().ok()?;
        let genuine = constant_time_eq(&self.sign(key_id, study, expires), mac);
        (genuine && now_s <= expires).then_some(key_id)
    }

    fn sign(&self, key_id: &str, study: Uuid, expires: u64) -> String {
        let message = format!("metrodyn-ticket|{key_id}|{study}|{expires}");
        hex(&hmac_sha256(&self.secret, message.as_bytes()))
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// HMAC (RFC 2104) over SHA-256, with a key shorter than the block.
fn hmac_sha256(key: &[u8; 32], message: &[u8]) -> [u8; 32] {
    let mut padded = [0u8; BLOCK];
    padded[..key.len()].copy_from_slice(key);
    let pad = |byte: u8| padded.map(|k| k ^ byte);
    let inner = Sha256::new()
        .chain_update(pad(0x36))
        .chain_update(message)
        .finalize();
    Sha256::new()
        .chain_update(pad(0x5c))
        .chain_update(inner)
        .finalize()
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hmac_matches_rfc_4231_test_case_1() {
        // RFC 4231 case 1 uses a 20-byte key of 0x0b; padded to 32 bytes with zeros the
        // HMAC is the same (keys are zero-padded to the block anyway).
        let mut key = [0u8; 32];
        key[..20].copy_from_slice(&[0x0b; 20]);
        let mac = hex(&hmac_sha256(&key, b"Hi There"));
        assert_eq!(
            mac,
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"
        );
    }

    #[test]
    fn a_ticket_opens_its_study_until_it_expires_and_nothing_else() {
        let tickets = Tickets::new().unwrap();
        let (study, other) = (Uuid::now_v7(), Uuid::now_v7());
        let (ticket, expires) = tickets.issue("0123456789abcdef", study, 1000);
        assert_eq!(
            tickets.verify(&ticket, study, 1000),
            Some("0123456789abcdef")
        );
        assert_eq!(
            tickets.verify(&ticket, study, expires),
            Some("0123456789abcdef")
        );
        assert_eq!(tickets.verify(&ticket, study, expires + 1), None);
        assert_eq!(tickets.verify(&ticket, other, 1000), None);
        let forged = ticket.replacen("0123456789abcdef", "fedcba9876543210", 1);
        assert_eq!(tickets.verify(&forged, study, 1000), None);
        let longer = ticket.replacen(&format!(".{expires}."), &format!(".{}.", expires + 999), 1);
        assert_eq!(tickets.verify(&longer, study, 1000), None);
        assert_eq!(Tickets::new().unwrap().verify(&ticket, study, 1000), None);
    }

    #[test]
    fn a_stored_secret_signs_the_same_tickets() {
        let tickets = Tickets::new().unwrap();
        let again = Tickets::from_hex(&tickets.secret_hex()).expect("64 hex digits");
        let study = Uuid::now_v7();
        let (ticket, _) = tickets.issue("0123456789abcdef", study, 1000);
        assert_eq!(again.verify(&ticket, study, 1000), Some("0123456789abcdef"));
        assert!(Tickets::from_hex("zz").is_none());
        assert!(Tickets::from_hex(&"é".repeat(32)).is_none());
    }
}
