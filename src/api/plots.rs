//! Plots (SVG) and the HTML report of a study, drawn from the pieces saved so far: a running
//! study shows what it has; a final study's report page is stored once ([`crate::derived`]).
//!
//! The handlers only load the study and hand it to [`crate::report`]; drawing a few charts
//! takes milliseconds, so it stays on the request's task.

use axum::Extension;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};
use utoipa::{IntoParams, IntoResponses};
use uuid::Uuid;

use super::reports::served;
use super::studies::{StudyPath, find_progress, not_found, parse_study_id, query_error};
use super::{AppState, caching};
use crate::auth::Caller;
use crate::derived::Figure;
use crate::http::problem::{ApiError, Problem, StudyErrors};
use crate::http::resource::stored_study;
use crate::report::{self, ChartQuery, PlotError, all_plot_names};
use crate::sim::StudyRequest;
use crate::sim::car::variant::NAME_PATTERN;
use crate::sim::car::vehicle::Variant;
use crate::sim::study::SPEED_RANGE_KMH;
use crate::store::DerivedPart;

const SVG: &str = "image/svg+xml";
const HTML: &str = "text/html; charset=utf-8";

/// The path of a plot: the study and the chart's file name.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Path)]
pub struct PlotPath {
    /// Study id (UUID v7, as `POST /v1/studies` answered).
    #[param(example = "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b")]
    pub id: String,
    /// The chart, `NAME.svg`. Plain studies: each indicator group against speed (both
    /// variants, the limit as a line), the floor-acceleration PSD or the track PSD. Plain
    /// studies of several variants and sweeps: `trade-off` (the harvested power against a ride
    /// indicator at the design speed, a point per variant and case, the non-dominated ones
    /// joined). Plain studies by the time method with a record of 5 s or more: `comfort` (the
    /// continuous comfort C_Cz(t) above pivot 1 of each variant at the design speed). Plain
    /// studies of a nonlinear car (docs/nonlinear.md): with a `contact`, `contact-forces` (the
    /// contact force of the leading wheelset's wheels against time, each variant, at the design
    /// speed; zero is off the rail); with bump stops, `stops` (the stroke of the central and
    /// the axle-box sets against time with the clearances each way). Plain route studies
    /// (docs/routes.md): `route` (the mean speed and the harvested power along the line, a
    /// line per variant and load case, the stations marked) and `route-comfort` (the
    /// continuous comfort along the line above each pivot, over the bands of EN 12299's
    /// comfort classes of N_MV at 6·C_Cz). Sweeps:
    /// `sweep` (an indicator against the first swept parameter, a curve per speed, the limit as
    /// a line), `heatmap` (two swept parameters; infeasible cells marked) and `track-psd`.
    /// Optimisations: `trace` (objective per evaluation, best feasible so far). Calibrations:
    /// `residuals` (relative deviation per target) and `trace`. A chart that does not apply
    /// to the study is 404, naming those that do.
    #[param(value_type = PlotFile, inline, example = "smoothness.svg")]
    pub plot: String,
}

/// The file names of the charts (for the OpenAPI document). A type rather than `schema_with`,
/// because utoipa drops `required` and the description of a `schema_with` parameter, and a
/// path parameter must be required.
pub struct PlotFile;

impl utoipa::PartialSchema for PlotFile {
    fn schema() -> RefOr<Schema> {
        let files: Vec<String> = all_plot_names()
            .iter()
            .map(|n| format!("{n}.svg"))
            .collect();
        ObjectBuilder::new()
            .schema_type(Type::String)
            .enum_values(Some(files))
            .into()
    }
}

impl utoipa::ToSchema for PlotFile {}

/// A variant named in a query: a built-in one or a control law's (an input, so wider than
/// the closed enum an answer's `variant` keeps).
pub struct VariantName;

impl utoipa::PartialSchema for VariantName {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .schema_type(Type::String)
            .description(Some(
                "A suspension variant: `spring`, `electromechanical`, or the name of one of \
                 the study's `control_laws` (`[a-z0-9-]{1,32}`).",
            ))
            .pattern(Some(NAME_PATTERN))
            .examples(["electromechanical"])
            .into()
    }
}

impl utoipa::ToSchema for VariantName {}

