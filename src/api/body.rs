//! Reading a JSON request body: `application/json` only, and every key of every object once.
//!
//! The media type is checked because a `text/plain` or form POST is a "simple" cross-origin
//! request that a browser sends from any page without a CORS preflight: refusing it (415)
//! means no other web page can submit studies through a visitor's browser. Duplicate keys are
//! refused (400, naming the key) by [`crate::sim::study::strict`], as the command line refuses them.
//! A study's body is read once by [`strict_json`]: the API takes its `notify` off the value
//! and hands the rest to [`crate::sim::study::parse_study_value`].

use axum::http::{HeaderMap, header};
use serde_json::Value;

use crate::http::problem::ApiError;
use crate::sim::study::strict;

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
    strict::parse(body).map_err(|e| ApiError::from_input(e.into()))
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
        return Err(ApiError::BadParameter {
            field: String::new(),
            reason: "the body must be a JSON object".into(),
        });
    }
    serde_path_to_error::deserialize(value).map_err(|e| ApiError::BadParameter {
        field: e.path().to_string(),
        reason: e.inner().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
