//! Conditional reads of an ended study's figures (RFC 9110 §8.8.3, §13.1.2): results, power
//! curve, plots and report page carry a strong `ETag` and `Cache-Control`, and a request whose
//! `If-None-Match` names the current tag is answered `304 Not Modified` with no body.
//!
//! Once a study has ended its figures are stored and never change, so a dashboard that
//! refreshes every few seconds revalidates for the price of one header. While it runs they
//! change with every piece: those answers say `no-store` and carry no tag. The handler marks
//! an answer as an ended study's by [`ended`]; this layer computes the tag from the bytes it
//! is about to send (and their media type, so the JSON and the CSV of one study differ).

use axum::body::{Body, to_bytes};
use axum::extract::Request;
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::Response;
use sha2::{Digest, Sha256};
use utoipa::IntoParams;

/// What an ended study's figure says of caching: any cache may keep it for this caller
/// (`private`: reads are per tenant) but must ask again before using it (`no-cache`), which a
/// matching tag answers with an empty 304.
pub const ENDED: &str = "private, no-cache";
/// A running study's figures change with every piece saved.
pub const RUNNING: &str = "no-store";

/// The conditional-request header of the cacheable routes (for the OpenAPI document).
#[derive(IntoParams)]
#[into_params(parameter_in = Header)]
#[allow(dead_code)]
pub struct Conditional {
    /// The `ETag` of an earlier answer: if it is still current, the answer is 304 with no body.
    #[param(
        rename = "If-None-Match",
        example = "\"5d41402abc4b2a76b9719d911017c592\""
    )]
    if_none_match: Option<String>,
}

/// Marks `response` as a figure of an ended study, whose bytes will not change.
pub fn ended(mut response: Response) -> Response {
    response.extensions_mut().insert(Ended);
    response
}

#[derive(Clone, Copy)]
struct Ended;

/// The layer of the cacheable routes.
pub async fn conditional(request: Request, next: Next) -> Response {
    let asked = request.headers().get(header::IF_NONE_MATCH).cloned();
    let mut response = next.run(request).await;
    if response.status() != StatusCode::OK {
        return response;
    }
    let headers = response.headers_mut();
    headers.insert(header::VARY, HeaderValue::from_static("Accept"));
    if response.extensions().get::<Ended>().is_none() {
        let headers = response.headers_mut();
        headers.insert(header::CACHE_CONTROL, HeaderValue::from_static(RUNNING));
        return response;
    }
    let (mut parts, body) = response.into_parts();
    // The body is a stored figure already held in memory: reading it whole costs nothing new.
    let Ok(bytes) = to_bytes(body, usize::MAX).await else {
        return Response::from_parts(parts, Body::empty());
    };
    let tag = entity_tag(&parts.headers, &bytes);
    parts.headers.insert(header::ETAG, tag.clone());
    let cache = HeaderValue::from_static(ENDED);
    parts.headers.insert(header::CACHE_CONTROL, cache);
    if asked.as_ref().is_some_and(|asked| matches(asked, &tag)) {
        parts.status = StatusCode::NOT_MODIFIED;
        for gone in [
            header::CONTENT_TYPE,
            header::CONTENT_LENGTH,
            header::CONTENT_DISPOSITION,
        ] {
            parts.headers.remove(gone);
        }
        return Response::from_parts(parts, Body::empty());
    }
    Response::from_parts(parts, Body::from(bytes))
}

/// A strong tag: the first 128 bits of SHA-256 over the media type and the bytes.
fn entity_tag(headers: &HeaderMap, body: &[u8]) -> HeaderValue {
    let mut hash = Sha256::new();
    if let Some(media) = headers.get(header::CONTENT_TYPE) {
        hash.update(media.as_bytes());
    }
    hash.update([0]);
    hash.update(body);
    let hex: String = hash.finalize()[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    HeaderValue::from_str(&format!("\"{hex}\"")).expect("hex digits are a header value")
}

/// Whether `If-None-Match` names `tag`: `*`, or a list of tags compared weakly (RFC 9110
/// §13.1.2: `W/"x"` matches `"x"`).
fn matches(asked: &HeaderValue, tag: &HeaderValue) -> bool {
    let (Ok(asked), Ok(tag)) = (asked.to_str(), tag.to_str()) else {
        return false;
    };
    asked.trim() == "*"
        || asked
            .split(',')
            .map(|t| t.trim().trim_start_matches("W/"))
            .any(|t| t == tag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tag_matches_itself_in_a_list_weakly_or_as_a_star() {
        let tag = HeaderValue::from_static("\"ab12\"");
        for asked in [
            "\"ab12\"",
            "\"x\", \"ab12\"",
            "W/\"ab12\"",
            "*",
            " \"ab12\" ",
        ] {
            assert!(
                matches(&HeaderValue::from_str(asked).unwrap(), &tag),
                "{asked}"
            );
        }
        for asked in ["\"ab1\"", "ab12", "\"AB12\"", ""] {
            assert!(
                !matches(&HeaderValue::from_str(asked).unwrap(), &tag),
                "{asked}"
            );
        }
    }

    #[test]
    fn the_tag_depends_on_the_media_type_and_the_bytes() {
        let typed = |media: &'static str| {
            let mut h = HeaderMap::new();
            h.insert(header::CONTENT_TYPE, HeaderValue::from_static(media));
            h
        };
        let json = entity_tag(&typed("application/json"), b"{}");
        assert_eq!(json, entity_tag(&typed("application/json"), b"{}"));
        assert_ne!(json, entity_tag(&typed("text/csv"), b"{}"));
        assert_ne!(json, entity_tag(&typed("application/json"), b"{ }"));
        assert_eq!(json.to_str().unwrap().len(), 34);
    }
}
