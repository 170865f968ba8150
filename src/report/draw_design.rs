//! The heat map and the bar chart of design studies drawn as SVG (line charts are
//! [`super::draw`]'s). Same conventions: text stays `<text>`, the legend has its own panel,
//! red is kept for limits (here: the mark of an infeasible cell).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::design_plots::{Bar, BarChart, Chart, HeatCell, HeatMap};
use super::draw::{DrawError, HEIGHT, WIDTH};
use super::plots::short;

const FONT: &str = "sans-serif";
const LEGEND_WIDTH: u32 = 215;
const MARK: RGBColor = RGBColor(214, 39, 40);
const BAR: RGBColor = RGBColor(31, 119, 180);
/// Cells get their value written in when there are at most this many.
const LABELLED_CELLS: usize = 64;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A chart inline in the report page: `<figure class="plot" data-plot="NAME">` holding its
/// SVG, captioned with its title. The SVG namespace attribute is dropped: HTML puts `<svg>`
/// in it by itself, and the page then holds no URL at all.
pub fn figure(name: &str, chart: &Chart) -> Result<String, DrawError> {
    let drawn = chart_svg(chart)?.replace(" xmlns=\"http://www.w3.org/2000/svg\"", "");
    Ok(format!(
        "<figure class=\"plot\" data-plot=\"{name}\">\n{drawn}\n<figcaption>{}</figcaption>\n\
         </figure>\n",
        super::markup::esc(chart.title())
    ))
}

/// Any chart as an SVG document.
pub fn chart_svg(chart: &Chart) -> Result<String, DrawError> {
    let (name, result) = match chart {
        Chart::Lines(plot) => return super::draw::svg(plot),
        Chart::Route(route) => (
            &route.name,
            drawn(|out| super::draw_route::draw(out, route)),
        ),
        Chart::Heat(map) => (&map.name, drawn(|out| heat_map(out, map))),
        Chart::Bars(bars) => (&bars.name, drawn(|out| bar_chart(out, bars))),
    };
    result.map_err(|detail| DrawError::new(name, detail))
}

fn drawn(draw: impl FnOnce(&mut String) -> Result<(), String>) -> Result<String, String> {
    let mut out = String::new();
    draw(&mut out)?;
    Ok(out)
}

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Viridis at nine stops (perceptually even, legible in grey and to colour-blind readers).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 45, 123),
    (59, 82, 139),
    (44, 114, 142),
    (33, 145, 140),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `t` in 0–1 on the scale.
pub fn colour_of(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The range of the colour scale: the cells' values (a single value is widened).
fn value_range(map: &HeatMap) -> (f64, f64) {
    let (lo, hi) = map
        .cells
        .iter()
        .map(|c| c.value)
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    match (lo.is_finite(), hi > lo) {
        (false, _) => (0.0, 1.0),
        (true, true) => (lo, hi),
        (true, false) => (lo - 0.5, hi + 0.5),
    }
}

fn heat_map(out: &mut String, map: &HeatMap) -> Result<(), String> {
    let root = SVGBackend::with_string(out, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let titled = root.titled(&map.title, (FONT, 18)).map_err(text)?;
    let (area, legend_area) = titled.split_horizontally(WIDTH - LEGEND_WIDTH);
    let mut chart = heat_grid(&area, map)?;
    let (lo, hi) = value_range(map);
    for cell in &map.cells {
        let labelled = map.cells.len() <= LABELLED_CELLS;
        heat_cell(&mut chart, cell, (cell.value - lo) / (hi - lo), labelled)?;
    }
    axis_values(&root, &chart, map)?;
    if map.cells.is_empty() {
        no_results_yet(&area)?;
    }
    colour_legend(&legend_area, map, lo, hi)?;
    root.present().map_err(text)
}

/// The grid of the heat map: a unit square per cell, its axes described; the swept values
/// at the cell centres are drawn by [`axis_values`], so there are no numeric ticks.
fn heat_grid<'a, 'b>(area: &'a Area<'b>, map: &HeatMap) -> Result<XyChart<'a, 'b>, String> {
    let (nx, ny) = (map.x_values.len().max(1), map.y_values.len().max(1));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(text)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&map.x_label)
        .y_desc(&map.y_label)
        .x_label_formatter(&|_| String::new())
        .y_label_formatter(&|_| String::new())
        .set_all_tick_mark_size(0)
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(text)?;
    Ok(chart)
}

/// One cell in the colour of `t` (its value scaled to 0–1), crossed when infeasible, and
/// its value written in when `labelled`.
fn heat_cell(chart: &mut XyChart, cell: &HeatCell, t: f64, labelled: bool) -> Result<(), String> {
    let (x, y) = (cell.x as f64, cell.y as f64);
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x, y), (x + 1.0, y + 1.0)],
            colour_of(t).filled(),
        )))
        .map_err(text)?;
    // A small cross in the corner: the value in the middle stays legible.
    if !cell.feasible {
        chart
            .draw_series(std::iter::once(Cross::new(
                (x + 0.9, y + 0.85),
                5,
                MARK.stroke_width(2),
            )))
            .map_err(text)?;
    }
    if labelled {
        let ink = if t < 0.55 { WHITE } else { BLACK };
        let style = TextStyle::from((FONT, 11))
            .color(&ink)
            .pos(Pos::new(HPos::Center, VPos::Center));
        chart
            .draw_series(std::iter::once(Text::new(
                short3(cell.value),
                (x + 0.5, y + 0.5),
                style,
            )))
            .map_err(text)?;
    }
    Ok(())
}

