//! The main comparison: every variant on the paper's layout against the exact solution,
//! its table, why a run broke down, and the GSPM forms against SPH.

use super::findings::Figures;
use super::{Case, nan_if_none};
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::riemann_tube::measure::{
    CONTACT_LEVELS, QUANTITIES, ShockMetrics, TV_EXCESS_RHO,
};
use crate::report::{Report, round6, sci};
use crate::run::output::budget_summaries;
use crate::verify::studies::MetricNames;

/// The metric `what` of variant `v`.
pub(super) fn variant_key(v: &str, what: &str) -> String {
    format!("{v}.{what}")
}

/// Whether the run broke down (1) or reached the end (0).
const FAILED: &str = "failed";
/// When a run that broke down did.
const FAILURE_TIME: &str = "failure_time";
/// Per quantity, the measures of a run that reached the end.
const PER_QUANTITY: [&str; 4] = ["l1", "linf", "overshoot", "undershoot"];
/// The other measures of a run that reached the end, in the order they are written.
const MEASURES: [&str; 6] = [
    "tv_excess_rho",
    "shock_position_error_abs",
    "contact_width",
    "energy_drift",
    "mass_drift",
    "momentum_drift",
];

/// The metric of the measure `what` of quantity `q` of variant `v`.
fn quantity_key(v: &str, what: &str, q: &str) -> String {
    variant_key(v, &format!("{what}.{q}"))
}

/// The metrics of variant `v` against SPH's: its L1(rho) over SPH's, its TV excess minus
/// SPH's.
fn against_sph_keys(v: &str) -> [String; 2] {
    [
        format!("{v}_over_sph.l1.rho"),
        format!("{v}_minus_sph.tv_excess_rho"),
    ]
}

/// The metrics of the comparison of the variants `variants`: whether each failed (always),
/// its measures or its failure time (as it ran), and the comparisons with SPH.
pub(super) fn comparison_metrics(m: &mut MetricNames, variants: &[String]) {
    for v in variants {
        m.add(variant_key(v, FAILED));
        m.measured(variant_key(v, FAILURE_TIME));
        for what in PER_QUANTITY {
            m.extend_measured(QUANTITIES.map(|q| quantity_key(v, what, q)));
        }
        m.extend_measured(MEASURES.map(|what| variant_key(v, what)));
        if v != "sph" {
            m.extend_measured(against_sph_keys(v));
        }
    }
}

/// The comparison at the paper's step and N: every variant's case with its drifts, the
/// initial momentum, and each variant against SPH.
pub(super) struct Comparison {
    /// The variants' cases, in the catalog's order.
    pub(super) cases: Vec<Compared>,
    /// The total momentum of the initial state.
    pub(super) initial_momentum: f64,
    /// Each variant that reached the end against SPH (none when SPH did not).
    pub(super) against_sph: Vec<AgainstSph>,
}

/// One variant of the comparison.
pub(super) struct Compared {
    /// Its run and measurements.
    pub(super) case: Case,
    /// Its drifts over the run (NaN without budgets).
    pub(super) drifts: Drifts,
}

/// A run's drifts: the largest relative energy change, the relative mass change and the
/// largest absolute momentum change.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drifts {
    /// The largest relative change of the total energy over the run.
    pub(super) energy: f64,
    /// Its relative change at `t_end` (a transient early in the run shows in the largest
    /// change only).
    pub(super) energy_at_end: f64,
    pub(super) mass: f64,
    pub(super) momentum: f64,
}

/// A variant's L1(rho) over SPH's and its TV excess minus SPH's.
pub(super) struct AgainstSph {
    pub(super) variant: String,
    pub(super) l1_rho_ratio: f64,
    pub(super) tv_excess_minus: f64,
}

