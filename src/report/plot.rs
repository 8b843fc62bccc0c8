//! Deterministic SVG line charts rendered with `plotters`' SVG backend.
//!
//! A [`Chart`] holds any number of [`Series`] and shaded vertical [`Band`]s;
//! [`render_svg`] turns it into SVG text. The output depends only on the
//! input (fixed palette, no fonts read, no clock), so charts can be
//! compared byte for byte in golden tests.
//!
//! Log axes are drawn in `log10` space with ticks and labels only at decades
//! (`10^k`, written with Unicode superscripts, see [`decade_label`]).
//!
//! Text is emitted as SVG `<text>` elements: plotters is used without its
//! `ttf` feature, so no font files are needed and the viewer picks the
//! actual `sans-serif` font. Label sizes are estimated, not measured.

use std::ops::Range;

use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// Solid polyline through the points.
    Line,
    /// Filled circular markers only.
    Points,
    /// Solid polyline with markers at the points.
    LineAndPoints,
    /// Dashed polyline through the points.
    Dashed,
}

/// One data series of a chart.
///
/// `x` and `y` must have the same length. Points where either coordinate is
/// not finite (or not positive on a log axis, or larger in magnitude than
/// `1e300` on a linear axis) are skipped; lines are broken
/// at such points rather than bridged across them.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label; an empty label gives no legend entry.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, `y[i]` belongs to `x[i]`.
    pub y: Vec<f64>,
    /// How the series is drawn.
    pub style: SeriesStyle,
}

/// A shaded vertical region `x0..x1` spanning the whole plot height, e.g. to
/// mark where a particle layout is uneven.
///
/// The endpoints may be given in either order. Bands are clipped to the
/// axis range (which comes from the series data, not from the bands); a band
/// with a non-finite endpoint, or one entirely outside the range, is not
/// drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// One edge of the region, in data coordinates.
    pub x0: f64,
    /// The other edge of the region, in data coordinates.
    pub x1: f64,
    /// Legend label; an empty label gives no legend entry.
    pub label: String,
}

/// A complete chart description.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption drawn above the plot.
    pub title: String,
    /// Description of the x axis.
    pub x_label: String,
    /// Description of the y axis.
    pub y_label: String,
    /// Logarithmic x axis (only positive x values are plotted).
    pub log_x: bool,
    /// Logarithmic y axis (only positive y values are plotted).
    pub log_y: bool,
    /// Data series, drawn in order; colours follow a fixed 10-colour palette
    /// and repeat after ten series.
    pub series: Vec<Series>,
    /// Shaded regions drawn beneath the series.
    pub bands: Vec<Band>,
    /// Image width in pixels, at least [`MIN_WIDTH`].
    pub width: u32,
    /// Image height in pixels, at least [`MIN_HEIGHT`].
    pub height: u32,
}

impl Default for Chart {
    /// An empty 800×600 chart with linear axes and no labels.
    fn default() -> Self {
        Self {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            log_x: false,
            log_y: false,
            series: Vec::new(),
            bands: Vec::new(),
            width: 800,
            height: 600,
        }
    }
}

/// Smallest accepted [`Chart::width`] in pixels.
pub const MIN_WIDTH: u32 = 200;
/// Smallest accepted [`Chart::height`] in pixels.
pub const MIN_HEIGHT: u32 = 150;

/// Text drawn in the middle of a chart that has no plottable data.
pub const NO_DATA_NOTE: &str = "no finite data to plot";

/// Why a chart could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The requested image is smaller than [`MIN_WIDTH`] × [`MIN_HEIGHT`].
    #[error("chart size {width}x{height} is below the minimum {MIN_WIDTH}x{MIN_HEIGHT}")]
    InvalidSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A series has different numbers of x and y values.
    #[error("series {index} ({label:?}) has {x_len} x values but {y_len} y values")]
    LengthMismatch {
        /// Position of the series in [`Chart::series`].
        index: usize,
        /// Its label.
        label: String,
        /// Number of x values.
        x_len: usize,
        /// Number of y values.
        y_len: usize,
    },
    /// plotters reported a drawing error.
    #[error("drawing failed: {0}")]
    Drawing(String),
}

fn drawing<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}

