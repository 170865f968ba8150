//! The route charts ([`super::route_plots`]) drawn as SVG: two panels over one distance axis
//! (speed above and harvested power below, or the continuous comfort above each pivot), the
//! legend in its own panel at the right, as the other charts. Every curve is one solid line in
//! a colour of its own (a dashed curve would be many short paths, and the variants' speeds lie
//! on one another: the colours tell them apart); each station is a thin grey vertical line
//! across both panels; the comfort classes' bands are pale fills behind the lines, named at
//! the panel's right edge.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::draw::{PALETTE, WIDTH};
use super::plots::short;
use super::route_plots::{Panel, RouteChart};
use crate::sim::indicators::ComfortBand;

/// Taller than the other charts: two panels share it.
pub const ROUTE_HEIGHT: u32 = 620;
const FONT: &str = "sans-serif";
const LEGEND_WIDTH: u32 = 215;
/// The colour of the stations' marks, kept for them (darker than the grid).
pub const STATION: RGBColor = RGBColor(64, 64, 64);

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The fills of the comfort classes' bands, from very comfortable (green) to very
/// uncomfortable (red), pale enough that every line stays legible over them.
const BAND_FILL: [RGBColor; 5] = [
    RGBColor(226, 242, 226),
    RGBColor(238, 246, 218),
    RGBColor(252, 246, 214),
    RGBColor(252, 230, 210),
    RGBColor(248, 214, 214),
];

