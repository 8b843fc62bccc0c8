//! Deterministic SVG line charts rendered with `plotters`' SVG backend.
//!
//! A [`Chart`] holds any number of [`Series`] and shaded vertical [`Band`]s;
//! [`render_svg`] turns it into SVG text. The output depends only on the
//! input (fixed palette, no fonts read, no clock), so charts can be
//! compared byte for byte in golden tests.
//!
//! A series of more than [`MAX_POINTS`] plottable points is drawn from each bin's lowest
//! and highest point (see `plot/decimate.rs`), so a chart's size is bounded whatever the
//! particle count and a one-point spike stays visible; shorter series are drawn from every
//! point.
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

mod coincide;
mod decimate;
mod legend;
mod marks;
mod panels;

pub use coincide::{Coincidence, coincidences, style_caption};
pub use decimate::MAX_POINTS;
pub use marks::describe_style;
pub use panels::{Panels, render_panels};

use marks::Mark;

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

/// A chart's axis labels and the file it is drawn in, kept for checking that every axis
/// says its units.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChartAxes {
    /// The SVG file the chart is drawn in.
    pub file: String,
    /// [`Chart::x_label`].
    pub x_label: String,
    /// [`Chart::y_label`].
    pub y_label: String,
}

impl ChartAxes {
    /// The labels of `chart`, drawn in `file`.
    #[must_use]
    pub fn of(chart: &Chart, file: &str) -> Self {
        Self {
            file: file.to_string(),
            x_label: chart.x_label.clone(),
            y_label: chart.y_label.clone(),
        }
    }
}

/// The units of an axis label: the text of its closing ` (...)` group, e.g. `kg/m^3` of
/// `rho (kg/m^3)` and `dimensionless` of `L1(f) (dimensionless)`; `None` for `L1(rho)`
/// (no space before the group), `rho` or `p ()`.
#[must_use]
pub fn unit_of(label: &str) -> Option<&str> {
    let body = label.strip_suffix(')')?;
    let mut depth = 0usize;
    for (i, c) in body.char_indices().rev() {
        match c {
            ')' => depth += 1,
            '(' if depth > 0 => depth -= 1,
            '(' => {
                let unit = &body[i + 1..];
                return (body[..i].ends_with(' ') && !unit.trim().is_empty()).then_some(unit);
            }
            _ => {}
        }
    }
    None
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
    /// How it is drawn: colour, dash and marker, fixed by its position in the chart.
    mark: Mark,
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

/// The chart area that the series and bands are drawn in.
type Plot<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<TickedCoord, TickedCoord>>;

/// A chart's plottable series and the ranges they span in plot space.
struct Layout<'a> {
    prepared: Vec<Prepared<'a>>,
    xr: Option<(f64, f64)>,
    yr: Option<(f64, f64)>,
}

/// A chart's axes and plottable series, decided before anything is drawn.
struct Frame<'a> {
    layout: Layout<'a>,
    x: Axis,
    y: Axis,
}

impl<'a> Frame<'a> {
    /// Axes from the chart's own data (from its bands when no series has a plottable point).
    fn of(chart: &'a Chart) -> Self {
        let mut layout = prepare(chart);
        if layout.prepared.is_empty() {
            for b in &chart.bands {
                for v in [b.x0, b.x1] {
                    if let Some(p) = to_plot(v, chart.log_x) {
                        extend(&mut layout.xr, p);
                    }
                }
            }
        }
        let (xr, yr) = (layout.xr, layout.yr);
        Self::with_ranges(chart, layout, xr, yr)
    }

    /// Axes over the given plot-space ranges (shared by the panels of a figure).
    fn with_ranges(
        chart: &Chart,
        layout: Layout<'a>,
        xr: Option<(f64, f64)>,
        yr: Option<(f64, f64)>,
    ) -> Self {
        Self {
            layout,
            x: Axis::new(xr, chart.log_x),
            y: Axis::new(yr, chart.log_y),
        }
    }

    /// Plot-space point to pixels in `plot` (y grows downwards).
    fn to_pixel(&self, plot: &Rect, (x, y): (f64, f64)) -> (f64, f64) {
        let fx = (x - self.x.range.start) / (self.x.range.end - self.x.range.start);
        let fy = (y - self.y.range.start) / (self.y.range.end - self.y.range.start);
        (
            plot.x0 + fx * (plot.x1 - plot.x0),
            plot.y1 - fy * (plot.y1 - plot.y0),
        )
    }
}