/// Series colours (Tableau 10), fixed so output is deterministic.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Band fill colours (drawn translucent), distinct from dense series colours.
const BAND_PALETTE: [RGBColor; 4] = [
    RGBColor(140, 140, 140),
    RGBColor(255, 187, 120),
    RGBColor(152, 223, 138),
    RGBColor(174, 199, 232),
];

/// Opacity of band fills.
const BAND_ALPHA: f64 = 0.25;

/// Label of the decade `10^k` on a log axis, e.g. `10⁻³`, `10⁰`, `10¹²`.
#[must_use]
pub fn decade_label(k: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::from("10");
    if k < 0 {
        s.push('⁻');
    }
    for d in k.unsigned_abs().to_string().bytes() {
        s.push(SUP[usize::from(d - b'0')]);
    }
    s
}

/// One axis after deciding its plotted range and ticks. All values are in
/// plot space: `log10(value)` on a log axis, the value itself otherwise.
struct Axis {
    range: Range<f64>,
    /// Labelled tick positions.
    bold: Vec<f64>,
    /// Unlabelled minor grid positions.
    light: Vec<f64>,
    log: bool,
    /// Spacing of linear ticks, used to choose the label precision.
    step: f64,
}

impl Axis {
    /// Builds an axis covering plot-space values `lo..=hi` (`None` when
    /// there is no data).
    fn new(data: Option<(f64, f64)>, log: bool) -> Self {
        if log {
            Self::log(data.unwrap_or((0.0, 1.0)))
        } else {
            Self::linear(data.unwrap_or((0.0, 1.0)))
        }
    }

    fn linear((lo, hi): (f64, f64)) -> Self {
        // Clamp so that every computation below stays finite and normal.
        const TINY: f64 = 1e-280;
        let (mut lo, mut hi) = (
            lo.clamp(-LINEAR_LIMIT, LINEAR_LIMIT),
            hi.clamp(-LINEAR_LIMIT, LINEAR_LIMIT),
        );
        let scale = lo.abs().max(hi.abs());
        if hi - lo <= 1e-12 * scale || hi - lo < TINY {
            // (Nearly) constant data: centre it in a range of ±10%.
            let mid = 0.5 * (lo + hi);
            let pad = if scale < TINY { 1.0 } else { 0.1 * scale };
            lo = mid - pad;
            hi = mid + pad;
        }
        let span = hi - lo;
        lo -= 0.05 * span;
        hi += 0.05 * span;
        let step = nice_step((hi - lo) / 6.0);
        let (first, last) = ((lo / step).ceil(), (hi / step).floor());
        let bold = if step.is_finite() && step > 0.0 && first <= last && last - first <= 100.0 {
            (first as i64..=last as i64)
                .map(|k| {
                    let v = k as f64 * step;
                    // Snap rounding residue such as 1e-17 to an exact zero.
                    if v.abs() < 1e-9 * step { 0.0 } else { v }
                })
                .collect()
        } else {
            Vec::new()
        };
        Self {
            range: lo..hi,
            bold,
            light: Vec::new(),
            log: false,
            step,
        }
    }

    fn log((lo, hi): (f64, f64)) -> Self {
        let span = (hi - lo).max(0.2);
        let mid = 0.5 * (lo + hi);
        let (mut lo, mut hi) = (mid - 0.55 * span, mid + 0.55 * span);
        // Guarantee at least two labelled decades.
        if hi.floor() - lo.ceil() < 1.0 {
            lo = lo.floor();
            hi = hi.ceil();
            if hi - lo < 1.0 {
                hi = lo + 1.0;
            }
        }
        let first = lo.ceil() as i64;
        let last = hi.floor() as i64;
        let decades = (last - first + 1).max(1);
        let stride = (decades + 9) / 10;
        let mut bold = Vec::new();
        let mut light = Vec::new();
        for k in first..=last {
            if k.rem_euclid(stride) == 0 {
                bold.push(k as f64);
            } else {
                light.push(k as f64);
            }
        }
        if stride == 1 && decades <= 6 {
            for k in (first - 1)..=last {
                for m in 2..10 {
                    let v = k as f64 + f64::from(m).log10();
                    if v > lo && v < hi {
                        light.push(v);
                    }
                }
            }
        }
        Self {
            range: lo..hi,
            bold,
            light,
            log: true,
            step: 1.0,
        }
    }

