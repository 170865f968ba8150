//! The dashboard at `/`: a page of plain HTML, CSS and JavaScript that lists studies, follows
//! their progress and submits new ones through the public API.
//!
//! The assets are compiled into the binary so that the service stays one file that works
//! offline. They are HTML routes for people, not part of the API, so they stay out of the
//! OpenAPI document. A strict Content-Security-Policy makes the browser refuse anything
//! not served here (a CDN script, an inline script), which keeps the page self-contained
//! by construction rather than by review.

use std::sync::LazyLock;

use axum::Router;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

use super::AppState;
use crate::report;
use crate::sim::parse_study;

const INDEX_HTML: &str = include_str!("../../assets/dashboard/index.html");
const APP_CSS: &str = include_str!("../../assets/dashboard/app.css");
const APP_JS: &str = include_str!("../../assets/dashboard/app.js");
/// The control-law editor of the form and the study view; they share app.js's scope.
const LAWS_JS: &str = include_str!("../../assets/dashboard/laws.js");
const VIEW_JS: &str = include_str!("../../assets/dashboard/view.js");
/// Browsers ask for `/favicon.ico` on every page (the reports too); a 404 there would be a
/// console error on each of them.
const FAVICON_SVG: &str = include_str!("../../assets/dashboard/favicon.svg");

/// The page with the charts of a plain study's report (the paper's study stands for every
/// plain one) written into the study view's `data-charts`: the view shows what the report
/// shows, and a chart added to the report appears there without a change to the script.
static PAGE: LazyLock<String> = LazyLock::new(|| {
    let plain = parse_study(b"{}").expect("the paper's study is valid");
    let charts = report::applicable(plain.request()).join(" ");
    INDEX_HTML.replacen("data-charts=\"\"", &format!("data-charts=\"{charts}\""), 1)
});

/// `data:` images are only the inline SVG icons of the stylesheet.
const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; \
                   connect-src 'self'; form-action 'self'; base-uri 'none'; frame-ancestors 'none'";

/// The dashboard's routes, to be merged into the application router.
pub fn routes() -> Router<AppState> {
    Router::new()
        .route("/", get(index))
        .route("/assets/app.css", get(css))
        .route("/assets/app.js", get(js))
        .route("/assets/laws.js", get(laws_js))
        .route("/assets/view.js", get(view_js))
        .route("/favicon.ico", get(favicon))
}

async fn index() -> Response {
    let mut response = asset("text/html; charset=utf-8", &PAGE);
    response.headers_mut().insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    response
}

async fn css() -> Response {
    asset("text/css; charset=utf-8", APP_CSS)
}

async fn js() -> Response {
    asset("text/javascript; charset=utf-8", APP_JS)
}

async fn laws_js() -> Response {
    asset("text/javascript; charset=utf-8", LAWS_JS)
}

async fn view_js() -> Response {
    asset("text/javascript; charset=utf-8", VIEW_JS)
}

async fn favicon() -> Response {
    asset("image/svg+xml", FAVICON_SVG)
}

/// `no-cache` (revalidate every time) because the assets change with the binary and carry no
/// version in their names; they are small enough that refetching costs nothing.
fn asset(content_type: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every local asset the page names is one this module serves.
    #[test]
    fn the_page_links_only_served_assets() {
        for needle in [
            "href=\"/assets/app.css\"",
            "src=\"/assets/laws.js\"",
            "src=\"/assets/view.js\"",
            "src=\"/assets/app.js\"",
        ] {
            assert!(INDEX_HTML.contains(needle), "index.html lacks {needle}");
        }
    }

    /// Nothing from the internet: the page must work on a machine without it.
    #[test]
    fn no_asset_refers_to_another_host() {
        for (name, text) in [
            ("index.html", INDEX_HTML),
            ("app.css", APP_CSS),
            ("app.js", APP_JS),
            ("laws.js", LAWS_JS),
            ("view.js", VIEW_JS),
        ] {
            for scheme in ["http://", "https://", "//cdn"] {
                assert!(!text.contains(scheme), "{name} refers to {scheme}…");
            }
        }
    }

    /// The study view is told charts the plot route serves, the indicator charts among them
    /// (that they are the report's own, the browser test compares with a report).
    #[test]
    fn the_page_names_the_charts_of_a_plain_report() {
        let charts = PAGE
            .split("data-charts=\"")
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .expect("the page has a data-charts attribute");
        let names: Vec<&str> = charts.split(' ').collect();
        assert!(
            names.contains(&"smoothness") && names.contains(&"power"),
            "{names:?}"
        );
        let known = report::all_plot_names();
        assert!(names.iter().all(|n| known.contains(n)), "{names:?}");
    }
}