/// "no results yet" in the middle of an empty chart's area.
fn no_results_yet(area: &Area) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, 16)).pos(Pos::new(HPos::Center, VPos::Center));
    area.draw_text("no results yet", &style, (w as i32 / 2, h as i32 / 2))
        .map_err(text)
}

/// A chart over two numeric axes, drawn on an [`Area`].
type XyChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The swept values under the column centres and left of the row centres (on the root
/// area, in the backend's pixels).
fn axis_values(root: &Area, chart: &XyChart, map: &HeatMap) -> Result<(), String> {
    let below = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, v) in map.x_values.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        root.draw_text(&short(*v), &below, (px, py + 6))
            .map_err(text)?;
    }
    let left = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Right, VPos::Center));
    for (j, v) in map.y_values.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(0.0, j as f64 + 0.5));
        root.draw_text(&short(*v), &left, (px - 6, py))
            .map_err(text)?;
    }
    Ok(())
}

/// Three significant digits, for a cell.
fn short3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return short(v);
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The colour bar with its range, and the mark of the infeasible cells.
fn colour_legend(area: &Area, map: &HeatMap, lo: f64, hi: f64) -> Result<(), String> {
    let style = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw_text(&map.value_label, &style, (10, 30))
        .map_err(text)?;
    let (top, bottom, steps) = (50, 290, 48);
    let step = (bottom - top) / steps;
    for k in 0..steps {
        let t = 1.0 - (k as f64 + 0.5) / steps as f64;
        let y = top + k * step;
        area.draw(&Rectangle::new(
            [(10, y), (34, y + step)],
            colour_of(t).filled(),
        ))
        .map_err(text)?;
    }
    let mid = (lo + hi) / 2.0;
    for (value, y) in [(hi, top), (mid, (top + bottom) / 2), (lo, bottom)] {
        area.draw_text(&short3(value), &style, (42, y))
            .map_err(text)?;
    }
    let y = bottom + 30;
    area.draw(&Cross::new((22, y), 5, MARK.stroke_width(2)))
        .map_err(text)?;
    area.draw_text("a Table 1 limit fails", &style, (36, y))
        .map_err(text)
}

/// Horizontal bars from zero, labelled at the left, their values at their ends.
fn bar_chart(out: &mut String, bars: &BarChart) -> Result<(), String> {
    let root = SVGBackend::with_string(out, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let area = root.titled(&bars.title, (FONT, 18)).map_err(text)?;
    let n = bars.bars.len().max(1);
    let reach = reach_of(bars);
    let mut chart = bar_grid(&area, bars, n, reach)?;
    // Top to bottom in the order given.
    for (k, bar) in bars.bars.iter().enumerate() {
        draw_bar(&root, &mut chart, bar, (n - 1 - k) as f64, reach)?;
    }
    let zero = [(0.0, 0.0), (0.0, n as f64)];
    chart
        .draw_series(LineSeries::new(zero, BLACK.stroke_width(1)))
        .map_err(text)?;
    if bars.bars.is_empty() {
        no_results_yet(&area)?;
    }
    root.present().map_err(text)
}

/// How far the value axis reaches either side of zero: a quarter past the longest bar.
fn reach_of(bars: &BarChart) -> f64 {
    let reach = bars
        .bars
        .iter()
        .map(|b| b.value.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    if reach > 0.0 { reach * 1.25 } else { 1.0 }
}

/// The grid of `n` bars over ±`reach`: the value axis below, room for the labels at the left.
fn bar_grid<'a, 'b>(
    area: &'a Area<'b>,
    bars: &BarChart,
    n: usize,
    reach: f64,
) -> Result<XyChart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_right(30)
        .x_label_area_size(44)
        .y_label_area_size(190)
        .build_cartesian_2d(-reach..reach, 0.0..n as f64)
        .map_err(text)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc(&bars.value_label)
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|_| String::new())
        .y_labels(2)
        .set_tick_mark_size(LabelAreaPosition::Left, 0)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(text)?;
    Ok(chart)
}

