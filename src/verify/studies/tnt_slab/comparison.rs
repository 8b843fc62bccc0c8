//! The main comparison: every variant at the paper's N against the exact reference, its
//! metrics and table, and the GSPM forms against SPH.

use super::params::label;
use super::{Done, Study, us};
use crate::problems::tnt_slab::measure::{
    DetonationMetrics, EnergyBudget, FLAT_TOP_LEVEL, QUANTITIES, clear_of_ends_key,
};
use crate::problems::tnt_slab::reference::{CjState, ESTIMATE_GAMMA};
use crate::report::{Report, fixed, round6, sci};
use crate::verify::studies::MetricNames;
use std::collections::BTreeMap;

/// The metric `what` of variant (or family) `v`.
pub(super) fn variant_key(v: &str, what: &str) -> String {
    format!("{v}.{what}")
}

/// Whether the main run broke down (1) or not (0).
const FAILED: &str = "failed";
/// The kinetic energy at the end over the exact.
const KINETIC_OVER_EXACT: &str = "kinetic_over_exact";
/// What every main run that reached the end records, in the order [`main_metrics`] writes it.
const MAIN_ALWAYS: [&str; 8] = [
    "energy.max_relative_drift",
    "energy.final_relative_change",
    "peak_p_gpa",
    "peak_p_over_cj",
    "peak_rho_over_cj",
    "peak_v_over_cj",
    "peak_p_error_over_cj",
    "peak_p_error_over_gamma3",
];
/// The plateau's errors, when a plateau is found.
const PLATEAU: [&str; 2] = ["plateau.p_relative_error", "plateau.rho_relative_error"];
/// The front's position error, when a front is found.
const FRONT: &str = "front_position_error_over_dx";
/// The fluctuation behind the front and the oscillation, when measured.
const FLUCTUATION: [&str; 3] = ["fluctuation.p", "fluctuation.rho", "oscillation"];
/// The flat top, when found.
const FLAT_TOP: [&str; 3] = [
    "flat_top.width_over_exact",
    "flat_top.sonic_excess",
    "flat_top.density_over_spacing",
];
/// The fluctuation at `t_end`, when measured.
const FINAL_FLUCTUATION: &str = "final.fluctuation.p";
/// The right-hand peak's state, when found (see [`peak_state_metrics`]).
const PEAK_STATE: [&str; 3] = [
    "peak_state.rho_over_cj",
    "peak_state.p_over_rayleigh",
    "peak_state.p_over_hugoniot",
];
/// The pairs of [`against_sph`] and the metrics it compares.
const AGAINST_SPH: [(&str, &str); 2] = [("gspm", "sph"), ("gspm-conservative", "sph")];
const AGAINST_SPH_METRICS: [&str; 4] = [
    "fluctuation.p",
    "fluctuation.rho",
    "peak_p_error_over_cj",
    "peak_p_error_over_gamma3",
];

/// The metric of L1 of `q` (an error key of the measurement) of variant `v` at `t_end`.
fn l1_key(v: &str, q: &str) -> String {
    variant_key(v, &format!("l1.{q}"))
}

/// The metric of `a`'s metric `k` over `b`'s.
fn over_key(a: &str, b: &str, k: &str) -> String {
    format!("{a}_over_{b}.{k}")
}

/// The peak-state metrics under `prefix`, written when the peak's state is found.
pub(super) fn peak_state_names(prefix: &str) -> [String; 3] {
    PEAK_STATE.map(|what| variant_key(prefix, what))
}

/// The metrics of the main comparison of `variants`.
pub(super) fn comparison_metrics(m: &mut MetricNames, variants: &[String]) {
    for v in variants {
        // the main runs all exist: whether they failed is always written
        m.add(variant_key(v, FAILED));
        let key = |what: &str| variant_key(v, what);
        m.measured(key(KINETIC_OVER_EXACT));
        m.extend_measured(MAIN_ALWAYS.map(key));
        m.extend_measured(PLATEAU.map(key));
        m.measured(key(FRONT));
        m.extend_measured(FLUCTUATION.map(key));
        m.extend_measured(FLAT_TOP.map(key));
        m.measured(key(FINAL_FLUCTUATION));
        m.extend_measured(peak_state_names(v));
        for q in QUANTITIES {
            m.measured(l1_key(v, q));
            m.measured(l1_key(v, &clear_of_ends_key(q)));
        }
    }
    for (a, b) in AGAINST_SPH {
        if variants.iter().any(|v| v == a) && variants.iter().any(|v| v == b) {
            m.extend_measured(AGAINST_SPH_METRICS.map(|k| over_key(a, b, k)));
        }
    }
}

