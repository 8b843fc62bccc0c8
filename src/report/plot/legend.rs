//! Where a chart's legend goes, computed from the data: the first of nine places inside the
//! plot whose box covers no data point and no line (clear of the shaded bands if one such
//! place is), otherwise a column to the right of the plot.

use plotters::prelude::*;

use super::marks::{Mark, draw_swatch};
use super::{Area, Chart, Frame, PlotError, Rect, band_colour, band_span, drawing, plot_rect};

/// Height of one legend row, pixels.
const ROW: f64 = 18.0;
/// Padding inside the legend box, pixels.
const PAD: f64 = 6.0;
/// Width of a swatch and the gap after it, pixels.
const SWATCH: f64 = 34.0;
/// Estimated width of one character of the 14 px legend font, pixels (no font is read).
const CHAR: f64 = 7.2;
/// Distance of the legend from the plot's edges, pixels.
const INSET: f64 = 6.0;
/// How far from the box a point or line still counts as under it (line width, markers).
const CLEARANCE: f64 = 4.0;

/// What a legend row shows before its label.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Swatch {
    Band(usize),
    Series(Mark),
}

/// Where the legend goes and what it holds.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    entries: Vec<(Swatch, String)>,
    /// The box in the cell's pixels; `None` without entries.
    pub(super) rect: Option<Rect>,
    /// Whether the box is outside the plot, to its right.
    pub(super) outside: bool,
    /// Whether the rows are laid out side by side (a figure's shared legend).
    across: bool,
}

/// Gap between two entries of a legend laid out across, pixels.
const ACROSS_GAP: f64 = 18.0;

impl Plan {
    /// No legend.
    pub(super) fn none() -> Self {
        Self {
            entries: Vec::new(),
            rect: None,
            outside: false,
            across: false,
        }
    }

    /// Whether every plan of `plans` holds the same rows (then one legend serves them all).
    pub(super) fn all_alike(plans: &[Plan]) -> bool {
        plans
            .first()
            .is_some_and(|p| !p.entries.is_empty() && plans.iter().all(|q| q.entries == p.entries))
    }

    /// Height of this plan's rows laid out across, pixels.
    pub(super) fn across_height() -> u32 {
        (2.0 * PAD + ROW) as u32
    }

    /// This plan's rows laid out side by side, centred on `centre_x`, top at `y0`.
    pub(super) fn across(&self, centre_x: f64, y0: f64) -> Self {
        let width: f64 = self
            .entries
            .iter()
            .map(|e| SWATCH + CHAR * e.1.chars().count() as f64 + ACROSS_GAP)
            .sum::<f64>()
            - ACROSS_GAP
            + 2.0 * PAD;
        Self {
            entries: self.entries.clone(),
            rect: Some(Rect {
                x0: centre_x - 0.5 * width,
                y0,
                x1: centre_x + 0.5 * width,
                y1: y0 + 2.0 * PAD + ROW,
            }),
            outside: false,
            across: true,
        }
    }

    /// Extra image width the legend needs beyond [`Chart::width`].
    pub(super) fn extra_width(&self) -> u32 {
        match (self.outside, self.rect) {
            (true, Some(r)) => (r.x1 - r.x0 + 2.0 * INSET).ceil() as u32,
            _ => 0,
        }
    }
}

/// The legend rows: labelled bands that are drawn, then labelled series that have points.
fn entries(chart: &Chart, frame: &Frame) -> Vec<(Swatch, String)> {
    let bands = chart
        .bands
        .iter()
        .enumerate()
        .filter(|(_, b)| !b.label.is_empty() && band_span(b, chart.log_x, &frame.x).is_some());
    let mut rows: Vec<(Swatch, String)> = bands
        .map(|(i, b)| (Swatch::Band(i), b.label.clone()))
        .collect();
    rows.extend(
        frame
            .layout
            .prepared
            .iter()
            .filter(|p| !p.series.label.is_empty())
            .map(|p| (Swatch::Series(p.mark), p.series.label.clone())),
    );
    rows
}

/// The legend box's size in pixels.
fn size(rows: &[(Swatch, String)]) -> (f64, f64) {
    let chars = rows.iter().map(|r| r.1.chars().count()).max().unwrap_or(0);
    (
        2.0 * PAD + SWATCH + CHAR * chars as f64,
        2.0 * PAD + ROW * rows.len() as f64,
    )
}

