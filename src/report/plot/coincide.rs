//! Series drawn on top of one another: which pairs of a chart coincide to within a pixel,
//! and the caption sentence that tells the reader how to tell them apart.

use super::{Chart, Frame, PlotError, Rect, plot_rect, segments_of, to_plot, validate};
use crate::report::plot::marks::Mark;

/// Two series of a chart that lie on one another at most of their points.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coincidence {
    /// Index of the series drawn first (underneath).
    pub under: usize,
    /// Index of the series drawn later (on top).
    pub over: usize,
    /// Points at which the two are within one pixel of each other in both x and y.
    pub points: usize,
    /// Points of the series (both have the same number).
    pub of: usize,
}

/// Pairs of series of `chart` with the same number of points that lie within one pixel of
/// each other (at the chart's size, on its axes) at half of their points or more.
///
/// # Errors
///
/// Those of [`super::render_svg`] for an invalid chart.
pub fn coincidences(chart: &Chart) -> Result<Vec<Coincidence>, PlotError> {
    validate(chart)?;
    let frame = Frame::of(chart);
    let plot = plot_rect(chart, &frame)?;
    let mut found = Vec::new();
    let drawn: Vec<usize> = (0..chart.series.len())
        .filter(|&i| !segments_of(&chart.series[i], chart.log_x, chart.log_y).is_empty())
        .collect();
    for (k, &a) in drawn.iter().enumerate() {
        for &b in &drawn[k + 1..] {
            if let Some(c) = pair(chart, &frame, &plot, a, b) {
                found.push(c);
            }
        }
    }
    Ok(found)
}

/// Series `a` and `b` as a coincidence, if they are one.
fn pair(chart: &Chart, frame: &Frame, plot: &Rect, a: usize, b: usize) -> Option<Coincidence> {
    let (sa, sb) = (&chart.series[a], &chart.series[b]);
    if sa.x.len() != sb.x.len() || sa.x.is_empty() {
        return None;
    }
    let pixel = |x: f64, y: f64| {
        let p = (to_plot(x, chart.log_x)?, to_plot(y, chart.log_y)?);
        Some(frame.to_pixel(plot, p))
    };
    let points = (0..sa.x.len())
        .filter(
            |&i| match (pixel(sa.x[i], sa.y[i]), pixel(sb.x[i], sb.y[i])) {
                (Some(p), Some(q)) => (p.0 - q.0).abs() <= 1.0 && (p.1 - q.1).abs() <= 1.0,
                _ => false,
            },
        )
        .count();
    (2 * points >= sa.x.len()).then_some(Coincidence {
        under: a,
        over: b,
        points,
        of: sa.x.len(),
    })
}

/// A caption sentence for each coincidence of `chart` naming both series and their looks,
/// e.g. `CSPM (green dotted line with filled triangles) lies under GSPM (...) to within a
/// pixel at 36 of 40 points.`; `None` when no series coincide (or the chart is invalid).
#[must_use]
pub fn style_caption(chart: &Chart) -> Option<String> {
    let found = coincidences(chart).ok()?;
    let name = |i: usize| {
        let s = &chart.series[i];
        let label = if s.label.is_empty() {
            format!("series {}", i + 1)
        } else {
            s.label.clone()
        };
        format!("{label} ({})", Mark::of(i, s.style).words())
    };
    let sentences: Vec<String> = found
        .iter()
        .map(|c| {
            format!(
                "{} lies under {} to within a pixel at {} of {} points.",
                name(c.under),
                name(c.over),
                c.points,
                c.of
            )
        })
        .collect();
    (!sentences.is_empty()).then(|| sentences.join(" "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plot::{Series, SeriesStyle};

    fn line(label: &str, y: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            x: (0..y.len()).map(|i| i as f64).collect(),
            y,
            style: SeriesStyle::LineAndPoints,
        }
    }

    #[test]
    fn identical_series_are_found_and_captioned() {
        let base: Vec<f64> = (0..40).map(|i| (i as f64 * 0.2).sin()).collect();
        // the third differs from the second at 4 of 40 points by a quarter of the range
        let mut near = base.clone();
        for v in near.iter_mut().take(4) {
            *v += 0.5;
        }
        let other: Vec<f64> = base.iter().map(|v| v + 1.0).collect();
        let chart = Chart {
            series: vec![line("A", other), line("B", base), line("C", near)],
            ..Chart::default()
        };
        let found = coincidences(&chart).unwrap();
        assert_eq!(
            found,
            vec![Coincidence {
                under: 1,
                over: 2,
                points: 36,
                of: 40
            }]
        );
        let caption = style_caption(&chart).unwrap();
        assert!(caption.starts_with("B (orange dashed line with open squares) lies under C"));
        assert!(caption.ends_with("at 36 of 40 points."), "{caption}");
    }

    #[test]
    fn distinct_series_give_no_caption() {
        let chart = Chart {
            series: vec![
                line("A", vec![0.0, 1.0, 2.0]),
                line("B", vec![2.0, 1.5, 0.0]),
            ],
            ..Chart::default()
        };
        assert_eq!(style_caption(&chart), None);
    }
}