/// One bar in row `y` (from the bottom): its value at its end, its label at the left.
fn draw_bar(root: &Area, chart: &mut XyChart, bar: &Bar, y: f64, reach: f64) -> Result<(), String> {
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, y + 0.2), (bar.value, y + 0.8)],
            BAR.filled(),
        )))
        .map_err(text)?;
    let anchor = if bar.value < 0.0 {
        HPos::Right
    } else {
        HPos::Left
    };
    let (px, py) = chart.backend_coord(&(bar.value, y + 0.5));
    let shift = if bar.value < 0.0 { -4 } else { 4 };
    let style = TextStyle::from((FONT, 12)).pos(Pos::new(anchor, VPos::Center));
    root.draw_text(&format!("{:+.2} %", bar.value), &style, (px + shift, py))
        .map_err(text)?;
    let (lx, ly) = chart.backend_coord(&(-reach, y + 0.5));
    let left = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Right, VPos::Center));
    root.draw_text(&bar.label, &left, (lx - 6, ly))
        .map_err(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(svg: &str) -> roxmltree::Document<'_> {
        roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML ({e}): {svg}"))
    }

    fn texts(doc: &roxmltree::Document) -> Vec<String> {
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .map(|t| t.trim().to_string())
            .collect()
    }

    fn map(cells: Vec<HeatCell>) -> HeatMap {
        HeatMap {
            name: "heatmap".into(),
            title: "kdc1 at 60 km/h".into(),
            x_label: "r_n".into(),
            y_label: "k_e".into(),
            value_label: "kdc1".into(),
            x_values: vec![30.0, 270.0],
            y_values: vec![1600.0, 2500.0],
            cells,
        }
    }

    fn cell(x: usize, y: usize, value: f64, feasible: bool) -> HeatCell {
        HeatCell {
            x,
            y,
            value,
            feasible,
        }
    }

    #[test]
    fn the_heat_map_has_a_cell_per_result_its_values_and_a_mark_per_infeasible_cell() {
        let m = map(vec![
            cell(0, 0, 0.1, true),
            cell(1, 0, 0.2, false),
            cell(0, 1, 0.3, true),
            cell(1, 1, 0.4, true),
        ]);
        let svg = chart_svg(&Chart::Heat(m)).unwrap();
        let doc = parse(&svg);
        let t = texts(&doc);
        for label in ["kdc1 at 60 km/h", "r_n", "k_e", "30", "270", "1600", "2500"] {
            assert!(t.iter().any(|x| x == label), "{label}: {t:?}");
        }
        for value in ["0.1", "0.2", "0.3", "0.4", "a Table 1 limit fails"] {
            assert!(t.iter().any(|x| x == value), "{value}");
        }
        let red = doc
            .descendants()
            .filter(|n| n.attribute("stroke") == Some("#D62728"))
            .count();
        assert_eq!(
            red,
            2 * 2,
            "one cross (two strokes) in a cell and one in the legend"
        );
        let lowest = colour_of(0.0);
        let fill = format!("#{:02X}{:02X}{:02X}", lowest.0, lowest.1, lowest.2);
        assert!(
            svg.contains(&fill),
            "the lowest value has the scale's first colour"
        );
    }

    #[test]
    fn an_empty_heat_map_and_empty_bars_say_so() {
        let svg = chart_svg(&Chart::Heat(map(Vec::new()))).unwrap();
        assert!(svg.contains("no results yet"));
        let bars = BarChart {
            name: "residuals".into(),
            title: "t".into(),
            value_label: "%".into(),
            bars: Vec::new(),
        };
        let svg = chart_svg(&Chart::Bars(bars)).unwrap();
        parse(&svg);
        assert!(svg.contains("no results yet"));
    }

    #[test]
    fn bars_are_labelled_with_their_target_and_value() {
        let bars = BarChart {
            name: "residuals".into(),
            title: "Calibration residuals".into(),
            value_label: "relative deviation, %".into(),
            bars: vec![
                Bar {
                    label: "power_total @ 60 km/h".into(),
                    value: -12.5,
                },
                Bar {
                    label: "power_total @ 100 km/h".into(),
                    value: 3.25,
                },
            ],
        };
        let doc_text = chart_svg(&Chart::Bars(bars)).unwrap();
        let t = texts(&parse(&doc_text));
        for label in [
            "power_total @ 60 km/h",
            "power_total @ 100 km/h",
            "-12.50 %",
            "+3.25 %",
        ] {
            assert!(t.iter().any(|x| x == label), "{label}: {t:?}");
        }
    }

    #[test]
    fn the_colour_scale_runs_from_dark_to_light() {
        assert_eq!(colour_of(0.0), RGBColor(68, 1, 84));
        assert_eq!(colour_of(1.0), RGBColor(253, 231, 37));
        assert_eq!(colour_of(f64::NAN), colour_of(0.0));
        assert_eq!(short3(1234.6), "1235");
        assert_eq!(short3(0.012345), "0.0123");
    }
}
