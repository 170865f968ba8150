//! Security headers on every response, and a bound on the length of request targets.
//!
//! `X-Content-Type-Options: nosniff` goes on everything, so a browser never reads a JSON or
//! CSV answer as HTML. Every HTML and SVG answer carries a Content-Security-Policy: the
//! report and the plots need no script and nothing from elsewhere (their styles are inline),
//! Swagger UI loads its own scripts and styles from `/docs`. A route that sets its own
//! policy (the dashboard's) keeps it.

use axum::extract::Request;
use axum::http::{HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::http::problem::ApiError;

/// The report and the plots: inline styles and `data:` images, nothing else.
pub const DOCUMENT_CSP: &str = "default-src 'none'; style-src 'unsafe-inline'; img-src data:; \
     base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// Swagger UI: its scripts and styles from `/docs` (its components set inline styles and
/// its icons are `data:` images), and requests to this service only.
pub const DOCS_CSP: &str = "default-src 'none'; script-src 'self'; \
     style-src 'self' 'unsafe-inline'; img-src 'self' data:; font-src 'self' data:; \
     connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// Longest path and query accepted, bytes: ids are 36 characters, so a longer target is
/// an error rather than something to look up. (hyper refuses targets over 64 KiB itself.)
pub const MAX_TARGET_BYTES: usize = 8 * 1024;

/// Outermost middleware: refuse over-long targets, then add the security headers.
pub async fn secure(request: Request, next: Next) -> Response {
    let target = request
        .uri()
        .path_and_query()
        .map_or(0, |t| t.as_str().len());
    let docs = request.uri().path().starts_with("/docs");
    let mut response = if target > MAX_TARGET_BYTES {
        ApiError::UriTooLong {
            length: target,
            limit: MAX_TARGET_BYTES,
        }
        .into_response()
    } else {
        next.run(request).await
    };
    let headers = response.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    let document = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|t| t.starts_with("text/html") || t.starts_with("image/svg+xml"));
    if document && !headers.contains_key(header::CONTENT_SECURITY_POLICY) {
        let policy = if docs { DOCS_CSP } else { DOCUMENT_CSP };
        headers.insert(
            header::CONTENT_SECURITY_POLICY,
            HeaderValue::from_static(policy),
        );
    }
    response
}