/// The main comparison's table and metrics; returns the energy budget of every variant that
/// ran through.
pub(super) fn main_comparison_section(s: &Study, r: &mut Report) -> BTreeMap<String, EnergyBudget> {
    let p = s.p;
    r.push(&format!("## Main comparison, N = {}\n\n", p.particles));
    let mut rows = Vec::new();
    let mut budgets = BTreeMap::new();
    for v in &p.variants {
        let Some(d) = s.find(v, p.particles) else {
            continue;
        };
        if let Some(f) = &d.record.failure {
            rows.push(vec![label(v), format!("failed: {f}")]);
            r.metric(variant_key(v, FAILED), 1.0);
            continue;
        }
        r.metric(variant_key(v, FAILED), 0.0);
        let (row, budget) = main_run(s, r, v, d);
        rows.push(row);
        budgets.insert(v.to_string(), budget);
    }
    main_table(s, r, &rows);
    budgets
}

/// One variant of the main comparison: its metrics, golden values and table row.
fn main_run(s: &Study, r: &mut Report, v: &str, d: &Done) -> (Vec<String>, EnergyBudget) {
    let (p, cj, late) = (s.p, s.cj, s.late);
    let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
    let late_m = s.measure(d, d.snapshot(late).expect("snapshot"), late);
    let final_m = d
        .record
        .final_state
        .as_ref()
        .map(|st| s.measure(d, st, p.t_end));
    main_metrics(s, r, v, d, &late_m, final_m.as_ref(), &budget);
    let e_exact_k = budget.exact_final_kinetic_per_mass(&d.scene, &s.reference);
    let k_final = *budget.kinetic_per_mass.last().unwrap_or(&f64::NAN);
    r.metric(variant_key(v, KINETIC_OVER_EXACT), k_final / e_exact_k);
    let pm = |m: &DetonationMetrics| fixed(m.peaks.p / 1e9, 3);
    let early_m = p
        .snapshots
        .first()
        .and_then(|&t| d.snapshot(t).map(|st| s.measure(d, st, t)));
    let row = vec![
        label(v),
        early_m.as_ref().map(pm).unwrap_or_default(),
        pm(&late_m),
        fixed(late_m.peaks.p / cj.p, 3),
        fixed(late_m.peaks.rho, 1),
        fixed(late_m.peaks.v, 1),
        late_m
            .plateau
            .map(|pl| {
                format!(
                    "{:+.2} % / {:+.2} %",
                    100.0 * pl.p_relative_error,
                    100.0 * pl.rho_relative_error
                )
            })
            .unwrap_or("n/a".into()),
        late_m
            .front_position_error
            .map(|e| fixed(e / d.scene.dx(), 2))
            .unwrap_or("n/a".into()),
        late_m
            .fluctuation
            .map(|f| format!("{} / {}", sci(f.p), sci(f.rho)))
            .unwrap_or("n/a".into()),
        late_m
            .flat_top
            .map(|f| format!("{:.2} mm / {:+.0} m/s", f.width * 1e3, f.sonic_excess))
            .unwrap_or("n/a".into()),
        sci(budget.max_relative_drift),
        fixed(k_final / e_exact_k, 3),
        final_m
            .as_ref()
            .and_then(|m| m.errors.get("p"))
            .map(|n| sci(n.l1 / cj.p))
            .unwrap_or_default(),
        format!("{:.2}", d.record.wall_seconds),
    ];
    r.golden(
        v,
        serde_json::json!({
            "peak_p_late": round6(late_m.peaks.p),
            "peak_rho_late": round6(late_m.peaks.rho),
            "peak_v_late": round6(late_m.peaks.v),
            "plateau_p_rel": late_m.plateau.map(|x| round6(x.p_relative_error)),
            "front_error_over_dx": late_m.front_position_error.map(|e| round6(e / d.scene.dx())),
            "fluctuation_p": late_m.fluctuation.map(|f| round6(f.p)),
            "fluctuation_rho": late_m.fluctuation.map(|f| round6(f.rho)),
            "energy_drift": round6(budget.max_relative_drift),
            "l1_final": final_m.as_ref().map(|m| m.errors.iter().filter(|(k, _)| !k.contains('.')).map(|(k, n)| (k.clone(), round6(n.l1))).collect::<BTreeMap<_, _>>()),
            "profile_p_late": d.snapshot(late).map(|s| s.p.iter().step_by((s.len() / 20).max(1)).map(|v| round6(*v)).collect::<Vec<_>>()),
        }),
    );
    (row, budget)
}

