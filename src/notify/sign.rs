//! The Standard Webhooks convention (<https://www.standardwebhooks.com/>): the secret, the
//! signature of an attempt, and the body of an event.

use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;

use crate::store::webhooks::DueDelivery;

const SECRET_PREFIX: &str = "whsec_";
/// Bytes of a signing key (the convention asks for 24 to 64).
const SECRET_BYTES: usize = 32;

/// A fresh secret: `whsec_` + base64 of random bytes from the operating system.
pub fn new_secret() -> String {
    let mut key = [0u8; SECRET_BYTES];
    getrandom::fill(&mut key).expect("the operating system gives random bytes");
    format!("{SECRET_PREFIX}{}", STANDARD.encode(key))
}

/// `v1,` + base64 of HMAC-SHA256 over `id.timestamp.body`, keyed with the secret's bytes;
/// `None` if the stored secret is not one (a hand-edited row).
pub fn signature(secret: &str, id: &str, timestamp: i64, body: &str) -> Option<String> {
    let key = STANDARD.decode(secret.strip_prefix(SECRET_PREFIX)?).ok()?;
    let mut mac = Hmac::<Sha256>::new_from_slice(&key).ok()?;
    mac.update(format!("{id}.{timestamp}.{body}").as_bytes());
    Some(format!(
        "v1,{}",
        STANDARD.encode(mac.finalize().into_bytes())
    ))
}

/// The body of an event: the same text on every attempt (only the timestamp header and the
/// signature change), built from what the outbox stored.
pub fn body(d: &DueDelivery) -> String {
    let study = format!("/v1/studies/{}", d.study_id);
    let status = d.event_type.strip_prefix("study.").unwrap_or(&d.event_type);
    let status = if status == "progress" {
        "running"
    } else {
        status
    };
    let mut links = serde_json::json!({
        "self": study,
        "deliveries": format!("{study}/deliveries"),
    });
    if status == "succeeded" {
        links["results"] = format!("{study}/results").into();
        links["report"] = format!("{study}/report").into();
    }
    serde_json::json!({
        "type": d.event_type,
        "timestamp": d.created_at,
        "data": {
            "id": d.study_id,
            "status": status,
            "progress": {"pieces_done": d.pieces_done, "pieces_total": d.pieces_total},
            "links": links,
        },
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_signature_is_the_conventions_test_vector() {
        // The example of the Standard Webhooks libraries' own tests.
        let sig = signature(
            "whsec_MfKQ9r8GKYqrTwjUPD8ILPZIo2LaLaSw",
            "msg_p5jXN8AQM9LWM0D4loKWxJek",
            1614265330,
            r#"{"test": 2432232314}"#,
        );
        assert_eq!(
            sig.as_deref(),
            Some("v1,g0hM9SsE+OTPJTGt/tmIKtSyZlE3uFJELVlNIOLJ1OE=")
        );
        assert_eq!(signature("nope", "a", 1, ""), None);
    }

    #[test]
    fn secrets_are_fresh_and_of_the_conventions_form() {
        let (a, b) = (new_secret(), new_secret());
        assert_ne!(a, b);
        let key = STANDARD.decode(a.strip_prefix("whsec_").unwrap()).unwrap();
        assert_eq!(key.len(), SECRET_BYTES);
    }
}
