//! Several states of one problem at different particle counts (`--input` repeated): each
//! measured as one state is, then the observed order of L1 of each field over them, by the fit
//! `verify` uses ([`crate::measure::order::observed_order`]: least squares of `ln L1` on
//! `ln(1/N)`, with its 95 % Student-t interval and the pairwise orders), and whether L1 falls
//! with N by the one order rule ([`crate::evaluation::order::order_verdict`], order at least 0).
//!
//! A series is refused when two states have the same N, or when a state is not of the problem
//! (its density at either end of its window is off the exact one by more than
//! [`PLATEAU_TOLERANCE`], relative: these are undisturbed or barely reached states, which a
//! state of another problem misses). A Riemann series is measured by one rule: if one state
//! needs the window of [`super::window`], all are measured in theirs.

use super::columns::Field;
use super::error::AssessError;
use super::ranked::{RankAsked, rank_section};
use super::scene::Target;
use super::{AssessRequest, Assessment, Loaded, finish, load};
use crate::evaluation::order::{OrderTarget, order_verdict};
use crate::evaluation::verdict::Verdict;
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::pipeline::Store;
use crate::problems::riemann_tube::Layout;
use crate::problems::riemann_tube::measure::QUANTITIES;
use crate::run::summary::RunSummary;

/// The largest relative difference of a state's density from the exact one at its window's
/// ends before the state is taken for a state of another problem.
pub const PLATEAU_TOLERANCE: f64 = 0.5;

/// The observed order of L1 of one field over a series.
#[derive(Debug, Clone)]
pub struct FieldOrder {
    /// The field (`rho`, `v`, `p`, `e`).
    pub q: &'static str,
    /// L1 per state, coarse to fine.
    pub l1: Vec<f64>,
    /// The fit of L1 against `1/N`.
    pub fit: Result<OrderFit, OrderError>,
    /// Whether L1 falls with N: order at least 0 by the interval rule.
    pub converges: Verdict,
}

/// A series measured: each state's assessment, coarse to fine, and the orders.
#[derive(Debug, Clone)]
pub struct Series {
    /// Each state's assessment (its summary and files), coarse to fine.
    pub states: Vec<Assessment>,
    /// Each state's `summary.json`, as one state's would be.
    pub summaries: Vec<serde_json::Value>,
    /// The orders of L1, per field of [`QUANTITIES`] (particle states only).
    pub orders: Vec<FieldOrder>,
    /// Each state's ranking section of the report (empty where not asked), coarse to fine.
    pub rankings: Vec<String>,
}

/// Read, check and measure every state of `reqs` (one per `--input`), and fit the orders;
/// each state ranked at its N when `asked` is [`RankAsked::Yes`] ([`rank_section`]), the
/// built-in runs read from and saved to `store` when given. A series is not ranked by
/// default: that runs every variant at every N of the series.
pub fn assess_series(
    reqs: &[AssessRequest],
    asked: RankAsked,
    store: Option<&Store>,
) -> Result<Series, AssessError> {
    let asked = match asked {
        RankAsked::Default => RankAsked::No,
        given => given,
    };
    let mut loaded = reqs.iter().map(load).collect::<Result<Vec<_>, _>>()?;
    if loaded.iter().any(on_external_tube) && !loaded.iter().all(on_external_tube) {
        let by_rule: Vec<AssessRequest> = reqs
            .iter()
            .map(|r| AssessRequest {
                by_rule: true,
                ..r.clone()
            })
            .collect();
        loaded = by_rule.iter().map(load).collect::<Result<Vec<_>, _>>()?;
    }
    let mut order: Vec<usize> = (0..loaded.len()).collect();
    order.sort_by_key(|&i| loaded[i].read.len);
    check_counts(reqs, &loaded, &order)?;
    for (req, l) in reqs.iter().zip(&loaded) {
        check_problem(req, l)?;
    }
    let mut states = Vec::new();
    let mut summaries = Vec::new();
    let mut rankings = Vec::new();
    for &i in &order {
        let label = reqs[i].label.clone().unwrap_or_else(|| "external".into());
        let a = finish(&loaded[i], &label);
        let mut summary = summary_json(&a);
        if let Some(section) = rank_section(&reqs[i], &loaded[i], &a, asked, store)? {
            summary["ranking"] = section.json;
            rankings.push(section.markdown);
        }
        summaries.push(summary);
        states.push(a);
    }
    let summaries_typed: Vec<&RunSummary> = states.iter().map(|a| &a.summary).collect();
    let orders = match loaded[0].target {
        Target::Function(_) => Vec::new(),
        _ => field_orders(&summaries_typed),
    };
    Ok(Series {
        states,
        summaries,
        orders,
        rankings,
    })
}

fn on_external_tube(l: &Loaded) -> bool {
    matches!(&l.target, Target::Riemann(s, _) if matches!(s.layout, Layout::External { .. }))
}

fn summary_json(a: &Assessment) -> serde_json::Value {
    let (_, text) = a
        .files
        .iter()
        .find(|(name, _)| name == "summary.json")
        .expect("an assessment writes summary.json");
    serde_json::from_str(text).expect("summary.json is JSON")
}