    fn label(&self, v: f64) -> String {
        if self.log {
            decade_label(v.round() as i32)
        } else {
            format_linear(v, self.step)
        }
    }

    fn coord(&self) -> TickedCoord {
        TickedCoord {
            inner: self.range.clone().into(),
            bold: self.bold.clone(),
            light: self.light.clone(),
        }
    }
}

/// A linear f64 coordinate with explicit bold (labelled) and light tick
/// positions.
///
/// plotters' own `with_key_points` wrapper cannot be used with
/// `configure_mesh` for `f64` ranges (it lacks a `ValueFormatter` impl in
/// plotters 0.3.7), so this small `Ranged` implementation replaces it. The
/// labels themselves come from the mesh's label formatter.
struct TickedCoord {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for TickedCoord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

/// `raw` rounded to a "nice" step: 1, 2 or 5 times a power of ten.
fn nice_step(raw: f64) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let factor = if norm < 1.5 {
        1.0
    } else if norm < 3.0 {
        2.0
    } else if norm < 7.0 {
        5.0
    } else {
        10.0
    };
    factor * mag
}

/// Formats a linear tick value with just enough digits for the tick step.
fn format_linear(v: f64, step: f64) -> String {
    let mag = v.abs().log10().floor();
    let step_mag = step.log10().floor();
    if v != 0.0 && !(-3.0..6.0).contains(&mag) {
        let digits = (mag - step_mag).clamp(0.0, 15.0) as usize;
        format!("{v:.digits$e}")
    } else {
        let digits = (-step_mag).clamp(0.0, 15.0) as usize;
        format!("{v:.digits$}")
    }
}

/// A series reduced to its plottable points, in plot space.
struct Prepared<'a> {
    series: &'a Series,
    colour: RGBColor,
    /// Runs of consecutive plottable points; lines break between runs.
    segments: Vec<Vec<(f64, f64)>>,
}

/// Largest magnitude plotted on a linear axis; beyond it values are treated
/// like non-finite ones (plotters' pixel arithmetic would overflow).
const LINEAR_LIMIT: f64 = 1e300;

/// Maps a data value to plot space, `None` if it cannot be plotted.
fn to_plot(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() || (log && v <= 0.0) || (!log && v.abs() > LINEAR_LIMIT) {
        None
    } else if log {
        Some(v.log10())
    } else {
        Some(v)
    }
}

fn extend(acc: &mut Option<(f64, f64)>, v: f64) {
    *acc = Some(match *acc {
        None => (v, v),
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
    });
}

/// Picks the legend corner that covers the fewest data points (line
/// series are sampled between their points as well).
fn legend_corner(points: &[(f64, f64)], x: &Axis, y: &Axis) -> SeriesLabelPosition {
    let fx = |v: f64| (v - x.range.start) / (x.range.end - x.range.start);
    let fy = |v: f64| (v - y.range.start) / (y.range.end - y.range.start);
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let count = |right: bool, upper: bool| {
        points
            .iter()
            .filter(|&&(px, py)| {
                let (a, b) = (fx(px), fy(py));
                (if right { a > 0.55 } else { a < 0.45 }) && (if upper { b > 0.6 } else { b < 0.4 })
            })
            .count()
    };
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (pos, right, upper) in corners {
        let n = count(right, upper);
        if n < best.1 {
            best = (pos, n);
        }
    }
    best.0
}

/// The chart area that the series and bands are drawn in.
type Plot<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedCoord, TickedCoord>>;

/// A chart's plottable series, their ranges in plot space and the points the legend should
/// avoid.
struct Layout<'a> {
    prepared: Vec<Prepared<'a>>,
    xr: Option<(f64, f64)>,
    yr: Option<(f64, f64)>,
    all_points: Vec<(f64, f64)>,
}