/// The metrics of one variant of the main comparison at the late time and at `t_end`.
fn main_metrics(
    s: &Study,
    r: &mut Report,
    v: &str,
    d: &Done,
    late_m: &DetonationMetrics,
    final_m: Option<&DetonationMetrics>,
    budget: &EnergyBudget,
) {
    let (cj, g3p) = (s.cj, s.g3p);
    let key = |k: &str| variant_key(v, k);
    let always = [
        budget.max_relative_drift,
        budget.final_relative_change,
        late_m.peaks.p / 1e9,
        late_m.peaks.p / cj.p,
        late_m.peaks.rho / cj.rho,
        late_m.peaks.v / cj.u,
        (late_m.peaks.p - cj.p).abs() / cj.p,
        (late_m.peaks.p - g3p).abs() / g3p,
    ];
    for (what, value) in MAIN_ALWAYS.into_iter().zip(always) {
        r.metric(key(what), value);
    }
    if let Some(pl) = late_m.plateau {
        let [p_key, rho_key] = PLATEAU.map(key);
        r.metric(p_key, pl.p_relative_error);
        r.metric(rho_key, pl.rho_relative_error);
    }
    if let Some(e) = late_m.front_position_error {
        r.metric(key(FRONT), e / d.scene.dx());
    }
    if let Some(f) = late_m.fluctuation {
        for (what, value) in FLUCTUATION.into_iter().zip([f.p, f.rho, f.oscillation]) {
            r.metric(key(what), value);
        }
    }
    if let Some(f) = late_m.flat_top {
        let values = [
            f.width / s.flat_exact,
            f.sonic_excess,
            f.density_over_spacing,
        ];
        for (what, value) in FLAT_TOP.into_iter().zip(values) {
            r.metric(key(what), value);
        }
    }
    peak_state_metrics(r, v, late_m, &cj);
    if let Some(m) = final_m {
        for (q, n) in &m.errors {
            r.metric(l1_key(v, q), n.l1);
        }
        if let Some(f) = m.fluctuation {
            r.metric(key(FINAL_FLUCTUATION), f.p);
        }
    }
}

/// `{prefix}.peak_state.*`: the right-hand peak's density over `rho_cj` and its pressure over
/// the Rayleigh line's and the Hugoniot's at that density.
pub(super) fn peak_state_metrics(
    r: &mut Report,
    prefix: &str,
    m: &DetonationMetrics,
    cj: &CjState,
) {
    if let Some(ps) = m.peak_state {
        let values = [ps.rho / cj.rho, ps.p / ps.rayleigh_p, ps.p / ps.hugoniot_p];
        for (name, value) in peak_state_names(prefix).into_iter().zip(values) {
            r.metric(name, value);
        }
    }
}

fn main_table(s: &Study, r: &mut Report, rows: &[Vec<String>]) {
    let (p, cj, late) = (s.p, s.cj, s.late);
    r.push(&format!(
        "Peaks at {} us and {} us; the other columns at the late time ({} us) except the energy drift (whole run), the \
         kinetic energy (at the last level) and L1(p) (at t_end = {} us, behind the front, relative to p_cj).\n\n",
        us(p.snapshots[0]),
        us(late),
        us(late),
        us(p.t_end)
    ));
    r.table(
        &[
            "variant",
            &format!("max p at {} us (GPa)", us(p.snapshots[0])),
            &format!("max p at {} us (GPa)", us(late)),
            "/ p_cj",
            "max rho",
            "max |v|",
            "plateau p / rho error",
            "front error / dx",
            "fluctuation p / rho",
            "flat top: width / u+c-D",
            "max energy drift",
            "kinetic / exact",
            "L1(p)/p_cj",
            "wall s",
        ],
        rows,
    );
    r.push(&format!(
        "\nExact: max p = {:.3} GPa (C-J; weak detonation at D: {} GPa; gamma = {ESTIMATE_GAMMA}: {:.3} GPa), max rho = {:.1}, \
         max |v| = {:.1} m/s, flat top {:.2} mm / {:.0} m/s (u + c = D at the C-J point). *Flat top*: from the particle of \
         highest pressure inward while p stays above {} % of it, with u + c - D at its middle particle (negative: \
         the flow behind the front is supersonic relative to it, as behind a weak detonation, and the rarefaction \
         cannot reach the front).\n\n",
        cj.p / 1e9,
        s.weak_p_gpa(),
        s.g3p / 1e9,
        cj.rho,
        cj.u,
        s.flat_exact * 1e3,
        // u + c - D at the C-J point to the metre per second (+ 0.0 turns a rounded -0 into 0)
        (cj.u + cj.c - cj.d).round() + 0.0,
        round6(100.0 * FLAT_TOP_LEVEL),
    ));
}

/// The GSPM forms' fluctuations and peak errors over SPH's.
pub(super) fn against_sph(r: &mut Report) {
    for (a, b) in AGAINST_SPH {
        for k in AGAINST_SPH_METRICS {
            if let (Some(x), Some(y)) = (r.get(&variant_key(a, k)), r.get(&variant_key(b, k))) {
                r.metric(over_key(a, b, k), x / y);
            }
        }
    }
}
