//! How a variant's curves look, so that every variant of a chart can be told apart in print
//! as well as in colour (the colour tells the indicators apart, [`super::draw`]): spring solid
//! with circles and electromechanical dashed with triangles (the paper's curves 1 and 2),
//! each controlled variant a dash and a marker of its own, in the order its curves appear.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use super::plots::PlotData;
use crate::sim::car::variant::ControlName;
use crate::sim::car::vehicle::Variant;

/// The line and the marker of one curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    /// Dash length and gap in pixels; `None` is a solid line.
    pub dash: Option<(u32, u32)>,
    /// The marker at each point; `None` for a curve of no variant (a target spectrum).
    pub marker: Option<Marker>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Triangle,
    Cross,
    Square,
    Diamond,
    Ring,
}

const SPRING: Look = Look {
    dash: None,
    marker: Some(Marker::Circle),
};
const ELECTROMECHANICAL: Look = Look {
    dash: Some((8, 5)),
    marker: Some(Marker::Triangle),
};
/// The controlled variants' looks, the first controlled variant of a chart taking the first;
/// a fifth would share the first's (a chart of five laws tells them apart by the legend).
const CONTROLLED: [Look; 4] = [
    Look {
        dash: Some((2, 4)),
        marker: Some(Marker::Cross),
    },
    Look {
        dash: Some((14, 4)),
        marker: Some(Marker::Square),
    },
    Look {
        dash: Some((4, 2)),
        marker: Some(Marker::Diamond),
    },
    Look {
        dash: Some((9, 2)),
        marker: Some(Marker::Ring),
    },
];
const PLAIN: Look = Look {
    dash: None,
    marker: None,
};

/// The look of every series of `plot`, in order.
pub fn looks(plot: &PlotData) -> Vec<Look> {
    let mut controlled: Vec<ControlName> = Vec::new();
    plot.series
        .iter()
        .map(|s| match s.variant {
            Some(Variant::Spring) => SPRING,
            Some(Variant::Electromechanical) => ELECTROMECHANICAL,
            Some(Variant::Controlled(name)) => {
                let k = controlled
                    .iter()
                    .position(|n| *n == name)
                    .unwrap_or_else(|| {
                        controlled.push(name);
                        controlled.len() - 1
                    });
                CONTROLLED[k % CONTROLLED.len()]
            }
            None => PLAIN,
        })
        .collect()
}

/// The segments, in pixels from 2 to 24, of a legend's line sample with `dash`.
pub fn sample_segments(dash: Option<(u32, u32)>) -> Vec<(i32, i32)> {
    let Some((on, off)) = dash else {
        return vec![(2, 24)];
    };
    let (on, off) = (on.max(1) as i32, off.max(1) as i32);
    let mut out = Vec::new();
    let mut a = 2;
    while a < 24 {
        out.push((a, (a + on).min(24)));
        a += on + off;
    }
    out
}

/// `marker` at `at` (in the coordinates of `area`: a chart's values, or pixels).
pub fn mark<CT>(
    area: &DrawingArea<SVGBackend<'_>, CT>,
    at: CT::From,
    marker: Marker,
    colour: RGBColor,
) -> Result<(), String>
where
    CT: CoordTranslate,
    CT::From: Clone + 'static,
{
    let (fill, line) = (colour.filled(), colour.stroke_width(2));
    match marker {
        Marker::Circle => area.draw(&Circle::new(at, 4, fill)),
        Marker::Triangle => area.draw(&TriangleMarker::new(at, 5, fill)),
        Marker::Cross => area.draw(&Cross::new(at, 4, line)),
        Marker::Square => {
            area.draw(&(EmptyElement::at(at) + Rectangle::new([(-3, -3), (3, 3)], fill)))
        }
        Marker::Diamond => {
            let corners = vec![(0, -5), (5, 0), (0, 5), (-5, 0)];
            area.draw(&(EmptyElement::at(at) + Polygon::new(corners, fill)))
        }
        Marker::Ring => area.draw(&Circle::new(at, 4, line)),
    }
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plots::{Draw, Series};

    fn series(variant: &str) -> Series {
        Series {
            label: variant.to_string(),
            variant: Some(Variant::parse(variant).unwrap()),
            draw: Draw::Curve,
            points: vec![(60.0, 1.0)],
        }
    }

    #[test]
    fn every_variant_of_a_chart_has_a_look_of_its_own() {
        let names = [
            "spring",
            "electromechanical",
            "sky",
            "on-off",
            "hybrid",
            "ground",
        ];
        let mut plot = PlotData {
            name: "smoothness".into(),
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            log_log: false,
            series: names.iter().map(|n| series(n)).collect(),
            limit: None,
            labels: Vec::new(),
        };
        // A second indicator's curves: the same variants look the same again.
        plot.series.extend(names.iter().map(|n| series(n)));
        let looks = looks(&plot);
        let (first, again) = looks.split_at(names.len());
        assert_eq!(first, again);
        for (i, a) in first.iter().enumerate() {
            for b in &first[i + 1..] {
                assert!(a.dash != b.dash && a.marker != b.marker, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn a_legend_sample_follows_the_dash() {
        assert_eq!(sample_segments(None), [(2, 24)]);
        assert_eq!(sample_segments(Some((8, 5))), [(2, 10), (15, 23)]);
        assert_eq!(sample_segments(Some((14, 4))), [(2, 16), (20, 24)]);
    }
}