/// Renders `chart` as an SVG document and returns its text.
///
/// Axis ranges come from the plottable series points with a 5% margin
/// (log axes: in decades, widened so that at least two decades are
/// labelled). Series without any plottable point are left out, legend
/// included. If no series has a plottable point the axes are still drawn,
/// with [`NO_DATA_NOTE`] in the middle. A legend is drawn when at least one
/// series or band has a non-empty label, in the corner with the fewest data
/// points.
///
/// # Errors
///
/// [`PlotError::InvalidSize`] for images smaller than
/// [`MIN_WIDTH`] × [`MIN_HEIGHT`], [`PlotError::LengthMismatch`] when a
/// series' `x` and `y` differ in length, and [`PlotError::Drawing`] if
/// plotters fails.
pub fn render_svg(chart: &Chart) -> Result<String, PlotError> {
    validate(chart)?;
    let mut layout = prepare(chart);
    let has_data = !layout.prepared.is_empty();
    if !has_data {
        // Let the bands define the x range of an otherwise empty chart.
        for b in &chart.bands {
            for v in [b.x0, b.x1] {
                if let Some(p) = to_plot(v, chart.log_x) {
                    extend(&mut layout.xr, p);
                }
            }
        }
    }
    let x_axis = Axis::new(layout.xr, chart.log_x);
    let y_axis = Axis::new(layout.yr, chart.log_y);

    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (chart.width, chart.height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;

        let mut builder = ChartBuilder::on(&root);
        if !chart.title.is_empty() {
            builder.caption(&chart.title, ("sans-serif", 22));
        }
        let mut cc = builder
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x_axis.coord(), y_axis.coord())
            .map_err(drawing)?;
        draw_mesh(&mut cc, chart, &x_axis, &y_axis)?;

        let mut labelled = draw_bands(&mut cc, chart, &x_axis, &y_axis)?;
        for p in &layout.prepared {
            labelled |= draw_prepared(&mut cc, p)?;
        }

        if labelled {
            cc.configure_series_labels()
                .position(legend_corner(&layout.all_points, &x_axis, &y_axis))
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .draw()
                .map_err(drawing)?;
        }

        if !has_data {
            let area = cc.plotting_area();
            let ((x0, y0), (x1, y1)) = {
                let r = area.get_pixel_range();
                ((r.0.start, r.1.start), (r.0.end, r.1.end))
            };
            let style = ("sans-serif", 18)
                .into_font()
                .color(&BLACK.mix(0.6))
                .pos(Pos::new(HPos::Center, VPos::Center));
            root.draw(&Text::new(
                NO_DATA_NOTE,
                ((x0 + x1) / 2, (y0 + y1) / 2),
                style,
            ))
            .map_err(drawing)?;
        }

        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// The size and the series' lengths.
fn validate(chart: &Chart) -> Result<(), PlotError> {
    if chart.width < MIN_WIDTH || chart.height < MIN_HEIGHT {
        return Err(PlotError::InvalidSize {
            width: chart.width,
            height: chart.height,
        });
    }
    for (index, s) in chart.series.iter().enumerate() {
        if s.x.len() != s.y.len() {
            return Err(PlotError::LengthMismatch {
                index,
                label: s.label.clone(),
                x_len: s.x.len(),
                y_len: s.y.len(),
            });
        }
    }
    Ok(())
}

/// Every series reduced to its plottable runs of points, with the ranges they span.
fn prepare(chart: &Chart) -> Layout<'_> {
    let mut layout = Layout {
        prepared: Vec::new(),
        xr: None,
        yr: None,
        all_points: Vec::new(),
    };
    for (i, s) in chart.series.iter().enumerate() {
        let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut current = Vec::new();
        for (&x, &y) in s.x.iter().zip(&s.y) {
            match (to_plot(x, chart.log_x), to_plot(y, chart.log_y)) {
                (Some(px), Some(py)) => {
                    extend(&mut layout.xr, px);
                    extend(&mut layout.yr, py);
                    current.push((px, py));
                }
                _ => {
                    if !current.is_empty() {
                        segments.push(std::mem::take(&mut current));
                    }
                }
            }
        }
        if !current.is_empty() {
            segments.push(current);
        }
        let lined = s.style != SeriesStyle::Points;
        for seg in &segments {
            layout.all_points.push(seg[0]);
            for w in seg.windows(2) {
                if lined {
                    // Sample along the line so the legend avoids it too.
                    for t in [0.25, 0.5, 0.75] {
                        layout.all_points.push((
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        ));
                    }
                }
                layout.all_points.push(w[1]);
            }
        }
        if !segments.is_empty() {
            layout.prepared.push(Prepared {
                series: s,
                colour: PALETTE[i % PALETTE.len()],
                segments,
            });
        }
    }
    layout
}

