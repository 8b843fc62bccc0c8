//! The study's metrics: the run counts, each problem's and each variant's, and the sweeps of
//! a variant as golden values.

use super::joined_by;
use super::problems::Sweep;
use super::results::{Counts, Pair, Results};
use super::runs::{Outcome, code};
use crate::evaluation::classification::ClassCounts;
use crate::measure::stability::RunClass;
use crate::report::{Report, round6};
use crate::verify::studies::MetricNames;

/// The run counts, in the order of [`Counts`]: total, ok, oscillatory, broke down,
/// unclassified, panicked, finished with local swaps.
const RUN_COUNTS: [&str; 7] = [
    "runs",
    "runs.ok",
    "runs.oscillatory",
    "runs.broke_down",
    "runs.unclassified",
    "runs.panicked",
    "runs.finished_with_local_swaps",
];

/// The number of `NaN` tokens in the report (a number the study could not compute).
pub(super) const NAN_TOKENS: &str = "report.nan_tokens";

/// The prefix of the metrics of variant `vname` on problem `pname`.
fn pair_prefix(pname: &str, vname: &str) -> String {
    format!("{pname}.{vname}")
}

/// The metric `what` of the base run under `prefix`.
fn base_key(prefix: &str, what: &str) -> String {
    format!("{prefix}.base.{what}")
}

/// The metric `what` of `sweep` under `prefix`.
fn sweep_key(prefix: &str, sweep: Sweep, what: &str) -> String {
    format!("{prefix}.{}.{what}", sweep.key())
}

/// The metric of the number of problems whose base run of `vname` broke down.
fn broken_key(vname: &str) -> String {
    format!("{vname}.base.broken_problems")
}

/// The metric of GSPM's ok fraction minus SPH's on problem `pname` over `sweep`.
fn gspm_minus_sph_key(pname: &str, sweep: Sweep) -> String {
    format!("{pname}.gspm_minus_sph.{}.ok_fraction", sweep.key())
}

/// Every metric of the study with the problems `problems` and the variants `variants`.
pub(super) fn declared(m: &mut MetricNames, problems: &[String], variants: &[String]) {
    m.extend(RUN_COUNTS.map(String::from));
    m.add(NAN_TOKENS);
    for pname in problems {
        for vname in variants {
            let prefix = pair_prefix(pname, vname);
            m.add(base_key(&prefix, "class"));
            m.measured(base_key(&prefix, "tv_excess"));
            m.measured(base_key(&prefix, "l1_rho"));
            for sweep in Sweep::ALL {
                m.add(sweep_key(&prefix, sweep, "survived"));
                m.add(sweep_key(&prefix, sweep, "ok_fraction"));
                if sweep != Sweep::HOverDx {
                    m.measured(sweep_key(&prefix, sweep, "first_breakdown"));
                }
            }
        }
    }
    m.extend(variants.iter().map(|v| broken_key(v)));
    if variants.iter().any(|v| v == "gspm") && variants.iter().any(|v| v == "sph") {
        for pname in problems {
            m.extend(Sweep::ALL.map(|sweep| gspm_minus_sph_key(pname, sweep)));
        }
    }
}

impl Counts {
    /// The counts over `outcomes` (every run once).
    pub(super) fn of<'a>(outcomes: impl Iterator<Item = &'a Outcome> + Clone) -> Self {
        let classes = ClassCounts::of(outcomes.clone().map(|o| &o.class));
        Self {
            total: classes.total,
            ok: classes.ok,
            oscillatory: classes.oscillatory,
            broke_down: classes.broke_down,
            unclassified: classes.total - classes.ok - classes.oscillatory - classes.broke_down,
            panics: classes.panics,
            swapped: outcomes
                .filter(|o| o.class.class != RunClass::BrokeDown && o.swapped_steps > 0)
                .count(),
        }
    }
}

/// The run counts, in metrics and golden.
pub(super) fn run_counts(r: &mut Report, n: &Counts) {
    let counts = [
        n.total,
        n.ok,
        n.oscillatory,
        n.broke_down,
        n.unclassified,
        n.panics,
        n.swapped,
    ];
    for (name, count) in RUN_COUNTS.into_iter().zip(counts) {
        r.metric(name, count as f64);
    }
    r.golden(
        "runs",
        serde_json::json!({"total": n.total, "ok": n.ok, "oscillatory": n.oscillatory, "broke_down": n.broke_down, "finished_with_local_swaps": n.swapped}),
    );
}

/// Per problem and variant: the base run and each sweep's survival, in metrics and golden.
pub(super) fn problem_metrics(r: &mut Report, results: &Results) {
    let mut golden_runs = serde_json::Map::new();
    for (problem, pairs) in results.problems.iter().zip(&results.pairs) {
        let mut gp = serde_json::Map::new();
        for (variant, pair) in results.variants.iter().zip(pairs) {
            let gv = variant_sweeps(r, pair, &pair_prefix(&problem.name, &variant.name));
            gp.insert(variant.name.clone(), serde_json::Value::Object(gv));
        }
        golden_runs.insert(problem.name.clone(), serde_json::Value::Object(gp));
    }
    r.golden("problems", serde_json::Value::Object(golden_runs));
}

/// One variant on one problem: metrics under `prefix`, and its golden value.
fn variant_sweeps(
    r: &mut Report,
    pair: &Pair,
    prefix: &str,
) -> serde_json::Map<String, serde_json::Value> {
    let base = &pair.base;
    r.metric(base_key(prefix, "class"), base.class.class.code());
    if let Some(tv) = base.class.tv_excess {
        r.metric(base_key(prefix, "tv_excess"), tv);
    }
    if let Some(l1) = base.l1_rho {
        r.metric(base_key(prefix, "l1_rho"), l1);
    }
    let mut gv = serde_json::Map::new();
    gv.insert(
        "base".into(),
        serde_json::json!({
            "class": code(base),
            "tv_excess": base.class.tv_excess.map(round6),
            "l1_rho": base.l1_rho.map(round6),
            "steps": base.steps,
        }),
    );
    for (&sweep, found) in &pair.sweeps {
        r.metric(sweep_key(prefix, sweep, "survived"), found.survived);
        r.metric(sweep_key(prefix, sweep, "ok_fraction"), found.ok_fraction);
        if let Some(value) = found.first_breakdown {
            r.metric(sweep_key(prefix, sweep, "first_breakdown"), value);
        }
        gv.insert(
            sweep.key().into(),
            serde_json::Value::String(joined_by(found.points.iter().map(|pt| pt.code()), " ")),
        );
    }
    gv
}

/// Per variant: the problems whose base run broke down; GSPM's ok fractions against SPH's.
pub(super) fn variant_metrics(r: &mut Report, results: &Results) {
    for v in &results.variants {
        r.metric(broken_key(&v.name), v.broken_problems as f64);
    }
    for (problem, per_sweep) in results
        .problems
        .iter()
        .zip(results.gspm_minus_sph.iter().flatten())
    {
        for (&sweep, difference) in per_sweep {
            r.metric(gspm_minus_sph_key(&problem.name, sweep), *difference);
        }
    }
}
