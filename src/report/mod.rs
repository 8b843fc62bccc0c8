//! Small helpers for markdown reports: tables and number formatting, and the report builder
//! that the studies' sections share.

pub mod class_grid;
pub mod finding;
pub mod plot;
pub mod table;
use finding::Finding;

pub use table::{cell, table};

use plot::{Chart, ChartAxes, Panels, render_panels, render_svg, style_caption};

/// What a study produces.
#[derive(Debug, Clone, Default)]
pub struct StudyResult {
    /// Named figures that gates and claims refer to.
    pub metrics: BTreeMap<String, f64>,
    /// The report body (markdown, without the gate table, which `verify` adds).
    pub markdown: String,
    /// `(file name, SVG text)` of the charts the report links.
    pub charts: Vec<(String, String)>,
    /// The axis labels of every chart and panel in `charts` (for the units check).
    pub axes: Vec<ChartAxes>,
    /// A rounded, deterministic summary for golden snapshots.
    pub golden: serde_json::Value,
    /// What the index's opening summary takes from the study ([`crate::verify::studies::Study::findings`]).
    pub findings: Vec<Finding>,
}

/// The names [`crate::evaluation::order::record`] writes under `key` for a fit over `points` points: `key`,
/// `key.ci_low`, `key.ci_high` and `key.pairwise.0` .. `key.pairwise.{points - 2}`.
pub(crate) fn order_names(key: &str, points: usize) -> Vec<String> {
    let mut names = vec![key.to_string(), ci_low_key(key), ci_high_key(key)];
    names.extend((0..points.saturating_sub(1)).map(|k| pairwise_key(key, k)));
    names
}

/// The lower end of the 95 % interval of the metric `key`.
pub(crate) fn ci_low_key(key: &str) -> String {
    format!("{key}.ci_low")
}

/// The upper end of the 95 % interval of the metric `key`.
pub(crate) fn ci_high_key(key: &str) -> String {
    format!("{key}.ci_high")
}

/// The `k`-th pairwise order (coarse to fine) of the order `key`.
pub(crate) fn pairwise_key(key: &str, k: usize) -> String {
    format!("{key}.pairwise.{k}")
}

use std::collections::BTreeMap;

/// A number to 4 significant digits in scientific notation (`n/a` for NaN).
pub fn sci(v: f64) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v:.3e}")
    }
}

/// A number to `digits` decimals (`n/a` for NaN).
pub fn fixed(v: f64, digits: usize) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        format!("{v:.digits$}")
    }
}

/// Round to about 6 significant digits for golden snapshots.
pub fn round6(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 5 - v.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    (v * scale).round() / scale
}

/// A study's report under construction: its markdown, metrics, golden values and charts,
/// with the patterns the study sections share. [`Report::finish`] makes it a
/// [`StudyResult`].
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// The report body so far.
    pub markdown: String,
    /// Named figures that gates and claims refer to.
    pub metrics: BTreeMap<String, f64>,
    /// The rounded summary for golden snapshots.
    pub golden: serde_json::Map<String, serde_json::Value>,
    /// `(file name, SVG text)` of the charts the report links.
    pub charts: Vec<(String, String)>,
    /// The axis labels of every chart and panel in `charts`.
    pub axes: Vec<ChartAxes>,
}

impl Report {
    /// An empty report.
    pub fn new() -> Self {
        Self::default()
    }

    /// A report whose body starts with `text`.
    pub fn starting_with(text: impl Into<String>) -> Self {
        Self {
            markdown: text.into(),
            ..Self::default()
        }
    }

    /// Append markdown text.
    pub fn push(&mut self, text: &str) {
        self.markdown.push_str(text);
    }

    /// Append a markdown table, every cell escaped (see [`table`]).
    pub fn table<S: AsRef<str>>(&mut self, header: &[S], rows: &[Vec<String>]) {
        self.markdown.push_str(&table(header, rows));
    }

    /// Set a metric.
    pub fn metric(&mut self, key: impl Into<String>, value: f64) {
        self.metrics.insert(key.into(), value);
    }

    /// Set a golden value.
    pub fn golden(&mut self, key: impl Into<String>, value: serde_json::Value) {
        self.golden.insert(key.into(), value);
    }

    /// Render `chart` into `file` and link it under its title; a chart that cannot be
    /// rendered is left out.
    pub fn chart(&mut self, chart: &Chart, file: &str) {
        let link = format!("![{}]({file})\n\n", chart.title);
        self.chart_with(chart, file, &link);
    }

    /// Render `chart` into `file` and append `link` (the markdown that shows it), then, when
    /// series of the chart lie on one another, the sentence that says how to tell them apart
    /// ([`style_caption`]); a chart that cannot be rendered is left out, link included.
    pub fn chart_with(&mut self, chart: &Chart, file: &str, link: &str) {
        if let Ok(svg) = render_svg(chart) {
            self.markdown.push_str(link);
            if let Some(caption) = style_caption(chart) {
                self.markdown.push_str(&format!("*{caption}*\n\n"));
            }
            self.charts.push((file.to_string(), svg));
            self.axes.push(ChartAxes::of(chart, file));
        }
    }

    /// Render the small multiples `panels` into `file` and link them under their title;
    /// a figure that cannot be rendered is left out.
    pub fn panels(&mut self, panels: &Panels, file: &str) {
        if let Ok(svg) = render_panels(panels) {
            self.markdown
                .push_str(&format!("![{}]({file})\n\n", panels.title));
            self.charts.push((file.to_string(), svg));
            self.axes
                .extend(panels.panels.iter().map(|c| ChartAxes::of(c, file)));
        }
    }

    /// The finished study result.
    pub fn finish(self) -> StudyResult {
        StudyResult {
            metrics: self.metrics,
            markdown: self.markdown,
            charts: self.charts,
            axes: self.axes,
            golden: serde_json::Value::Object(self.golden),
            findings: vec![],
        }
    }
}

/// Values joined by `", "`, each formatted by `fmt`.
pub fn joined<T>(values: impl IntoIterator<Item = T>, fmt: impl Fn(T) -> String) -> String {
    values.into_iter().map(fmt).collect::<Vec<_>>().join(", ")
}
