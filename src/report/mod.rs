//! Small helpers for markdown reports: tables and number formatting, and the report builder
//! that the studies' sections share.

pub mod class_grid;
pub mod plot;

use crate::measure::order::{OrderFit, observed_order};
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
}

/// Record an order fit under `key`: the slope and its 95 % interval in `metrics`
/// (`key`, `key.ci_low`, `key.ci_high`) with the pairwise orders (`key.pairwise.0`, coarse to
/// fine), the rounded triple in `golden`; returns the interval
/// (NaN when there are too few points for one).
pub(crate) fn record_order(
    metrics: &mut BTreeMap<String, f64>,
    golden: &mut serde_json::Map<String, serde_json::Value>,
    key: String,
    fit: &crate::measure::order::OrderFit,
) -> (f64, f64) {
    let (lo, hi) = fit.ci95.unwrap_or((f64::NAN, f64::NAN));
    metrics.insert(ci_low_key(&key), lo);
    metrics.insert(ci_high_key(&key), hi);
    for (k, o) in fit.pairwise.iter().enumerate() {
        metrics.insert(pairwise_key(&key, k), *o);
    }
    metrics.insert(key.clone(), fit.slope);
    golden.insert(
        key,
        serde_json::json!([round6(fit.slope), round6(lo), round6(hi)]),
    );
    (lo, hi)
}

/// The names [`record_order`] writes under `key` for a fit over `points` points: `key`,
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

/// A markdown table from a header and rows.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    out.push_str(&format!("| {} |\n", header.join(" | ")));
    out.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for row in rows {
        out.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    out
}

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

/// How an order-table row shows a fit (see [`Report::order_row`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderCells {
    /// Slope and 95 % interval to 3 decimals, then the pairwise orders to 2.
    WithPairwise,
    /// Slope and 95 % interval to 2 decimals.
    Brief,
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

    /// Append a markdown table (see [`table`]).
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.markdown.push_str(&table(header, rows));
    }

    /// Append a markdown table whose header is owned strings.
    pub fn table_owned(&mut self, header: &[String], rows: &[Vec<String>]) {
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        self.table(&header, rows);
    }

    /// Set a metric.
    pub fn metric(&mut self, key: impl Into<String>, value: f64) {
        self.metrics.insert(key.into(), value);
    }

    /// A metric's value, if set.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.metrics.get(key).copied()
    }

    /// A metric's value, NaN if not set.
    pub fn get_or_nan(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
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

    /// Record an order fit under `key` (see `studies::record_order`); returns its 95 %
    /// interval.
    pub fn order(&mut self, key: String, fit: &OrderFit) -> (f64, f64) {
        record_order(&mut self.metrics, &mut self.golden, key, fit)
    }

    /// Fit the observed order of `errors` against the spacings `h`, record it under `key`
    /// and return an order-table row: `lead`, the fit's cells (`cells`), `tail`; without a
    /// fit, `lead`, `no fit: <why>` and blanks for the rest.
    pub fn order_row(
        &mut self,
        key: String,
        h: &[f64],
        errors: &[f64],
        cells: OrderCells,
        lead: Vec<String>,
        tail: Vec<String>,
    ) -> Vec<String> {
        let mut row = lead;
        match observed_order(h, errors) {
            Ok(fit) => {
                let (lo, hi) = self.order(key, &fit);
                match cells {
                    OrderCells::WithPairwise => {
                        row.push(format!("{:.3}", fit.slope));
                        row.push(format!("[{lo:.3}, {hi:.3}]"));
                        row.push(
                            fit.pairwise
                                .iter()
                                .map(|o| format!("{o:.2}"))
                                .collect::<Vec<_>>()
                                .join(", "),
                        );
                    }
                    OrderCells::Brief => {
                        row.push(format!("{:.2}", fit.slope));
                        row.push(format!("[{lo:.2}, {hi:.2}]"));
                    }
                }
                row.extend(tail);
            }
            Err(e) => {
                let blanks = match cells {
                    OrderCells::WithPairwise => 2,
                    OrderCells::Brief => 1,
                } + tail.len();
                row.push(format!("no fit: {e}"));
                row.extend(std::iter::repeat_n(String::new(), blanks));
            }
        }
        row
    }

    /// The finished study result.
    pub fn finish(self) -> StudyResult {
        StudyResult {
            metrics: self.metrics,
            markdown: self.markdown,
            charts: self.charts,
            axes: self.axes,
            golden: serde_json::Value::Object(self.golden),
        }
    }
}

/// Values joined by `", "`, each formatted by `fmt`.
pub fn joined<T>(values: impl IntoIterator<Item = T>, fmt: impl Fn(T) -> String) -> String {
    values.into_iter().map(fmt).collect::<Vec<_>>().join(", ")
}
