//! How each series is drawn: its colour, dash pattern and marker, fixed by its position in
//! the chart, so that a series lying exactly under another still shows (the later one's
//! gaps and smaller markers let the earlier one through).

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{PALETTE, Plot, PlotError, SeriesStyle, drawing};

/// Dash patterns (dash length, gap) in pixels: series 1, 2, 3, 4 (mod 5) take the first four;
/// series 0 (mod 5) is solid, or takes the last one when it is to be dashed.
const DASHES: [(u32, u32); 5] = [(10, 4), (3, 3), (16, 5), (6, 3), (2, 7)];

/// Names of the dash patterns of [`DASHES`], for captions.
const DASH_NAMES: [&str; 5] = [
    "dashed",
    "dotted",
    "long-dashed",
    "short-dashed",
    "loosely dotted",
];

/// Names of the palette's colours, for captions.
const COLOUR_NAMES: [&str; 10] = [
    "blue", "orange", "green", "red", "purple", "brown", "pink", "grey", "olive", "cyan",
];

/// Marker shapes, in the order series take them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Marker {
    Disc,
    Square,
    Triangle,
    Diamond,
    Cross,
    Ring,
}

const MARKERS: [Marker; 6] = [
    Marker::Disc,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::Cross,
    Marker::Ring,
];

impl Marker {
    fn name(self) -> &'static str {
        match self {
            Self::Disc => "filled circles",
            Self::Square => "open squares",
            Self::Triangle => "filled triangles",
            Self::Diamond => "open diamonds",
            Self::Cross => "crosses",
            Self::Ring => "open circles",
        }
    }

    /// The outline in pixel offsets from the point (closed for the open shapes).
    fn outline(self) -> Vec<(i32, i32)> {
        match self {
            Self::Square => vec![(-4, -4), (4, -4), (4, 4), (-4, 4), (-4, -4)],
            Self::Triangle => vec![(0, -4), (4, 3), (-4, 3)],
            Self::Diamond => vec![(0, -5), (5, 0), (0, 5), (-5, 0), (0, -5)],
            Self::Cross => vec![(-4, -4), (4, 4), (0, 0), (-4, 4), (4, -4)],
            Self::Disc | Self::Ring => Vec::new(),
        }
    }
}

/// A series' line: solid or a dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dash {
    Solid,
    Pattern(u32, u32),
}

/// Everything that decides how one series looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Mark {
    pub(super) colour: RGBColor,
    /// The line, if the series has one.
    pub(super) line: Option<Dash>,
    /// The marker at each point, if any.
    pub(super) marker: Option<Marker>,
    index: usize,
}

impl Mark {
    /// The look of the `index`-th series of a chart drawn in `style`: colour by index
    /// (10 colours), line by index (5 kinds: solid or, for a `Dashed` series, loosely dotted,
    /// then four dash patterns), marker shape by index (6 shapes). No two series of a chart
    /// within five of each other share a line.
    pub(super) fn of(index: usize, style: SeriesStyle) -> Self {
        let k = index % DASHES.len();
        let pattern = |j: usize| Some(Dash::Pattern(DASHES[j].0, DASHES[j].1));
        let line = match (style, k) {
            (SeriesStyle::Points, _) => None,
            (SeriesStyle::Dashed, 0) => pattern(DASHES.len() - 1),
            (_, 0) => Some(Dash::Solid),
            (_, k) => pattern(k - 1),
        };
        let marker = matches!(style, SeriesStyle::Points | SeriesStyle::LineAndPoints)
            .then_some(MARKERS[index % MARKERS.len()]);
        Self {
            colour: PALETTE[index % PALETTE.len()],
            line,
            marker,
            index,
        }
    }

    /// The look in words, e.g. `green dotted line with open squares`.
    pub(super) fn words(&self) -> String {
        let colour = COLOUR_NAMES[self.index % COLOUR_NAMES.len()];
        let line = self.line.map(|d| match d {
            Dash::Solid => "solid line".to_string(),
            Dash::Pattern(a, b) => {
                let k = DASHES.iter().position(|&p| p == (a, b)).unwrap_or(0);
                format!("{} line", DASH_NAMES[k])
            }
        });
        match (line, self.marker) {
            (Some(l), Some(m)) => format!("{colour} {l} with {}", m.name()),
            (Some(l), None) => format!("{colour} {l}"),
            (None, Some(m)) => format!("{colour} {}", m.name()),
            (None, None) => colour.to_string(),
        }
    }
}