/// The files of state `i` as `--input` gave them.
fn input_text(req: &AssessRequest) -> String {
    let files: Vec<String> = req.inputs.iter().map(|p| p.display().to_string()).collect();
    files.join(",")
}

/// No two states at one N (`order`: the states by N).
fn check_counts(
    reqs: &[AssessRequest],
    loaded: &[Loaded],
    order: &[usize],
) -> Result<(), AssessError> {
    for w in order.windows(2) {
        let (a, b) = (w[0], w[1]);
        if loaded[a].read.len == loaded[b].read.len {
            return Err(AssessError::option(
                "--input",
                input_text(&reqs[b]),
                format!(
                    "this state has N = {}, as the state of --input {} has: the states of a series \
                     must differ in N",
                    loaded[b].read.len,
                    input_text(&reqs[a])
                ),
            ));
        }
    }
    Ok(())
}

/// A state of a Riemann series must be of the series' problem: its density at the first and
/// the last particle of its window within [`PLATEAU_TOLERANCE`] of the exact one there.
fn check_problem(req: &AssessRequest, l: &Loaded) -> Result<(), AssessError> {
    let Target::Riemann(scene, exact) = &l.target else {
        return Ok(());
    };
    let x = l.read.get(Field::X);
    let rho = l.read.get(Field::Rho);
    let inside: Vec<usize> = (0..l.read.len)
        .filter(|&i| x[i] >= l.region.lo && x[i] <= l.region.hi)
        .collect();
    for i in [inside.first(), inside.last()]
        .into_iter()
        .flatten()
        .copied()
    {
        let exact_rho = exact.sample_at(x[i], scene.x0, l.t).rho;
        if ((rho[i] - exact_rho) / exact_rho).abs() > PLATEAU_TOLERANCE {
            return Err(AssessError::option(
                "--input",
                input_text(req),
                format!(
                    "at x = {}, an end of its window, this state's density is {} where the \
                     problem's ({}) is {exact_rho}: more than {} off, relative; a series must \
                     hold states of one problem",
                    x[i], rho[i], scene.name, PLATEAU_TOLERANCE
                ),
            ));
        }
    }
    Ok(())
}

/// The order of L1 of each field over the summaries (coarse to fine), against `1/N`.
fn field_orders(summaries: &[&RunSummary]) -> Vec<FieldOrder> {
    let h: Vec<f64> = summaries.iter().map(|s| 1.0 / s.particles as f64).collect();
    let falls = OrderTarget {
        order: 0.0,
        refinements: 0,
    };
    QUANTITIES
        .iter()
        .map(|&q| {
            let l1: Vec<f64> = summaries
                .iter()
                .map(|s| s.errors.get(q).map_or(f64::NAN, |n| n.l1))
                .collect();
            let fit = observed_order(&h, &l1);
            let converges = match &fit {
                Ok(f) => {
                    let (lo, hi) = f.ci95.unwrap_or((f64::NAN, f64::NAN));
                    order_verdict((f.slope, lo, hi), h.len().saturating_sub(1), &falls)
                }
                Err(_) => Verdict::NotEstablished,
            };
            FieldOrder {
                q,
                l1,
                fit,
                converges,
            }
        })
        .collect()
}

impl FieldOrder {
    /// `{value, ci_low, ci_high, pairwise}` (`null` where there is no fit or interval).
    pub fn to_json(&self) -> serde_json::Value {
        match &self.fit {
            Ok(f) => serde_json::json!({
                "value": f.slope,
                "ci_low": f.ci95.map(|c| c.0),
                "ci_high": f.ci95.map(|c| c.1),
                "pairwise": f.pairwise,
                "converges": self.converges.text(),
            }),
            Err(e) => serde_json::json!({
                "value": null, "ci_low": null, "ci_high": null, "pairwise": [],
                "no_fit": e.to_string(),
            }),
        }
    }
}

impl Series {
    /// The series' `summary.json`: every state's summary (coarse to fine), the orders, and
    /// the fit's rule.
    pub fn summary(&self) -> serde_json::Value {
        let orders: serde_json::Map<String, serde_json::Value> = self
            .orders
            .iter()
            .map(|o| (o.q.to_string(), o.to_json()))
            .collect();
        let first = &self.states[0].summary;
        serde_json::json!({
            "schema_version": crate::run::summary::SUMMARY_SCHEMA_VERSION,
            "scene": first.scene,
            "scheme": first.scheme,
            "t_end": first.t_end,
            "particles": self.states.iter().map(|a| a.summary.particles).collect::<Vec<_>>(),
            "states": self.summaries,
            "orders": orders,
            "order_fit": "least squares of ln L1 on ln(1/N) over the states, 95 % Student-t \
                          interval of the slope (the fit verify uses); pairwise orders coarse \
                          to fine; converges: order at least 0 by the interval rule",
            "gspm": crate::run::provenance::BUILD.to_value(),
        })
    }
}
