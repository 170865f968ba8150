//! The report page's section on a route study (docs/routes.md): the trip of each piece (its
//! times, length, energy per trip and per day, mean power), each interstation's run with its
//! indicators checked against their limits, and the charts along the line (speed and power,
//! continuous comfort). Every load case's
//! pieces are listed, the rest of the page being the first case's.

use std::collections::BTreeMap;

use super::design_plots::Chart;
use super::draw::DrawError;
use super::draw_design::figure;
use super::markup::{Cell, opt_num, table};
use super::route_plots::{comfort_chart, label, route_chart};
use crate::sim::indicators::Checked;
use crate::sim::piece::result::RouteDetails;
use crate::sim::{PieceResult, StudyResult};

/// The section's body, or `None` for a study without a route's pieces.
pub fn route(result: &StudyResult) -> Result<Option<String>, DrawError> {
    let pieces: Vec<(&PieceResult, &RouteDetails)> = result
        .pieces
        .iter()
        .filter_map(|p| Some((p, p.details.route.as_ref()?)))
        .collect();
    if pieces.is_empty() {
        return Ok(None);
    }
    let drawn = figure("route", &Chart::Route(route_chart(result)))?
        + &figure("route-comfort", &Chart::Route(comfort_chart(result)))?;
    Ok(Some(format!(
        "<p>The trip of each piece: from the first departure to the last arrival \
         (<code>trip_s</code>, dwells included), the time the car moves, the line's length, \
         the energy the absorbers harvest over one trip and over a day of \
         <code>trips_per_day</code>, and the mean harvested power while running.</p>\n{}\
         <p>Each interstation's run, measured as a record of its own: its indicators checked \
         against their limits (none for a stretch under 1024 samples, a controlled or a \
         nonlinear car).</p>\n{}{drawn}",
        trips(&pieces),
        interstations(&pieces),
    )))
}

/// A piece's row header: its variant, and its load case if any.
fn who(piece: &PieceResult) -> String {
    label(piece, true)
}

fn trips(pieces: &[(&PieceResult, &RouteDetails)]) -> String {
    let rows: Vec<Vec<Cell>> = pieces
        .iter()
        .map(|(p, r)| {
            vec![
                Cell::plain(who(p)),
                Cell::plain(opt_num(Some(r.trip_s))),
                Cell::plain(opt_num(Some(r.running_s))),
                Cell::plain(opt_num(Some(r.distance_m))),
                Cell::plain(opt_num(r.energy_harvested_wh)),
                Cell::plain(opt_num(r.energy_per_day_kwh)),
                Cell::plain(opt_num(r.mean_power_running_w)),
            ]
        })
        .collect();
    let header = [
        "piece",
        "trip_s, s",
        "running_s, s",
        "distance_m, m",
        "energy per trip, Wh",
        "energy per day, kWh",
        "mean power running, W",
    ]
    .map(String::from);
    table(Some("route-trip"), &header, &rows)
}

/// The limits checked over a stretch, in words: how many pass, and each that fails with its
/// value and limit; `–` where there are none.
fn checks(indicators: Option<&BTreeMap<String, Checked>>) -> (String, bool) {
    let Some(map) = indicators else {
        return ("–".to_string(), false);
    };
    let checked: Vec<(&String, &Checked)> = map.iter().filter(|(_, c)| c.pass.is_some()).collect();
    let failed: Vec<String> = checked
        .iter()
        .filter(|(_, c)| c.pass == Some(false))
        .map(|(name, c)| {
            format!(
                "{name} {} > {} {}",
                opt_num(Some(c.value)),
                opt_num(c.limit),
                c.unit
            )
        })
        .collect();
    match failed.is_empty() {
        true => (format!("all {} pass", checked.len()), false),
        false => (format!("fails: {}", failed.join("; ")), true),
    }
}

fn interstations(pieces: &[(&PieceResult, &RouteDetails)]) -> String {
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    for (p, r) in pieces {
        for stretch in &r.interstations {
            let (words, failed) = checks(stretch.indicators.as_ref());
            let verdict = Cell::plain(words);
            rows.push(vec![
                Cell::plain(who(p)),
                Cell::plain(opt_num(Some(stretch.from_m))),
                Cell::plain(opt_num(Some(stretch.to_m))),
                Cell::plain(opt_num(Some(stretch.run_s))),
                Cell::plain(opt_num(Some(stretch.distance_m))),
                Cell::plain(opt_num(stretch.energy_harvested_wh)),
                if failed {
                    verdict.class("fail")
                } else {
                    verdict
                },
            ]);
        }
    }
    let header = [
        "piece",
        "from_m, m",
        "to_m, m",
        "run_s, s",
        "distance_m, m",
        "energy, Wh",
        "limits",
    ]
    .map(String::from);
    table(Some("route-interstations"), &header, &rows)
}
