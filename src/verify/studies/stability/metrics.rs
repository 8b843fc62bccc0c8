//! The study's metrics: the run counts, each problem's and each variant's, and the sweeps of
//! a variant as golden values.

use super::problems::Sweep;
use super::runs::{Outcome, Point, fraction};
use super::{JobKey, Points, Study, joined_by};
use crate::evaluation::classification::ClassCounts;
use crate::measure::stability::RunClass;
use crate::report::{Report, round6};
use crate::verify::studies::MetricNames;
use std::collections::BTreeMap;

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

/// How many runs there were, and how many were ok, oscillatory, broke down and panicked.
#[derive(Debug, Clone, Copy)]
pub(super) struct Counts {
    pub(super) total: usize,
    pub(super) ok: usize,
    pub(super) oscillatory: usize,
    pub(super) broke_down: usize,
    pub(super) panics: usize,
    /// Runs that reached t_end through local particle swaps.
    pub(super) swapped: usize,
}

pub(super) fn run_counts(r: &mut Report, results: &BTreeMap<JobKey, Outcome>) -> Counts {
    let classes = ClassCounts::of(results.values().map(|o| &o.class));
    let n = Counts {
        total: classes.total,
        ok: classes.ok,
        oscillatory: classes.oscillatory,
        broke_down: classes.broke_down,
        panics: classes.panics,
        swapped: results
            .values()
            .filter(|o| o.class.class != RunClass::BrokeDown && o.swapped_steps > 0)
            .count(),
    };
    let counts = [
        n.total,
        n.ok,
        n.oscillatory,
        n.broke_down,
        n.total - n.ok - n.oscillatory - n.broke_down,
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
    n
}

/// Per problem and variant: the base run and each sweep's survival, in metrics and golden.
pub(super) fn problem_metrics(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    let mut golden_runs = serde_json::Map::new();
    for (pi, (pname, _)) in s.problems.iter().enumerate() {
        let mut gp = serde_json::Map::new();
        for (vi, (vname, _, _)) in s.variants.iter().enumerate() {
            let gv = variant_sweeps(
                r,
                s.base(pi, vi),
                &pair_prefix(pname, vname),
                &all_points[pi][vi],
            );
            gp.insert(vname.clone(), serde_json::Value::Object(gv));
        }
        golden_runs.insert(pname.clone(), serde_json::Value::Object(gp));
    }
    r.golden("problems", serde_json::Value::Object(golden_runs));
}

/// One variant on one problem: metrics under `prefix`, and its golden value.
fn variant_sweeps(
    r: &mut Report,
    base: &Outcome,
    prefix: &str,
    points: &Points,
) -> serde_json::Map<String, serde_json::Value> {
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
            "class": Point { value: 0.0, runs: vec![base], base: true }.code(),
            "tv_excess": base.class.tv_excess.map(round6),
            "l1_rho": base.l1_rho.map(round6),
            "steps": base.steps,
        }),
    );
    for sweep in Sweep::ALL {
        let points = &points[&sweep];
        r.metric(
            sweep_key(prefix, sweep, "survived"),
            fraction(points, |c| c != RunClass::BrokeDown),
        );
        r.metric(
            sweep_key(prefix, sweep, "ok_fraction"),
            fraction(points, |c| c == RunClass::Ok),
        );
        if sweep != Sweep::HOverDx
            && let Some(pt) = points.iter().find(|pt| pt.worst() == RunClass::BrokeDown)
        {
            r.metric(sweep_key(prefix, sweep, "first_breakdown"), pt.value);
        }
        gv.insert(
            sweep.key().into(),
            serde_json::Value::String(joined_by(points.iter().map(|pt| pt.code()), " ")),
        );
    }
    gv
}

/// Per variant: the problems whose base run broke down; GSPM's ok fractions against SPH's.
pub(super) fn variant_metrics(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    for (vi, (vname, _, _)) in s.variants.iter().enumerate() {
        let broken = (0..s.problems.len())
            .filter(|&pi| s.base(pi, vi).class.class == RunClass::BrokeDown)
            .count();
        r.metric(broken_key(vname), broken as f64);
    }
    // GSPM against SPH, where both are present
    let index = |name: &str| s.variants.iter().position(|(n, _, _)| n == name);
    if let (Some(g), Some(sph)) = (index("gspm"), index("sph")) {
        for (pi, (pname, _)) in s.problems.iter().enumerate() {
            for sweep in Sweep::ALL {
                let ok = |vi: usize| fraction(&all_points[pi][vi][&sweep], |c| c == RunClass::Ok);
                r.metric(gspm_minus_sph_key(pname, sweep), ok(g) - ok(sph));
            }
        }
    }
}