/// The look of the `index`-th series of a chart drawn in `style`, in words (for captions):
/// colour, line and marker, e.g. `red short-dashed line with filled circles`.
#[must_use]
pub fn describe_style(index: usize, style: SeriesStyle) -> String {
    Mark::of(index, style).words()
}

/// One series' runs of points (plot space) in its look.
pub(super) fn draw_series(
    cc: &Plot<'_, '_>,
    segments: &[Vec<(f64, f64)>],
    mark: Mark,
) -> Result<(), PlotError> {
    let area = cc.plotting_area();
    let stroke = mark.colour.stroke_width(2);
    match mark.line {
        Some(Dash::Solid) => {
            for seg in segments {
                area.draw(&PathElement::new(seg.clone(), stroke))
                    .map_err(drawing)?;
            }
        }
        Some(Dash::Pattern(a, b)) => {
            for seg in segments {
                area.draw(&DashedPathElement::new(seg.clone(), a, b, stroke))
                    .map_err(drawing)?;
            }
        }
        None => {}
    }
    if let Some(m) = mark.marker {
        for &pt in segments.iter().flatten() {
            draw_marker(area, pt, m, mark.colour)?;
        }
    }
    Ok(())
}

/// One marker centred on `at` (in `area`'s coordinates).
pub(super) fn draw_marker<CT>(
    area: &DrawingArea<SVGBackend<'_>, CT>,
    at: CT::From,
    marker: Marker,
    colour: RGBColor,
) -> Result<(), PlotError>
where
    CT: plotters::coord::CoordTranslate,
    CT::From: Clone + 'static,
{
    let open = colour.stroke_width(1);
    match marker {
        Marker::Disc => area.draw(&Circle::new(at, 3, colour.filled())),
        Marker::Ring => area.draw(&Circle::new(at, 4, open)),
        Marker::Triangle => {
            area.draw(&(EmptyElement::at(at) + Polygon::new(marker.outline(), colour.filled())))
        }
        Marker::Square | Marker::Diamond | Marker::Cross => {
            area.draw(&(EmptyElement::at(at) + PathElement::new(marker.outline(), open)))
        }
    }
    .map_err(drawing)
}

/// A legend swatch of `mark`, 24 pixels wide, centred on `(x, y)` of `area`.
pub(super) fn draw_swatch(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    (x, y): (i32, i32),
    mark: Mark,
) -> Result<(), PlotError> {
    let stroke = mark.colour.stroke_width(2);
    let ends = vec![(x - 12, y), (x + 12, y)];
    match mark.line {
        Some(Dash::Solid) => area
            .draw(&PathElement::new(ends, stroke))
            .map_err(drawing)?,
        Some(Dash::Pattern(a, b)) => area
            .draw(&DashedPathElement::new(ends, a, b, stroke))
            .map_err(drawing)?,
        None => {}
    }
    if let Some(m) = mark.marker {
        draw_marker(area, (x, y), m, mark.colour)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_differ_in_look() {
        for style in [
            SeriesStyle::Line,
            SeriesStyle::LineAndPoints,
            SeriesStyle::Dashed,
            SeriesStyle::Points,
        ] {
            for i in 0..12 {
                let (a, b) = (Mark::of(i, style), Mark::of(i + 1, style));
                assert_ne!(a.colour, b.colour, "{style:?} {i}");
                if style != SeriesStyle::Points {
                    assert_ne!(a.line, b.line, "{style:?} {i}: same dash as the next");
                }
                if style != SeriesStyle::Line && style != SeriesStyle::Dashed {
                    assert_ne!(a.marker, b.marker, "{style:?} {i}: same marker as the next");
                }
            }
        }
    }

    #[test]
    fn looks_are_described() {
        assert_eq!(
            describe_style(0, SeriesStyle::Line),
            "blue solid line".to_string()
        );
        assert_eq!(
            describe_style(2, SeriesStyle::LineAndPoints),
            "green dotted line with filled triangles"
        );
        assert_eq!(
            describe_style(1, SeriesStyle::Points),
            "orange open squares"
        );
        assert_eq!(
            describe_style(4, SeriesStyle::Dashed),
            "purple short-dashed line"
        );
        assert_eq!(
            describe_style(0, SeriesStyle::Dashed),
            "blue loosely dotted line"
        );
        // A dashed series never shares its line with a solid or dashed one at another index
        // of the same five.
        for i in 0..5 {
            for j in (0..5).filter(|&j| j != i) {
                assert_ne!(
                    Mark::of(i, SeriesStyle::Dashed).line,
                    Mark::of(j, SeriesStyle::Line).line
                );
            }
        }
    }
}