/// A rectangle in pixels, `x0 <= x1`, `y0 <= y1` (y grows downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

/// The drawing area of one chart: the whole image, or one panel of a figure.
type Area<'b> = DrawingArea<SVGBackend<'b>, plotters::coord::Shift>;

/// Renders `chart` as an SVG document and returns its text.
///
/// Axis ranges come from the plottable series points with a 5% margin
/// (log axes: in decades, widened so that at least two decades are
/// labelled). Series without any plottable point are left out, legend
/// included. If no series has a plottable point the axes are still drawn,
/// with [`NO_DATA_NOTE`] in the middle. Each series is drawn in its own colour,
/// dash and marker, chosen by its position (see [`describe_style`]). A legend is
/// drawn when at least one series or band has a non-empty label: inside the plot
/// where its box covers no data point or line (preferring a place clear of the
/// bands), otherwise to the right of the plot, the image then being wider than
/// [`Chart::width`] by the legend's width.
///
/// # Errors
///
/// [`PlotError::InvalidSize`] for images smaller than
/// [`MIN_WIDTH`] × [`MIN_HEIGHT`], [`PlotError::LengthMismatch`] when a
/// series' `x` and `y` differ in length, and [`PlotError::Drawing`] if
/// plotters fails.
pub fn render_svg(chart: &Chart) -> Result<String, PlotError> {
    validate(chart)?;
    let frame = Frame::of(chart);
    let plan = legend::plan(chart, &frame)?;
    let mut svg = String::new();
    {
        let size = (chart.width + plan.extra_width(), chart.height);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        draw_chart(&root, chart, &frame, &plan)?;
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

/// The chart's builder on `area`: caption, margins and label areas.
fn build<'a, 'b>(
    area: &'a Area<'b>,
    chart: &Chart,
    frame: &Frame,
) -> Result<Plot<'a, 'b>, PlotError> {
    let mut builder = ChartBuilder::on(area);
    if !chart.title.is_empty() {
        let size = if chart.height < 450 { 17 } else { 22 };
        builder.caption(&chart.title, ("sans-serif", size));
    }
    builder
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(frame.x.coord(), frame.y.coord())
        .map_err(drawing)
}

/// Where the plot area of `chart` lies in an image of the chart's size, in pixels.
fn plot_rect(chart: &Chart, frame: &Frame) -> Result<Rect, PlotError> {
    let mut scratch = String::new();
    let root =
        SVGBackend::with_string(&mut scratch, (chart.width, chart.height)).into_drawing_area();
    let cc = build(&root, chart, frame)?;
    let (xs, ys) = cc.plotting_area().get_pixel_range();
    Ok(Rect {
        x0: f64::from(xs.start),
        y0: f64::from(ys.start),
        x1: f64::from(xs.end),
        y1: f64::from(ys.end),
    })
}

/// Draws `chart` into `cell`: the plot on its left `chart.width` pixels, the legend where
/// `plan` puts it.
fn draw_chart(
    cell: &Area<'_>,
    chart: &Chart,
    frame: &Frame,
    plan: &legend::Plan,
) -> Result<(), PlotError> {
    let (left, _) = cell.split_horizontally(chart.width);
    let mut cc = build(&left, chart, frame)?;
    draw_mesh(&mut cc, chart, &frame.x, &frame.y)?;
    draw_bands(&mut cc, chart, &frame.x, &frame.y)?;
    for p in &frame.layout.prepared {
        marks::draw_series(&cc, &p.segments, p.mark)?;
    }
    legend::draw(cell, plan)?;
    if frame.layout.prepared.is_empty() {
        let r = cc.plotting_area().get_pixel_range();
        let base = cell.get_base_pixel();
        let centre = (
            (r.0.start + r.0.end) / 2 - base.0,
            (r.1.start + r.1.end) / 2 - base.1,
        );
        let style = ("sans-serif", 18)
            .into_font()
            .color(&BLACK.mix(0.6))
            .pos(Pos::new(HPos::Center, VPos::Center));
        cell.draw(&Text::new(NO_DATA_NOTE, centre, style))
            .map_err(drawing)?;
    }
    Ok(())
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

/// A series' runs of plottable points in plot space; lines break between runs. A series of
/// more than [`MAX_POINTS`] points keeps each bin's extremes ([`decimate`]).
fn segments_of(s: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (&x, &y) in s.x.iter().zip(&s.y) {
        match (to_plot(x, log_x), to_plot(y, log_y)) {
            (Some(px), Some(py)) => current.push((px, py)),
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
    decimate::decimate(segments)
}

/// Every series reduced to its plottable runs of points, with the ranges they span.
fn prepare(chart: &Chart) -> Layout<'_> {
    let mut layout = Layout {
        prepared: Vec::new(),
        xr: None,
        yr: None,
    };
    for (i, s) in chart.series.iter().enumerate() {
        let segments = segments_of(s, chart.log_x, chart.log_y);
        for &(px, py) in segments.iter().flatten() {
            extend(&mut layout.xr, px);
            extend(&mut layout.yr, py);
        }
        if !segments.is_empty() {
            layout.prepared.push(Prepared {
                series: s,
                mark: Mark::of(i, s.style),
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

/// The plot-space span `(a, b)` of `band` clipped to the x axis, `None` when it is not
/// drawn (a non-finite edge, or nothing left after clipping).
fn band_span(band: &Band, log_x: bool, x_axis: &Axis) -> Option<(f64, f64)> {
    let (a, b) = (band.x0.min(band.x1), band.x0.max(band.x1));
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    let to_x = |v: f64| match (log_x, v <= 0.0) {
        (true, true) => f64::NEG_INFINITY,
        (true, false) => v.log10(),
        (false, _) => v,
    };
    let (pa, pb) = (
        to_x(a).max(x_axis.range.start),
        to_x(b).min(x_axis.range.end),
    );
    (pa < pb).then_some((pa, pb))
}

/// Fill colour of the `i`-th band.
fn band_colour(i: usize) -> RGBAColor {
    BAND_PALETTE[i % BAND_PALETTE.len()].mix(BAND_ALPHA)
}

/// The shaded bands, clipped to the x range.
fn draw_bands<'a, 'b: 'a>(
    cc: &mut Plot<'a, 'b>,
    chart: &Chart,
    x_axis: &Axis,
    y_axis: &Axis,
) -> Result<(), PlotError> {
    let (ylo, yhi) = (y_axis.range.start, y_axis.range.end);
    for (i, band) in chart.bands.iter().enumerate() {
        if let Some((pa, pb)) = band_span(band, chart.log_x, x_axis) {
            cc.draw_series(std::iter::once(Rectangle::new(
                [(pa, ylo), (pb, yhi)],
                band_colour(i).filled(),
            )))
            .map_err(drawing)?;
        }
    }
    Ok(())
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

    /// Numbers of the attribute `name` of an SVG element's text.
    fn attr(el: &str, name: &str) -> Option<f64> {
        let start = el.find(&format!(" {name}=\""))? + name.len() + 3;
        el[start..].split('"').next()?.parse().ok()
    }

    /// A box as `(x0, y0, x1, y1)`, pixels.
    type Corners = (f64, f64, f64, f64);

    /// The legend box of an SVG (its translucent white background) and every data mark
    /// drawn before it, as sampled pixel points: polyline pieces in a palette colour every
    /// half pixel, and circle centres.
    fn legend_and_data(svg: &str) -> (Corners, Vec<(f64, f64)>) {
        let at = svg
            .find("opacity=\"0.85\" fill=\"#FFFFFF\"")
            .expect("a legend");
        let el_start = svg[..at].rfind('<').unwrap();
        let el = &svg[el_start..at + 40];
        let (x, y) = (attr(el, "x").unwrap(), attr(el, "y").unwrap());
        let (w, h) = (attr(el, "width").unwrap(), attr(el, "height").unwrap());
        let palette: Vec<String> = PALETTE
            .iter()
            .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
            .collect();
        let mut pts = Vec::new();
        for el in svg[..el_start]
            .split('<')
            .filter(|e| palette.iter().any(|c| e.contains(c.as_str())))
        {
            if el.starts_with("circle") {
                pts.push((attr(el, "cx").unwrap(), attr(el, "cy").unwrap()));
            } else if let Some(list) = el.split("points=\"").nth(1) {
                let v: Vec<(f64, f64)> = list
                    .split('"')
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .map(|p| {
                        let (a, b) = p.split_once(',').unwrap();
                        (a.parse().unwrap(), b.parse().unwrap())
                    })
                    .collect();
                for pair in v.windows(2) {
                    let n = (2.0 * (pair[1].0 - pair[0].0).hypot(pair[1].1 - pair[0].1))
                        .ceil()
                        .max(1.0);
                    for k in 0..=n as usize {
                        let t = k as f64 / n;
                        pts.push((
                            pair[0].0 + t * (pair[1].0 - pair[0].0),
                            pair[0].1 + t * (pair[1].1 - pair[0].1),
                        ));
                    }
                }
            }
        }
        ((x, y, x + w, y + h), pts)
    }

    /// A rising line, a wave and two flat reference lines near the top, like the TNT
    /// peak-pressure charts: the only clear corner is the lower right.
    fn crowded_chart() -> Chart {
        let x: Vec<f64> = (0..=50).map(|k| f64::from(k) / 50.0).collect();
        let series = |label: &str, y: Vec<f64>, style| Series {
            label: label.into(),
            x: x.clone(),
            y,
            style,
        };
        Chart {
            title: "legend placement".into(),
            x_label: "t (s)".into(),
            y_label: "p (Pa)".into(),
            series: vec![
                series(
                    "rising",
                    x.iter().map(|v| 0.8 * v).collect(),
                    SeriesStyle::LineAndPoints,
                ),
                series(
                    "wave",
                    x.iter().map(|v| 0.55 + 0.1 * (9.0 * v).sin()).collect(),
                    SeriesStyle::Line,
                ),
                series("reference one", vec![1.0; x.len()], SeriesStyle::Dashed),
                series("reference two", vec![0.92; x.len()], SeriesStyle::Dashed),
            ],
            ..Chart::default()
        }
    }

    #[test]
    fn legend_box_covers_no_data() {
        let chart = crowded_chart();
        let svg = render_svg(&chart).unwrap();
        let ((x0, y0, x1, y1), pts) = legend_and_data(&svg);
        assert!(pts.len() > 1000, "{} sampled data points", pts.len());
        let under: Vec<_> = pts
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1)
            .collect();
        assert!(
            under.is_empty(),
            "legend {:?} covers {under:?}",
            (x0, y0, x1, y1)
        );
        // It is inside the plot (the image keeps its width), in the lower right.
        assert!(svg.starts_with("<svg width=\"800\""), "{}", &svg[..40]);
        assert!(x0 > 400.0 && y0 > 300.0, "{:?}", (x0, y0));
    }

    #[test]
    fn legend_goes_outside_when_no_place_is_clear() {
        // A zig-zag through the whole plot leaves no clear place for the box.
        let x: Vec<f64> = (0..=400).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 0.37).sin()).collect();
        let chart = Chart {
            series: vec![Series {
                label: "a series with a long name".into(),
                x,
                y,
                style: SeriesStyle::Line,
            }],
            ..Chart::default()
        };
        let svg = render_svg(&chart).unwrap();
        let ((x0, _, _, _), pts) = legend_and_data(&svg);
        let data_right = pts.iter().map(|p| p.0).fold(0.0, f64::max);
        assert!(
            x0 > data_right && x0 >= 800.0,
            "legend at {x0}, data to {data_right}"
        );
        let width = attr(&svg[..60], "width").unwrap();
        assert!(width > 800.0, "image widened to {width}");
    }

    #[test]
    fn units_are_read_from_the_closing_group() {
        assert_eq!(unit_of("rho (kg/m^3)"), Some("kg/m^3"));
        assert_eq!(unit_of("L1(f) (dimensionless)"), Some("dimensionless"));
        assert_eq!(unit_of("e (J/(kg K))"), Some("J/(kg K)"));
        assert_eq!(unit_of("L1(rho)"), None);
        assert_eq!(unit_of("rho"), None);
        assert_eq!(unit_of("p ( )"), None);
        assert_eq!(unit_of(""), None);
    }
}