/// The nine places inside `plot` for a `w` × `h` box, in order of preference: the upper
/// corners, the lower corners, the top and bottom middles, the sides, the centre.
fn candidates(plot: &Rect, (w, h): (f64, f64)) -> Vec<Rect> {
    let xs = [
        plot.x1 - INSET - w,
        plot.x0 + INSET,
        0.5 * (plot.x0 + plot.x1 - w),
    ];
    let ys = [
        plot.y0 + INSET,
        plot.y1 - INSET - h,
        0.5 * (plot.y0 + plot.y1 - h),
    ];
    let order = [
        (0, 0),
        (1, 0),
        (0, 1),
        (1, 1),
        (2, 0),
        (2, 1),
        (0, 2),
        (1, 2),
        (2, 2),
    ];
    order
        .iter()
        .map(|&(i, j)| Rect {
            x0: xs[i],
            y0: ys[j],
            x1: xs[i] + w,
            y1: ys[j] + h,
        })
        .filter(|r| r.x0 >= plot.x0 && r.x1 <= plot.x1 && r.y0 >= plot.y0 && r.y1 <= plot.y1)
        .collect()
}

/// Whether the segment `a`–`b` meets `r` (Liang–Barsky clipping).
pub(super) fn segment_meets(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// How many of the chart's points and line pieces lie under `r` (widened by the clearance).
pub(super) fn hits(frame: &Frame, plot: &Rect, r: &Rect) -> usize {
    let wide = Rect {
        x0: r.x0 - CLEARANCE,
        y0: r.y0 - CLEARANCE,
        x1: r.x1 + CLEARANCE,
        y1: r.y1 + CLEARANCE,
    };
    let mut n = 0;
    for p in &frame.layout.prepared {
        for seg in &p.segments {
            let px: Vec<(f64, f64)> = seg.iter().map(|&q| frame.to_pixel(plot, q)).collect();
            n += px.iter().filter(|q| segment_meets(**q, **q, &wide)).count();
            if p.mark.line.is_some() {
                n += px
                    .windows(2)
                    .filter(|w| segment_meets(w[0], w[1], &wide))
                    .count();
            }
        }
    }
    n
}

/// How many pixels of the shaded bands' width lie under `r`.
fn band_cover(chart: &Chart, frame: &Frame, plot: &Rect, r: &Rect) -> f64 {
    chart
        .bands
        .iter()
        .filter_map(|b| band_span(b, chart.log_x, &frame.x))
        .map(|(a, b)| {
            let (pa, pb) = (
                frame.to_pixel(plot, (a, frame.y.range.start)).0,
                frame.to_pixel(plot, (b, frame.y.range.start)).0,
            );
            (pb.min(r.x1) - pa.max(r.x0)).max(0.0)
        })
        .sum()
}

/// The legend of `chart`: its rows and where they go (see the module doc).
pub(super) fn plan(chart: &Chart, frame: &Frame) -> Result<Plan, PlotError> {
    let rows = entries(chart, frame);
    if rows.is_empty() {
        return Ok(Plan::none());
    }
    let plot = plot_rect(chart, frame)?;
    let (w, h) = size(&rows);
    let clear: Vec<Rect> = candidates(&plot, (w, h))
        .into_iter()
        .filter(|r| hits(frame, &plot, r) == 0)
        .collect();
    let inside = clear
        .iter()
        .find(|r| band_cover(chart, frame, &plot, r) == 0.0)
        .or(clear.first());
    let (rect, outside) = match inside {
        Some(r) => (*r, false),
        None => {
            let x0 = f64::from(chart.width) + INSET;
            let rect = Rect {
                x0,
                y0: plot.y0,
                x1: x0 + w,
                y1: plot.y0 + h,
            };
            (rect, true)
        }
    };
    Ok(Plan {
        entries: rows,
        rect: Some(rect),
        outside,
        across: false,
    })
}

/// Draws the legend of `plan` into `cell`.
pub(super) fn draw(cell: &Area<'_>, plan: &Plan) -> Result<(), PlotError> {
    let Some(r) = plan.rect else {
        return Ok(());
    };
    let px = |v: f64| v.round() as i32;
    cell.draw(&Rectangle::new(
        [(px(r.x0), px(r.y0)), (px(r.x1), px(r.y1))],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(drawing)?;
    cell.draw(&Rectangle::new(
        [(px(r.x0), px(r.y0)), (px(r.x1), px(r.y1))],
        BLACK.mix(0.4),
    ))
    .map_err(drawing)?;
    let mut at = (r.x0 + PAD, r.y0 + PAD + 0.5 * ROW);
    for (swatch, label) in &plan.entries {
        let (x, y) = (px(at.0 + 12.0), px(at.1));
        let text_x = px(at.0 + SWATCH);
        if plan.across {
            at.0 += SWATCH + CHAR * label.chars().count() as f64 + ACROSS_GAP;
        } else {
            at.1 += ROW;
        }
        match swatch {
            Swatch::Band(i) => cell
                .draw(&Rectangle::new(
                    [(x - 8, y - 6), (x + 8, y + 6)],
                    band_colour(*i).filled(),
                ))
                .map_err(drawing)?,
            Swatch::Series(mark) => draw_swatch(cell, (x, y), *mark)?,
        }
        let style = ("sans-serif", 14).into_font().color(&BLACK).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        cell.draw(&Text::new(label.as_str(), (text_x, y), style))
            .map_err(drawing)?;
    }
    Ok(())
}