/// A route chart drawn into `out` (an SVG document; `draw_design::chart_svg` calls it).
pub fn draw(out: &mut String, chart: &RouteChart) -> Result<(), String> {
    let root = SVGBackend::with_string(out, (WIDTH, ROUTE_HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let titled = root.titled(&chart.title, (FONT, 18)).map_err(text)?;
    let (charts, legend_area) = titled.split_horizontally(WIDTH - LEGEND_WIDTH);
    let (top, bottom) = charts.split_vertically((ROUTE_HEIGHT - 30) / 2);
    // A curve's colour follows its label, so a variant has one colour in both panels.
    let labels: Vec<&str> = chart
        .upper
        .series
        .iter()
        .map(|s| s.label.as_str())
        .collect();
    let colour = |label: &str| {
        let i = labels.iter().position(|l| *l == label).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    };
    panel(&top, chart, &chart.upper, &colour, "")?;
    panel(&bottom, chart, &chart.lower, &colour, &chart.x_label)?;
    legend(&legend_area, &labels, &colour, &chart.bands)?;
    root.present().map_err(text)
}

/// One panel: its axes, the bands, the stations, its curves; what it says when it has none.
fn panel(
    area: &Area,
    chart: &RouteChart,
    panel: &Panel,
    colour: &dyn Fn(&str) -> RGBColor,
    x_label: &str,
) -> Result<(), String> {
    let x = 0.0..chart.distance_m.max(1.0);
    let y = y_range(panel, &chart.bands);
    let mut plot = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y.clone())
        .map_err(text)?;
    // The bands' fills first, so that the grid shows over them, their names over the grid.
    let edge = (chart.distance_m.max(1.0), y.end);
    band_fills(&mut plot, &chart.bands, edge)?;
    plot.configure_mesh()
        .x_desc(x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|v| short(*v))
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(text)?;
    band_names(&mut plot, &chart.bands, edge)?;
    let number = TextStyle::from((FONT, 11))
        .color(&STATION)
        .pos(Pos::new(HPos::Left, VPos::Top));
    for (k, &s) in chart.stations_m.iter().enumerate() {
        let mark = [(s, y.start), (s, y.end)];
        plot.draw_series(LineSeries::new(mark, STATION.stroke_width(1)))
            .map_err(text)?;
        // Numbered in the upper panel, just right of the mark.
        if x_label.is_empty() {
            let label = EmptyElement::at((s, y.end))
                + Text::new(format!("{}", k + 1), (3, 2), number.clone());
            plot.draw_series(std::iter::once(label)).map_err(text)?;
        }
    }
    for series in &panel.series {
        let style = colour(&series.label).stroke_width(2);
        plot.draw_series(LineSeries::new(series.points.iter().copied(), style))
            .map_err(text)?;
    }
    if panel.series.is_empty() {
        let (w, h) = area.dim_in_pixel();
        let style = TextStyle::from((FONT, 14)).pos(Pos::new(HPos::Center, VPos::Center));
        area.draw_text(&panel.none, &style, (w as i32 / 2, h as i32 / 2))
            .map_err(text)?;
    }
    Ok(())
}

type Plot<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The bands the axis reaches (up to `y_end`), each with its fill.
fn reached(bands: &[ComfortBand], y_end: f64) -> impl Iterator<Item = (&ComfortBand, RGBColor)> {
    bands
        .iter()
        .zip(BAND_FILL)
        .take_while(move |(band, _)| band.from_m_s2 < y_end)
}

/// Each band the axis reaches, a fill across the panel from its lower bound to its upper (or
/// the axis's top).
fn band_fills(
    plot: &mut Plot,
    bands: &[ComfortBand],
    (x_end, y_end): (f64, f64),
) -> Result<(), String> {
    for (band, fill) in reached(bands, y_end) {
        let area = [(0.0, band.from_m_s2), (x_end, band.to_m_s2.min(y_end))];
        plot.draw_series(std::iter::once(Rectangle::new(area, fill.filled())))
            .map_err(text)?;
    }
    Ok(())
}

/// Each band the axis reaches, its class named at the panel's right edge, just above its lower
/// bound.
fn band_names(
    plot: &mut Plot,
    bands: &[ComfortBand],
    (x_end, y_end): (f64, f64),
) -> Result<(), String> {
    let name = TextStyle::from((FONT, 11))
        .color(&STATION)
        .pos(Pos::new(HPos::Right, VPos::Bottom));
    for (band, _) in reached(bands, y_end) {
        let label = EmptyElement::at((x_end, band.from_m_s2))
            + Text::new(band.class, (-4, -2), name.clone());
        plot.draw_series(std::iter::once(label)).map_err(text)?;
    }
    Ok(())
}

/// From zero (speeds, powers and r.m.s. values are magnitudes) to the highest value and 15 %,
/// and with bands at least to the top of the band that value is in, so that a reader sees
/// where the next class begins.
fn y_range(panel: &Panel, bands: &[ComfortBand]) -> Range<f64> {
    let hi = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let band_top = bands
        .iter()
        .find(|b| hi < b.to_m_s2)
        .filter(|b| b.to_m_s2.is_finite())
        .map_or(0.0, |b| (b.to_m_s2 * 1.05).min(hi * 1.5));
    let top = (hi * 1.15).max(band_top);
    0.0..if top > 0.0 { top } else { 1.0 }
}

/// One row per curve, one for the stations' marks, and one per band with its bounds.
fn legend(
    area: &Area,
    labels: &[&str],
    colour: &dyn Fn(&str) -> RGBColor,
    bands: &[ComfortBand],
) -> Result<(), String> {
    let style = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Left, VPos::Center));
    let rows = labels
        .iter()
        .map(|l| (l.to_string(), colour(l), 2))
        .chain(std::iter::once((
            "stations (numbered)".to_string(),
            STATION,
            1,
        )));
    let mut y = 24;
    for (label, c, width) in rows {
        area.draw(&PathElement::new(
            vec![(4, y), (24, y)],
            c.stroke_width(width),
        ))
        .map_err(text)?;
        area.draw_text(&label, &style, (30, y)).map_err(text)?;
        y += 17;
    }
    if bands.is_empty() {
        return Ok(());
    }
    area.draw_text("N_MV's class at 6·C_Cz, m/s²:", &style, (4, y + 8))
        .map_err(text)?;
    for (band, fill) in bands.iter().zip(BAND_FILL) {
        y += 17;
        let swatch = Rectangle::new([(4, y + 2), (24, y + 14)], fill.filled());
        area.draw(&swatch).map_err(text)?;
        area.draw_text(&band_words(band), &style, (30, y + 8))
            .map_err(text)?;
    }
    Ok(())
}

/// A band in the legend: its class and its bounds of C_Cz to three decimals.
fn band_words(band: &ComfortBand) -> String {
    let (from, to, class) = (band.from_m_s2, band.to_m_s2, band.class);
    if from <= 0.0 {
        format!("{class}, < {to:.3}")
    } else if to.is_finite() {
        format!("{class}, {from:.3}–{to:.3}")
    } else {
        format!("{class}, ≥ {from:.3}")
    }
}