/// Query of the plot route.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct PlotParams {
    /// Speed, km/h, of the spectra charts (`floor-psd`, `track-psd`), of the `heatmap` and of
    /// the `sweep` chart of a sweep over several parameters: one of the study's speeds with
    /// results (default the highest; another speed is 404). Of the `trade-off`, `comfort`,
    /// `contact-forces` and `stops` charts likewise, their default the design speed (or the studied speed nearest it, the
    /// higher of two as near). The other charts ignore it.
    #[param(minimum = 1, maximum = 400, example = 80)]
    pub speed_kmh: Option<f64>,
    /// The indicator of the `sweep` and `heatmap` charts (default: the harvested power
    /// `power_total` when the electromechanical variant is studied, else `C1`); one the
    /// study's variants report. The ride of the `trade-off` chart (default `en12299_awz1`;
    /// `C1`, `C2`, the Sperling, ISO 2631 and EN 12299 terms, `zdd1`, `zdd2`). The other charts
    /// ignore it.
    #[param(example = "C1")]
    pub indicator: Option<String>,
    /// The variant of the `heatmap` (default electromechanical when studied): `spring`,
    /// `electromechanical`, or the name of one of the study's `control_laws`; the other
    /// charts ignore it (a law's name the study does not declare is refused by every chart).
    #[param(value_type = Option<VariantName>, inline, example = "electromechanical")]
    pub variant: Option<String>,
    /// The swept path along x of the `sweep` chart (default the first swept); the other
    /// charts ignore it.
    #[param(example = "variants.electromechanical.k_e")]
    pub parameter: Option<String>,
    /// The load case every chart of a study that names its `load_cases` draws (default the
    /// first; docs/results.md, "Load cases"): one of its names; `tare` for a study that
    /// names none.
    #[param(example = "normal")]
    pub load_case: Option<String>,
}

/// The error answers of the plot route (for the OpenAPI document).
#[derive(IntoResponses)]
pub enum PlotErrors {
    /// `speed_kmh` is not a number or out of range, `indicator` is not an indicator of the
    /// study's variants (of the `trade-off`: not a ride indicator the study reports), `variant` is not one of the study's, `parameter` is not swept, or an
    /// unknown query parameter
    #[response(status = 400, content_type = "application/problem+json")]
    BadQuery(Problem),
    /// No such study, no such plot (the problem lists the known plots), a plot that does not
    /// apply to this study (the problem lists those that do, and says why a nonlinear car's
    /// chart does not: a linear car has no contact forces or stops), no results at `speed_kmh`
    /// (the problem lists the speeds with results), or no load case `load_case` (the problem
    /// lists the study's)
    #[response(status = 404, content_type = "application/problem+json")]
    NotFound(Problem),
    /// The study was accepted by an earlier version and no longer validates
    #[response(status = 409, content_type = "application/problem+json")]
    Stale(Problem),
}

/// One chart of a study as SVG: the paper's Figs. 4–9 and the spectra; the trade-off between
/// harvested power and ride and the continuous comfort of the variants; a nonlinear car's
/// contact forces and strokes against its bump stops; the sweep, heat map,
/// trace and residual charts of design studies.
#[utoipa::path(
    get, path = "/v1/studies/{id}/plots/{plot}", tag = "results",
    params(PlotPath, PlotParams, caching::Conditional),
    responses(
        (status = 200, description = "The chart (of the pieces done so far while the study \
            runs)", headers(("ETag" = String, description = "A strong tag of these bytes, once the study has ended (then they never change)"),
                ("Cache-Control" = String, description = "`private, no-cache` once the study has ended (revalidate with `If-None-Match`), `no-store` while it runs")), content((String = "image/svg+xml",
                example = json!("<svg width=\"760\" height=\"440\" …>…</svg>")))),
        (status = 304, description = "Not modified: `If-None-Match` names the current `ETag` of the ended study's figure (no body)",
            headers(("ETag" = String, description = "The current tag"), ("Cache-Control" = String, description = "`private, no-cache`"))),
        PlotErrors,
    )
)]
pub async fn plot(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(PlotPath { id, plot }): Path<PlotPath>,
    params: Result<Query<PlotParams>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(params) = params.map_err(query_error)?;
    check_speed(params.speed_kmh)?;
    let variant = parse_variant(params.variant.as_deref())?;
    let id = parse_study_id(&id)?;
    let name = plot.strip_suffix(".svg").unwrap_or("");
    if !all_plot_names().contains(&name) {
        // Before any read: an unknown name is 404 whatever the study.
        find_progress(&state, &caller, id).await?;
        return Err(unknown_plot(&plot));
    }
    let (request, result, ended) = match served(&state, &caller, id, DerivedPart::Results).await? {
        Figure::Live(live) => (live.study.request().clone(), live.result, false),
        stored => (stored_request(&state, id).await?, stored.result()?, true),
    };
    let query = ChartQuery {
        indicator: params.indicator,
        speed_kmh: params.speed_kmh,
        variant,
        parameter: params.parameter,
        load_case: params.load_case,
    };
    let data = report::chart(&request, &result, name, &query).map_err(|e| plot_error(&plot, e))?;
    let svg = report::chart_svg(&data).map_err(|e| ApiError::Internal(e.to_string()))?;
    let response = with_type(svg, SVG);
    Ok(if ended {
        caching::ended(response)
    } else {
        response
    })
}