/// The grid, tick labels and axis descriptions.
fn draw_mesh<'a, 'b: 'a>(
    cc: &mut Plot<'a, 'b>,
    chart: &Chart,
    x_axis: &Axis,
    y_axis: &Axis,
) -> Result<(), PlotError> {
    let x_fmt = |v: &f64| x_axis.label(*v);
    let y_fmt = |v: &f64| y_axis.label(*v);
    let mut mesh = cc.configure_mesh();
    if !chart.x_label.is_empty() {
        mesh.x_desc(chart.x_label.as_str());
    }
    if !chart.y_label.is_empty() {
        mesh.y_desc(chart.y_label.as_str());
    }
    mesh.x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .bold_line_style(BLACK.mix(0.15))
        .light_line_style(BLACK.mix(0.05))
        .draw()
        .map_err(drawing)
}

/// The shaded bands, clipped to the x range; whether any has a legend entry.
fn draw_bands<'a, 'b: 'a>(
    cc: &mut Plot<'a, 'b>,
    chart: &Chart,
    x_axis: &Axis,
    y_axis: &Axis,
) -> Result<bool, PlotError> {
    let mut labelled = false;
    let (xlo, xhi) = (x_axis.range.start, x_axis.range.end);
    let (ylo, yhi) = (y_axis.range.start, y_axis.range.end);
    for (i, band) in chart.bands.iter().enumerate() {
        let (a, b) = (band.x0.min(band.x1), band.x0.max(band.x1));
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        let to_x = |v: f64| {
            if chart.log_x {
                if v <= 0.0 {
                    f64::NEG_INFINITY
                } else {
                    v.log10()
                }
            } else {
                v
            }
        };
        let (pa, pb) = (to_x(a).max(xlo), to_x(b).min(xhi));
        if pa >= pb {
            continue;
        }
        let colour = BAND_PALETTE[i % BAND_PALETTE.len()];
        let fill = colour.mix(BAND_ALPHA).filled();
        let anno = cc
            .draw_series(std::iter::once(Rectangle::new(
                [(pa, ylo), (pb, yhi)],
                fill,
            )))
            .map_err(drawing)?;
        if !band.label.is_empty() {
            labelled = true;
            anno.label(band.label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x - 8, y - 6), (x + 8, y + 6)], fill));
        }
    }
    Ok(labelled)
}

