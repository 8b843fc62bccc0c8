//! Small multiples: several charts as panels of one SVG on shared axes, so that each
//! series can be read against the reference without the others in the way.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Chart, Frame, PlotError, drawing, extend, legend, prepare, validate};

/// Height of the figure's title strip, pixels.
const TITLE_STRIP: u32 = 40;

/// A figure of panels laid out row by row, `columns` to a row.
///
/// Every panel is a complete [`Chart`] (its own title, axis labels, series, bands and
/// legend); all panels share one x range and one y range, the union of their data, so their
/// shapes compare at a glance.
#[derive(Debug, Clone, PartialEq)]
pub struct Panels {
    /// The figure's title, above the panels.
    pub title: String,
    /// The panels, in reading order; all of one size and with the same log flags.
    pub panels: Vec<Chart>,
    /// Panels per row, at least 1.
    pub columns: usize,
}

/// Why `p` cannot be laid out, if it cannot.
fn check(p: &Panels) -> Result<(), PlotError> {
    let bad = |why: &str| Err(PlotError::Drawing(format!("panels: {why}")));
    let Some(first) = p.panels.first() else {
        return bad("no panel");
    };
    if p.columns == 0 {
        return bad("zero columns");
    }
    for c in &p.panels {
        validate(c)?;
        if (c.width, c.height, c.log_x, c.log_y)
            != (first.width, first.height, first.log_x, first.log_y)
        {
            return bad("panels differ in size or in their log axes");
        }
    }
    Ok(())
}

/// Renders `p` as one SVG document: the title, then the panels on shared axes, each laid out
/// as [`super::render_svg`] lays out a chart (a panel whose legend finds no clear place inside
/// its plot gets it on the right, and every column is widened alike).
///
/// # Errors
///
/// [`PlotError::Drawing`] for a figure without panels, with zero columns or with panels of
/// different sizes or log axes, and the errors of [`super::render_svg`] for a bad panel.
pub fn render_panels(p: &Panels) -> Result<String, PlotError> {
    check(p)?;
    let (mut xr, mut yr) = (None, None);
    for c in &p.panels {
        let l = prepare(c);
        for (acc, r) in [(&mut xr, l.xr), (&mut yr, l.yr)] {
            if let Some((lo, hi)) = r {
                extend(acc, lo);
                extend(acc, hi);
            }
        }
    }
    let frames: Vec<Frame> = p
        .panels
        .iter()
        .map(|c| Frame::with_ranges(c, prepare(c), xr, yr))
        .collect();
    let mut plans = p
        .panels
        .iter()
        .zip(&frames)
        .map(|(c, f)| legend::plan(c, f))
        .collect::<Result<Vec<_>, _>>()?;
    // One legend under the title when every panel's would say the same.
    let shared = legend::Plan::all_alike(&plans).then(|| plans[0].clone());
    let strip = match shared {
        Some(_) => TITLE_STRIP + legend::Plan::across_height(),
        None => TITLE_STRIP,
    };
    if shared.is_some() {
        plans = plans.iter().map(|_| legend::Plan::none()).collect();
    }
    let extra = plans
        .iter()
        .map(legend::Plan::extra_width)
        .max()
        .unwrap_or(0);
    let (w, h) = (p.panels[0].width + extra, p.panels[0].height);
    let rows = p.panels.len().div_ceil(p.columns);
    let size = (w * p.columns as u32, strip + h * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let (top, body) = root.split_vertically(strip);
        let style = ("sans-serif", 22)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        top.draw(&Text::new(
            p.title.as_str(),
            (size.0 as i32 / 2, TITLE_STRIP as i32 / 2),
            style,
        ))
        .map_err(drawing)?;
        if let Some(plan) = &shared {
            let row = plan.across(f64::from(size.0) / 2.0, f64::from(TITLE_STRIP) - 4.0);
            legend::draw(&top, &row)?;
        }
        for (k, ((c, f), plan)) in p.panels.iter().zip(&frames).zip(&plans).enumerate() {
            let (row, col) = ((k / p.columns) as u32, (k % p.columns) as u32);
            let cell = body.clone().shrink((col * w, row * h), (w, h));
            super::draw_chart(&cell, c, f, plan)?;
        }
        root.present().map_err(drawing)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plot::{Series, SeriesStyle};

    fn panel(title: &str, scale: f64) -> Chart {
        Chart {
            title: title.into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: vec![Series {
                label: title.into(),
                x: vec![0.0, 1.0, 2.0],
                y: vec![0.0, scale, 0.0],
                style: SeriesStyle::LineAndPoints,
            }],
            width: 400,
            height: 300,
            ..Chart::default()
        }
    }

    #[test]
    fn panels_share_axes_and_render_every_title() {
        let fig = Panels {
            title: "figure".into(),
            panels: vec![panel("one", 1.0), panel("two", 10.0), panel("three", 5.0)],
            columns: 2,
        };
        let svg = render_panels(&fig).unwrap();
        for t in ["figure", "one", "two", "three"] {
            assert!(svg.contains(t), "missing {t}");
        }
        assert!(
            svg.starts_with("<svg width=\"800\" height=\"640\""),
            "{}",
            &svg[..60]
        );
        assert_eq!(svg, render_panels(&fig).unwrap(), "deterministic");
        // Shared y axis: the 10 of the second panel is a tick label of all three.
        assert_eq!(
            svg.matches(">\n10\n<").count(),
            3,
            "every panel labels y = 10"
        );
    }

    #[test]
    fn alike_legends_are_drawn_once_for_the_figure() {
        let mut panels = vec![panel("one", 1.0), panel("two", 10.0)];
        for c in &mut panels {
            c.series[0].label = "run".into();
        }
        let fig = Panels {
            title: "figure".into(),
            panels,
            columns: 2,
        };
        let svg = render_panels(&fig).unwrap();
        assert_eq!(
            svg.matches(">\nrun\n<").count(),
            1,
            "one shared legend entry"
        );
        assert_eq!(svg.matches("opacity=\"0.85\" fill=\"#FFFFFF\"").count(), 1);
    }

    #[test]
    fn bad_figures_are_refused() {
        let empty = Panels {
            title: String::new(),
            panels: vec![],
            columns: 1,
        };
        assert!(render_panels(&empty).is_err());
        let mut mixed = Panels {
            title: String::new(),
            panels: vec![panel("a", 1.0), panel("b", 1.0)],
            columns: 0,
        };
        assert!(render_panels(&mixed).is_err());
        mixed.columns = 1;
        mixed.panels[1].log_y = true;
        assert!(render_panels(&mixed).is_err());
    }
}
