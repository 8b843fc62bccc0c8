//! The refinement study `N = 400 k`: L1 errors, their observed orders and the work per
//! run.

use super::params::Params;
use super::runs::{Case, cases, planned_all};
use crate::evaluation::order;
use crate::evaluation::verdict::Verdict;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::measure::{QUANTITIES, ShockMetrics};
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, joined, sci};
use crate::verify::studies::StudyRuns;
use crate::verify::studies::riemann_case::{QuantityOrder, l1_orders};
use crate::verify::studies::{MetricNames, StudyError};
use std::collections::BTreeMap;

/// One refinement series: its variants, factors, and the names of its metrics and chart.
pub(super) struct Refinement<'a> {
    /// The study's parameters (each variant's step).
    pub(super) params: &'a Params,
    pub(super) variants: &'a [Method],
    factors: &'a [usize],
    /// Prefix of the metric names (`""` or `"long."`).
    prefix: &'static str,
    /// The chart's file name (the study's name, then the series').
    chart: String,
}

impl<'a> Refinement<'a> {
    pub(super) fn standard(p: &'a Params, study: &str) -> Self {
        Self {
            params: p,
            variants: &p.refinement_variants,
            factors: &p.refinement,
            prefix: "",
            chart: format!("{study}-refinement.svg"),
        }
    }

    pub(super) fn long(p: &'a Params, study: &str) -> Self {
        Self {
            params: p,
            variants: &p.long_refinement_variants,
            factors: &p.long_refinement,
            prefix: "long.",
            chart: format!("{study}-long-refinement.svg"),
        }
    }
}

impl Refinement<'_> {
    /// The metric of the observed order of L1(`q`) of variant `v`.
    fn order_key(&self, v: &str, q: &str) -> String {
        format!("{}{v}.order.{q}", self.prefix)
    }

    /// The metrics of the series: each variant's orders, over the runs that reached the end.
    pub(super) fn metrics(&self, m: &mut MetricNames) {
        for v in self.variants.iter().map(Method::to_string) {
            for q in QUANTITIES {
                m.order(&self.order_key(&v, q), self.factors.len());
            }
        }
    }

    /// Each variant at each factor `k`.
    pub(super) fn jobs(&self) -> Vec<(Method, usize)> {
        self.variants
            .iter()
            .flat_map(|v| self.factors.iter().map(move |&k| (*v, k)))
            .collect()
    }
}

/// What one refinement series found: each variant's runs, L1 errors and observed orders.
pub(super) struct RefinementResult {
    /// Per variant, in the series' order.
    pub(super) variants: Vec<VariantRefinement>,
}

/// One variant over the refinement.
pub(super) struct VariantRefinement {
    /// Its name.
    pub(super) name: String,
    /// Its run at each factor `k`.
    pub(super) runs: Vec<(usize, Case)>,
    /// How many reached the end.
    pub(super) reached: usize,
    /// L1(rho) against N over the runs that reached the end (the chart's series).
    pub(super) l1_rho: Series,
    /// The observed order of each quantity ([`QUANTITIES`]).
    pub(super) orders: Vec<QuantityOrder>,
}

impl RefinementResult {
    /// The observed order of L1(rho) of variant `v` (NaN without a fit).
    pub(super) fn order_rho(&self, v: &str) -> Order {
        self.variants
            .iter()
            .filter(|r| r.name == v)
            .flat_map(|r| &r.orders)
            .filter(|o| o.q == "rho")
            .filter_map(|o| o.fit.as_ref().ok())
            .map(|f| {
                let (lo, hi) = f.ci95.unwrap_or((f64::NAN, f64::NAN));
                Order {
                    slope: f.slope,
                    lo,
                    hi,
                }
            })
            .next_back()
            .unwrap_or(Order::NONE)
    }
}

/// An observed order with its 95 % interval (NaN where not fitted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Order {
    /// The least-squares slope.
    pub(super) slope: f64,
    /// The 95 % interval.
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Order {
    /// Not fitted.
    pub(super) const NONE: Order = Order {
        slope: f64::NAN,
        lo: f64::NAN,
        hi: f64::NAN,
    };

    /// `slope [lo, hi]` to 2 decimals.
    pub(super) fn text(self) -> String {
        format!("{:.2} [{:.2}, {:.2}]", self.slope, self.lo, self.hi)
    }

    /// Whether the error falls with N: the order target "at least 0" by the one interval rule
    /// ([`order::order_verdict`]; without an interval, not established).
    pub(super) fn converges(self) -> Verdict {
        let falls = order::OrderTarget {
            order: 0.0,
            refinements: 0,
        };
        order::order_verdict((self.slope, self.lo, self.hi), 0, &falls)
    }
}