/// The request of a final study (its result is stored; which charts apply depends on it).
async fn stored_request(state: &AppState, id: Uuid) -> Result<StudyRequest, ApiError> {
    let record = state.store.study(id).await?.ok_or_else(|| not_found(id))?;
    Ok(stored_study(&record)?.request().clone())
}

fn plot_error(file: &str, e: PlotError) -> ApiError {
    match e {
        PlotError::UnknownPlot(_) => unknown_plot(file),
        // A sentence that says why, and names the charts that apply.
        PlotError::NotApplicable { .. } => ApiError::NotApplicable {
            detail: e.to_string(),
            field: "plot",
        },
        // The chart at that speed is a resource that does not exist (yet).
        PlotError::NoSuchSpeed { .. } => ApiError::NotFound {
            what: format!("a chart at this speed_kmh ({e})"),
            field: "speed_kmh",
        },
        PlotError::BadIndicator { .. } | PlotError::NotARide { .. } => ApiError::BadParameter {
            field: "indicator".into(),
            reason: e.to_string(),
        },
        PlotError::BadParameter { .. } => ApiError::BadParameter {
            field: "parameter".into(),
            reason: e.to_string(),
        },
        PlotError::BadVariant(..) => ApiError::BadParameter {
            field: "variant".into(),
            reason: e.to_string(),
        },
        // As a speed without results: the chart of a case the study has not is no resource.
        PlotError::BadLoadCase(..) => ApiError::NotFound {
            what: format!("a chart of this load_case ({e})"),
            field: "load_case",
        },
    }
}

/// `spring`, `electromechanical` or a control law's name, parsed here so that a bad value
/// names its field; whether the study has it is the chart's to say.
fn parse_variant(text: Option<&str>) -> Result<Option<Variant>, ApiError> {
    let Some(text) = text else { return Ok(None) };
    Variant::parse(text)
        .map(Some)
        .map_err(|reason| ApiError::BadParameter {
            field: "variant".into(),
            reason: format!("{text:?}: {reason}"),
        })
}

/// A speed no study can have is a bad parameter for every chart, also those that ignore it.
fn check_speed(speed_kmh: Option<f64>) -> Result<(), ApiError> {
    let (lo, hi) = SPEED_RANGE_KMH;
    match speed_kmh {
        Some(v) if !(lo..=hi).contains(&v) => Err(ApiError::BadParameter {
            field: "speed_kmh".into(),
            reason: format!("{v} km/h is outside {lo}–{hi} km/h"),
        }),
        _ => Ok(()),
    }
}

fn unknown_plot(file: &str) -> ApiError {
    let known: Vec<String> = all_plot_names()
        .iter()
        .map(|n| format!("{n}.svg"))
        .collect();
    ApiError::NotFound {
        what: format!("plot {file:?} (known plots: {})", known.join(", ")),
        field: "plot",
    }
}

/// The report of a study as one self-contained HTML page.
///
/// Inputs, status (with a banner while results are partial), allowable speed, every
/// indicator against its limit (failures marked), the comparison between variants, the
/// modal tables, the flags of each piece and every plot inline. No external resource:
/// it works offline and prints with a page per section.
#[utoipa::path(
    get, path = "/v1/studies/{id}/report", tag = "results",
    params(StudyPath, caching::Conditional),
    responses(
        (status = 200, description = "The report page", headers(("ETag" = String, description = "A strong tag of these bytes, once the study has ended (then they never change)"),
                ("Cache-Control" = String, description = "`private, no-cache` once the study has ended (revalidate with `If-None-Match`), `no-store` while it runs")), content((String = "text/html",
            example = json!("<!DOCTYPE html>\n<html lang=\"en\">…</html>")))),
        (status = 304, description = "Not modified: `If-None-Match` names the current `ETag` of the ended study's figure (no body)",
            headers(("ETag" = String, description = "The current tag"), ("Cache-Control" = String, description = "`private, no-cache`"))),

        StudyErrors,
        (status = 409, description = "The study was accepted by an earlier version and no \
            longer validates", body = Problem, content_type = "application/problem+json"),
    )
)]
pub async fn report_page(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<Response, ApiError> {
    let id = parse_study_id(&id)?;
    Ok(
        match served(&state, &caller, id, DerivedPart::Report).await? {
            Figure::Stored(page) => caching::ended(with_type(page, HTML)),
            Figure::Live(live) => with_type(live.report_page()?, HTML),
        },
    )
}

fn with_type(body: String, content_type: &'static str) -> Response {
    (
        [(header::CONTENT_TYPE, HeaderValue::from_static(content_type))],
        body,
    )
        .into_response()
}