/// The comparison of `cases` on `scene`.
pub(super) fn comparison(cases: Vec<Case>, scene: &RiemannScene) -> Comparison {
    let initial = scene.particles();
    let initial_momentum: f64 = (0..initial.len())
        .map(|i| initial.m[i] * initial.v[i])
        .sum();
    let cases: Vec<Compared> = cases
        .into_iter()
        .map(|case| {
            let (energy, conservation) =
                budget_summaries(&case.record.budgets, case.record.final_state.as_ref());
            let drifts = match (energy, conservation) {
                (Some(e), Some(c)) => Drifts {
                    energy: e.max_relative_drift,
                    energy_at_end: ((e.final_ - e.initial) / e.initial).abs(),
                    mass: c.mass_relative_drift,
                    momentum: c.momentum_max_abs_drift,
                },
                _ => Drifts {
                    energy: f64::NAN,
                    energy_at_end: f64::NAN,
                    mass: f64::NAN,
                    momentum: f64::NAN,
                },
            };
            Compared { case, drifts }
        })
        .collect();
    Comparison {
        against_sph: against_sph(&cases),
        cases,
        initial_momentum,
    }
}

/// Each variant's L1(rho) over SPH's and its TV excess minus SPH's: the paper's "closer than
/// SPH" and "fewer fluctuations".
fn against_sph(cases: &[Compared]) -> Vec<AgainstSph> {
    let reached = |c: &Compared| {
        c.case
            .metrics
            .as_ref()
            .map(|m| (m.errors["rho"].l1, m.tv_excess_rho))
    };
    let Some((l1, tv)) = cases
        .iter()
        .filter(|c| c.case.variant == "sph")
        .find_map(reached)
    else {
        return vec![];
    };
    cases
        .iter()
        .filter(|c| c.case.variant != "sph")
        .filter_map(|c| {
            let (a, b) = reached(c)?;
            Some(AgainstSph {
                variant: c.case.variant.clone(),
                l1_rho_ratio: a / l1,
                tv_excess_minus: b - tv,
            })
        })
        .collect()
}

impl Comparison {
    /// What the findings quote of variant `v`, if it reached the end (its order NaN: the
    /// refinement's).
    pub(super) fn figures(&self, v: &str) -> Option<Figures> {
        let c = self.cases.iter().rev().find(|c| c.case.variant == v)?;
        let m = c.case.metrics.as_ref()?;
        Some(Figures {
            l1_rho: m.errors["rho"].l1,
            tv_excess_rho: m.tv_excess_rho,
            momentum_drift: c.drifts.momentum,
            shock_position_error_abs: shock_position_error_abs(m),
            order_rho: super::refinement::Order::NONE,
        })
    }
}

/// The N = 400 table: errors, shape measures and drifts of every variant, and its breakdowns;
/// the metrics of each variant and of each against SPH.
pub(super) fn comparison_section(r: &mut Report, comparison: &Comparison, scene: &RiemannScene) {
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for c in &comparison.cases {
        match &c.case.metrics {
            Some(m) => rows.push(comparison_row(r, c, m)),
            None => failures.push(breakdown(r, &c.case)),
        }
    }
    r.push(&format!(
        "## N = {}: errors in the window\n\n",
        scene.particle_count()
    ));
    r.table(
        &[
            "variant",
            "L1 rho",
            "L1 v",
            "L1 p",
            "L1 e",
            "L∞ rho / v / p / e",
            "shock pos. err.",
            "contact width",
            "over/under rho",
            "over/under v",
            "TV excess rho",
            "drift mass / momentum / energy (largest; at t_end)",
        ],
        &rows,
    );
    r.push(&format!(
        "\nShock position: where p crosses the mean of p* and the pre-shock pressure, minus the exact x0 + S t. \
         Contact width: extent of the particles whose density lies between {} % and {} % of the jump. \
         Over/undershoot: largest excursion beyond the exact solution's range over [x - 2h, x + 2h], relative to \
         the exact range in the window. TV excess: {TV_EXCESS_RHO} over the window's particles \
         (the number for 'non-physical fluctuations'; smearing lowers it, oscillations raise it). Drifts: \
         relative mass change, largest absolute momentum change (initially {}), largest relative change of \
         total energy over the run.\n\n",
        round6(100.0 * CONTACT_LEVELS.0),
        round6(100.0 * CONTACT_LEVELS.1),
        comparison.initial_momentum,
    ));
    if !failures.is_empty() {
        r.push("Breakdowns:\n\n");
        r.push(&failures.join("\n"));
        r.push("\n\n");
    }
    for a in &comparison.against_sph {
        let [over, minus] = against_sph_keys(&a.variant);
        r.metric(over, a.l1_rho_ratio);
        r.metric(minus, a.tv_excess_minus);
    }
}