/// N = 400 k: every variant's runs, L1 errors and observed orders.
pub(super) fn refinement(p: &Refinement, runs: &StudyRuns) -> Result<RefinementResult, StudyError> {
    let jobs = p.jobs();
    let results = cases(p.params, &jobs, |k| RiemannScene::paper(*k), runs);
    let mut by_variant: BTreeMap<String, Vec<(usize, Case)>> = BTreeMap::new();
    for ((v, k), result) in jobs.iter().zip(results) {
        by_variant
            .entry(v.to_string())
            .or_default()
            .push((*k, result?));
    }
    let variants = p
        .variants
        .iter()
        .map(Method::to_string)
        .map(|v| {
            let runs = by_variant.remove(&v).unwrap_or_default();
            variant_refinement(v, runs)
        })
        .collect();
    Ok(RefinementResult { variants })
}

/// One variant's L1 errors over the runs that reached the end, and their orders.
fn variant_refinement(name: String, runs: Vec<(usize, Case)>) -> VariantRefinement {
    let ok: Vec<(usize, &ShockMetrics)> = runs
        .iter()
        .filter_map(|(k, c)| c.metrics.as_ref().map(|m| (*k, m)))
        .collect();
    let l1_rho = Series {
        label: name.clone(),
        x: ok.iter().map(|(k, _)| 400.0 * *k as f64).collect(),
        y: ok.iter().map(|(_, m)| m.errors["rho"].l1).collect(),
        style: SeriesStyle::LineAndPoints,
    };
    let measured: Vec<(f64, &ShockMetrics)> =
        ok.iter().map(|(k, m)| (0.015 / *k as f64, *m)).collect();
    let orders = l1_orders(&measured, &QUANTITIES);
    let reached = ok.len();
    VariantRefinement {
        name,
        runs,
        reached,
        l1_rho,
        orders,
    }
}

/// N = 400 k: observed orders, the L1(rho) chart and the cost of each run.
pub(super) fn refinement_section(r: &mut Report, p: &Refinement, result: &RefinementResult) {
    r.push(&format!(
        "\n## Refinement N = {PAPER_PARTICLES} k, k = {:?}\n\nh and dt scale by 1/k (`gspm run shock-tube --particles N`). Order: least-squares slope of log L1 against log h with its 95 % confidence interval (Student t), then the pairwise orders. At fixed h/dx the kernel's lattice sums leave an error that does not shrink with N; docs/shock-tube-order-floor.md measures how it sets SPH's floor on this tube.\n\n",
        p.factors
    ));
    let mut rows = Vec::new();
    let mut work_rows = Vec::new();
    for variant in &result.variants {
        let v = &variant.name;
        work_rows.extend(variant.runs.iter().map(|(k, c)| work_row(v, *k, c)));
        for o in &variant.orders {
            rows.push(order::fitted_row(
                r,
                p.order_key(v, o.q),
                &o.fit,
                order::OrderCells::WithPairwise,
                vec![format!("`{v}`"), o.q.into(), format!("{}", variant.reached)],
                vec![joined(&o.l1, |e| sci(*e))],
            ));
        }
    }
    r.table(
        &[
            "variant",
            "q",
            "runs",
            "order",
            "95 % CI",
            "pairwise",
            "L1 per resolution",
        ],
        &rows,
    );
    let chart = Chart {
        title: "Shock tube: L1(rho) in the window against N".into(),
        x_label: "N (particles)".into(),
        y_label: "L1(rho) (kg/m^3)".into(),
        log_x: true,
        log_y: true,
        series: result.variants.iter().map(|v| v.l1_rho.clone()).collect(),
        ..Chart::default()
    };
    r.chart_with(
        &chart,
        &p.chart,
        &format!("\n![Shock tube: L1(rho) against N]({})\n\n", p.chart),
    );
    r.push(
        "Cost of each run (wall seconds of the time loop on this machine, and pairs visited):\n\n",
    );
    r.table(
        &["variant", "N", "L1 rho", "wall s", "pair interactions"],
        &work_rows,
    );
    r.push("\n");
}

fn work_row(v: &str, k: usize, c: &Case) -> Vec<String> {
    vec![
        format!("`{v}`"),
        format!("{}", 400 * k),
        c.metrics
            .as_ref()
            .map(|m| sci(m.errors["rho"].l1))
            .unwrap_or_else(|| "failed".into()),
        format!("{:.3}", c.record.wall_seconds),
        format!("{}", c.record.pair_interactions),
    ]
}

impl Refinement<'_> {
    /// The runs of this series.
    pub(super) fn planned(&self) -> Vec<PlannedRun> {
        planned_all(self.params, &self.jobs(), |k| RiemannScene::paper(*k)).collect()
    }
}