/// One series in its style; whether it has a legend entry.
fn draw_prepared<'a, 'b: 'a>(cc: &mut Plot<'a, 'b>, p: &Prepared) -> Result<bool, PlotError> {
    let colour = p.colour;
    let line = colour.stroke_width(2);
    let marker = colour.filled();
    let with_line = matches!(
        p.series.style,
        SeriesStyle::Line | SeriesStyle::LineAndPoints
    );
    let with_points = matches!(
        p.series.style,
        SeriesStyle::Points | SeriesStyle::LineAndPoints
    );
    let label = (!p.series.label.is_empty()).then_some(p.series.label.as_str());

    // The first drawn part of a series carries its legend entry.
    let mut pending_label = label;
    if with_line {
        let anno = cc
            .draw_series(
                p.segments
                    .iter()
                    .map(|seg| PathElement::new(seg.clone(), line)),
            )
            .map_err(drawing)?;
        if let Some(l) = pending_label.take() {
            if with_points {
                anno.label(l).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-10, 0), (10, 0)], line)
                        + Circle::new((0, 0), 3, marker)
                });
            } else {
                anno.label(l)
                    .legend(move |(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], line));
            }
        }
    }
    if p.series.style == SeriesStyle::Dashed {
        let anno = cc
            .draw_series(
                p.segments
                    .iter()
                    .flat_map(|seg| DashedLineSeries::new(seg.clone(), 8, 5, line)),
            )
            .map_err(drawing)?;
        if let Some(l) = pending_label.take() {
            anno.label(l).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(-11, 0), (-4, 0)], line)
                    + PathElement::new(vec![(4, 0), (11, 0)], line)
            });
        }
    }
    if with_points {
        let anno = cc
            .draw_series(
                p.segments
                    .iter()
                    .flatten()
                    .map(|&pt| Circle::new(pt, 3, marker)),
            )
            .map_err(drawing)?;
        if let Some(l) = pending_label.take() {
            anno.label(l)
                .legend(move |(x, y)| Circle::new((x, y), 3, marker));
        }
    }
    Ok(label.is_some())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn convergence_chart() -> Chart {
        let h: Vec<f64> = (0..6).map(|k| 0.1 / 2f64.powi(k)).collect();
        Chart {
            title: "L1 density error".into(),
            x_label: "h".into(),
            y_label: "error".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series {
                    label: "SPH".into(),
                    x: h.clone(),
                    y: h.iter().map(|v| 0.5 * v).collect(),
                    style: SeriesStyle::LineAndPoints,
                },
                Series {
                    label: "GSPM".into(),
                    x: h.clone(),
                    y: h.iter().map(|v| 2.0 * v * v).collect(),
                    style: SeriesStyle::Line,
                },
                Series {
                    label: "2nd order".into(),
                    x: h.clone(),
                    y: h.iter().map(|v| 4.0 * v * v).collect(),
                    style: SeriesStyle::Dashed,
                },
                Series {
                    label: "CSPM".into(),
                    x: h.clone(),
                    y: h.iter().map(|v| v.powf(1.5)).collect(),
                    style: SeriesStyle::Points,
                },
            ],
            bands: vec![Band {
                x0: 0.01,
                x1: 0.02,
                label: "uneven layout".into(),
            }],
            width: 800,
            height: 600,
        }
    }

    #[test]
    fn renders_svg_with_title_and_legend() {
        let svg = render_svg(&convergence_chart()).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        assert!(svg.trim_end().ends_with("</svg>"));
        for text in [
            "L1 density error",
            ">\nh\n<",
            "error",
            "SPH",
            "GSPM",
            "2nd order",
            "CSPM",
            "uneven layout",
        ] {
            assert!(svg.contains(text), "missing {text:?}");
        }
        assert!(svg.contains("<text"));
        // Four distinct palette colours are used.
        for c in ["#1F77B4", "#FF7F0E", "#2CA02C", "#D62728"] {
            assert!(svg.contains(c), "missing colour {c}");
        }
        assert!(!svg.contains(NO_DATA_NOTE));
    }

    #[test]
    fn rendering_is_deterministic() {
        let chart = convergence_chart();
        assert_eq!(render_svg(&chart).unwrap(), render_svg(&chart).unwrap());
    }

    /// Tick label texts of an SVG: the contents of every `<text>` element.
    fn texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let start = t.find('>')? + 1;
                let end = t.find("</text>")?;
                Some(t[start..end].trim().to_string())
            })
            .collect()
    }

    #[test]
    fn log_axes_label_only_decades() {
        let svg = render_svg(&convergence_chart()).unwrap();
        let labels = texts(&svg);
        // Data spans h in [0.003125, 0.1] and error in [~2e-5, 0.05].
        for d in [decade_label(-2), decade_label(-1), decade_label(-4)] {
            assert!(labels.contains(&d), "missing {d} in {labels:?}");
        }
        let allowed = [
            "L1 density error",
            "h",
            "error",
            "SPH",
            "GSPM",
            "2nd order",
            "CSPM",
            "uneven layout",
        ];
        for l in &labels {
            assert!(
                allowed.contains(&l.as_str()) || l.starts_with("10"),
                "non-decade label {l:?}"
            );
            if let Some(exp) = l.strip_prefix("10") {
                assert!(
                    exp.chars().all(|c| "⁻⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c)) && !exp.is_empty(),
                    "bad decade label {l:?}"
                );
            }
        }
    }

    #[test]
    fn narrow_log_range_still_gets_two_decades() {
        let chart = Chart {
            log_y: true,
            series: vec![Series {
                label: "flat".into(),
                x: vec![1.0, 2.0, 3.0],
                y: vec![0.3, 0.5, 0.8],
                style: SeriesStyle::Line,
            }],
            ..Chart::default()
        };
        let labels = texts(&render_svg(&chart).unwrap());
        assert!(labels.contains(&decade_label(-1)), "{labels:?}");
        assert!(labels.contains(&decade_label(0)), "{labels:?}");
    }

    #[test]
    fn wide_log_range_is_thinned() {
        let x: Vec<f64> = (0..=60).map(|k| 10f64.powi(k - 30)).collect();
        let chart = Chart {
            log_x: true,
            series: vec![Series {
                label: String::new(),
                y: (0..x.len()).map(|k| k as f64).collect(),
                x,
                style: SeriesStyle::Points,
            }],
            ..Chart::default()
        };
        let labels = texts(&render_svg(&chart).unwrap());
        let decades = labels.iter().filter(|l| l.starts_with("10")).count();
        assert!(
            (2..=11).contains(&decades),
            "{decades} decade labels: {labels:?}"
        );
    }

    #[test]
    fn decade_labels_use_superscripts() {
        assert_eq!(decade_label(0), "10⁰");
        assert_eq!(decade_label(-3), "10⁻³");
        assert_eq!(decade_label(12), "10¹²");
        assert_eq!(decade_label(i32::MIN), "10⁻²¹⁴⁷⁴⁸³⁶⁴⁸");
    }

    #[test]
    fn nan_and_empty_input_do_not_panic() {
        let chart = Chart {
            title: "mixed".into(),
            log_x: true,
            log_y: true,
            series: vec![
                Series {
                    label: "all nan".into(),
                    x: vec![f64::NAN, 1.0],
                    y: vec![1.0, f64::INFINITY],
                    style: SeriesStyle::Line,
                },
                Series {
                    label: "empty".into(),
                    x: vec![],
                    y: vec![],
                    style: SeriesStyle::Points,
                },
                Series {
                    label: "gappy".into(),
                    x: vec![1.0, 2.0, -3.0, 4.0, 5.0, f64::NAN],
                    y: vec![1.0, 4.0, 9.0, 0.0, 25.0, 36.0],
                    style: SeriesStyle::Dashed,
                },
            ],
            bands: vec![
                Band {
                    x0: f64::NAN,
                    x1: 1.0,
                    label: "bad band".into(),
                },
                Band {
                    x0: -1.0,
                    x1: 1.5,
                    label: "clipped band".into(),
                },
            ],
            ..Chart::default()
        };
        let svg = render_svg(&chart).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("gappy"));
        assert!(svg.contains("clipped band"));
        assert!(!svg.contains("all nan"), "series without data is skipped");
        assert!(!svg.contains(">\nempty\n<"), "empty series is skipped");
        assert!(!svg.contains("bad band"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn chart_without_data_renders_note() {
        for (log_x, log_y) in [(false, false), (true, true)] {
            let chart = Chart {
                title: "nothing".into(),
                log_x,
                log_y,
                series: vec![Series {
                    label: "void".into(),
                    x: vec![f64::NAN],
                    y: vec![f64::NAN],
                    style: SeriesStyle::LineAndPoints,
                }],
                ..Chart::default()
            };
            let svg = render_svg(&chart).unwrap();
            assert!(svg.starts_with("<svg"));
            assert!(svg.contains("nothing"));
            assert!(svg.contains(NO_DATA_NOTE));
        }
        let svg = render_svg(&Chart::default()).unwrap();
        assert!(svg.contains(NO_DATA_NOTE));
    }

    #[test]
    fn constant_and_single_point_series_render() {
        for log in [false, true] {
            let chart = Chart {
                log_x: log,
                log_y: log,
                series: vec![Series {
                    label: "one".into(),
                    x: vec![3.0],
                    y: vec![7.0],
                    style: SeriesStyle::LineAndPoints,
                }],
                ..Chart::default()
            };
            let svg = render_svg(&chart).unwrap();
            assert!(svg.contains("<circle"));
        }
    }

    #[test]
    fn linear_axis_labels_are_round_numbers() {
        let chart = Chart {
            series: vec![Series {
                label: "density".into(),
                x: vec![-0.5, 0.0, 0.5],
                y: vec![1.0, 0.6, 0.125],
                style: SeriesStyle::Line,
            }],
            ..Chart::default()
        };
        let labels = texts(&render_svg(&chart).unwrap());
        for l in ["-0.4", "-0.2", "0.0", "0.2", "0.4", "1.0"] {
            assert!(labels.iter().any(|t| t == l), "missing {l} in {labels:?}");
        }
        assert_eq!(format_linear(1.5e-7, 5e-8), "1.5e-7");
        assert_eq!(format_linear(2.0e6, 1e6), "2e6");
        assert_eq!(format_linear(250.0, 50.0), "250");
        assert_eq!(format_linear(0.0, 0.1), "0.0");
        assert_eq!(format_linear(0.0, 50.0), "0");
        assert!(!labels.iter().any(|t| t.is_empty()), "empty text element");
    }

    #[test]
    fn extreme_values_render_with_finite_ticks() {
        let cases: [(Vec<f64>, bool); 6] = [
            (vec![-1e300, 0.0, 1e300], false),
            (vec![-f64::MAX, 1.0, f64::MAX], false),
            (vec![0.0, 5e-324], false),
            (vec![1e15, 1e15 + 0.125], false),
            (vec![1e-250, 1e-250], false),
            (vec![f64::MIN_POSITIVE / 8.0, f64::MAX], true),
        ];
        for (y, log_y) in cases {
            let chart = Chart {
                log_y,
                series: vec![Series {
                    label: "extreme".into(),
                    x: (0..y.len()).map(|i| i as f64).collect(),
                    y: y.clone(),
                    style: SeriesStyle::LineAndPoints,
                }],
                ..Chart::default()
            };
            let svg = render_svg(&chart).unwrap();
            assert!(svg.contains("extreme"), "{y:?}");
            assert!(!svg.contains("NaN") && !svg.contains("inf"), "{y:?}");
            let ticks = texts(&svg).len();
            assert!(ticks < 60, "{ticks} text elements for {y:?}");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn arbitrary_values_never_fail(
            pts in proptest::collection::vec(
                (proptest::num::f64::ANY, proptest::num::f64::ANY), 0..12),
            band in (proptest::num::f64::ANY, proptest::num::f64::ANY),
            log_x: bool,
            log_y: bool,
            style in 0usize..4,
        ) {
            let style = [
                SeriesStyle::Line,
                SeriesStyle::Points,
                SeriesStyle::LineAndPoints,
                SeriesStyle::Dashed,
            ][style];
            let chart = Chart {
                log_x,
                log_y,
                series: vec![Series {
                    label: "s".into(),
                    x: pts.iter().map(|p| p.0).collect(),
                    y: pts.iter().map(|p| p.1).collect(),
                    style,
                }],
                bands: vec![Band { x0: band.0, x1: band.1, label: "b".into() }],
                ..Chart::default()
            };
            let svg = render_svg(&chart).unwrap();
            proptest::prop_assert!(svg.starts_with("<svg"));
            proptest::prop_assert!(texts(&svg).len() < 60);
        }
    }

    #[test]
    fn text_is_escaped() {
        let chart = Chart {
            title: "a < b & c".into(),
            ..Chart::default()
        };
        let svg = render_svg(&chart).unwrap();
        assert!(svg.contains("a &lt; b &amp; c"));
    }

    #[test]
    fn rejects_bad_size_and_mismatched_series() {
        let small = Chart {
            width: 10,
            ..Chart::default()
        };
        assert_eq!(
            render_svg(&small),
            Err(PlotError::InvalidSize {
                width: 10,
                height: 600
            })
        );
        let bad = Chart {
            series: vec![Series {
                label: "s".into(),
                x: vec![1.0, 2.0],
                y: vec![1.0],
                style: SeriesStyle::Line,
            }],
            ..Chart::default()
        };
        assert!(matches!(
            render_svg(&bad),
            Err(PlotError::LengthMismatch {
                index: 0,
                x_len: 2,
                y_len: 1,
                ..
            })
        ));
        let min = Chart {
            width: MIN_WIDTH,
            height: MIN_HEIGHT,
            ..convergence_chart()
        };
        assert!(render_svg(&min).unwrap().starts_with("<svg"));
    }

    #[test]
    fn legend_avoids_the_data() {
        // Data rising to the upper right: the legend must not go there.
        let chart = convergence_chart();
        let x = Axis::new(Some((0.003125f64.log10(), -1.0)), true);
        let y = Axis::new(Some((-5.0, -1.3)), true);
        let pts: Vec<(f64, f64)> = chart.series[0]
            .x
            .iter()
            .zip(&chart.series[0].y)
            .map(|(a, b)| (a.log10(), b.log10()))
            .collect();
        let pos = legend_corner(&pts, &x, &y);
        assert!(!matches!(pos, SeriesLabelPosition::UpperRight));
    }
}