/// A run that broke down: its metrics and golden value, and its line of the report.
fn breakdown(r: &mut Report, c: &Case) -> String {
    let v = &c.variant;
    let f = c
        .record
        .failure
        .expect("a run without a final state failed");
    r.metric(variant_key(v, FAILED), 1.0);
    r.metric(variant_key(v, FAILURE_TIME), f.time);
    r.golden(
        v,
        serde_json::json!({"failed": f.cause.name(), "time": round6(f.time)}),
    );
    format!(
        "- `{v}` broke down: **{}** at t = {:.4} (step {}), particle {} at x = {:.4} (value {:.3e}).",
        f.cause.name(),
        f.time,
        c.record.steps,
        f.particle,
        f.x,
        f.value
    )
}

/// How far the run's shock sits from the exact one, either way (NaN where none was found).
fn shock_position_error_abs(m: &ShockMetrics) -> f64 {
    nan_if_none(m.shock_position_error).abs()
}

/// A run that reached the end: its metrics, golden value and table row.
fn comparison_row(r: &mut Report, compared: &Compared, m: &ShockMetrics) -> Vec<String> {
    let c = &compared.case;
    let v = &c.variant;
    let Drifts {
        energy: ed,
        energy_at_end,
        mass: md_,
        momentum: pd,
    } = compared.drifts;
    r.metric(variant_key(v, FAILED), 0.0);
    for q in QUANTITIES {
        let values = [
            m.errors[q].l1,
            m.errors[q].linf,
            m.overshoot[q],
            m.undershoot[q],
        ];
        for (what, value) in PER_QUANTITY.into_iter().zip(values) {
            r.metric(quantity_key(v, what, q), value);
        }
    }
    let values = [
        m.tv_excess_rho,
        shock_position_error_abs(m),
        nan_if_none(m.contact_width),
        ed,
        md_,
        pd,
    ];
    for (what, value) in MEASURES.into_iter().zip(values) {
        r.metric(variant_key(v, what), value);
    }
    r.golden(
        v,
        serde_json::json!({
            "l1": QUANTITIES.iter().map(|q| round6(m.errors[*q].l1)).collect::<Vec<_>>(),
            "linf": QUANTITIES.iter().map(|q| round6(m.errors[*q].linf)).collect::<Vec<_>>(),
            "shock_position_error": round6(nan_if_none(m.shock_position_error)),
            "tv_excess_rho": round6(m.tv_excess_rho),
            "energy_drift": round6(ed),
            "profile_rho": c.record.final_state.as_ref().map(|s| s.rho.iter().step_by(20).map(|r| round6(*r)).collect::<Vec<_>>()),
        }),
    );
    let e = |q: &str| &m.errors[q];
    vec![
        format!("`{v}`"),
        sci(e("rho").l1),
        sci(e("v").l1),
        sci(e("p").l1),
        sci(e("e").l1),
        format!(
            "{} / {} / {} / {}",
            sci(e("rho").linf),
            sci(e("v").linf),
            sci(e("p").linf),
            sci(e("e").linf)
        ),
        sci(nan_if_none(m.shock_position_error)),
        sci(nan_if_none(m.contact_width)),
        format!("{:.3} / {:.3}", m.overshoot["rho"], m.undershoot["rho"]),
        format!("{:.3} / {:.3}", m.overshoot["v"], m.undershoot["v"]),
        format!("{:.4}", m.tv_excess_rho),
        format!(
            "{} / {} / {}; {}",
            sci(md_),
            sci(pd),
            sci(ed),
            sci(energy_at_end)
        ),
    ]
}
