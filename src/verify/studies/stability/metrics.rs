//! The study's metrics: the run counts, each problem's and each variant's, and the sweeps of
//! a variant as golden values.

use super::problems::Sweep;
use super::runs::{Outcome, Point, fraction};
use super::{JobKey, Points, Study, joined_by};
use crate::evaluation::classification::ClassCounts;
use crate::measure::stability::RunClass;
use crate::report::{Report, round6};
use std::collections::BTreeMap;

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
    r.metric("runs", n.total as f64);
    r.metric("runs.ok", n.ok as f64);
    r.metric("runs.oscillatory", n.oscillatory as f64);
    r.metric("runs.broke_down", n.broke_down as f64);
    r.metric(
        "runs.unclassified",
        (n.total - n.ok - n.oscillatory - n.broke_down) as f64,
    );
    r.metric("runs.panicked", n.panics as f64);
    r.metric("runs.finished_with_local_swaps", n.swapped as f64);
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
                &format!("{pname}.{vname}"),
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
    r.metric(format!("{prefix}.base.class"), base.class.class.code());
    if let Some(tv) = base.class.tv_excess {
        r.metric(format!("{prefix}.base.tv_excess"), tv);
    }
    if let Some(l1) = base.l1_rho {
        r.metric(format!("{prefix}.base.l1_rho"), l1);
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
        let key = format!("{prefix}.{}", sweep.key());
        r.metric(
            format!("{key}.survived"),
            fraction(points, |c| c != RunClass::BrokeDown),
        );
        r.metric(
            format!("{key}.ok_fraction"),
            fraction(points, |c| c == RunClass::Ok),
        );
        if sweep != Sweep::HOverDx
            && let Some(pt) = points.iter().find(|pt| pt.worst() == RunClass::BrokeDown)
        {
            r.metric(format!("{key}.first_breakdown"), pt.value);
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
        r.metric(format!("{vname}.base.broken_problems"), broken as f64);
    }
    // GSPM against SPH, where both are present
    let index = |name: &str| s.variants.iter().position(|(n, _, _)| n == name);
    if let (Some(g), Some(sph)) = (index("gspm"), index("sph")) {
        for (pi, (pname, _)) in s.problems.iter().enumerate() {
            for sweep in Sweep::ALL {
                let ok = |vi: usize| fraction(&all_points[pi][vi][&sweep], |c| c == RunClass::Ok);
                r.metric(
                    format!("{pname}.gspm_minus_sph.{}.ok_fraction", sweep.key()),
                    ok(g) - ok(sph),
                );
            }
        }
    }
}
