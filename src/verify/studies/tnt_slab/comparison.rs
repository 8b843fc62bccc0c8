//! The main comparison: every variant at the paper's N against the exact reference, its
//! metrics and table, and the GSPM forms against SPH.

use super::params::{Params, label};
use super::setting::Setting;
use super::{Done, Study, us};
use crate::failure::SimulationFailure;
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

/// The figures of a main run that [`MAIN_ALWAYS`] names, in its order.
#[derive(Debug, Clone, Copy)]
pub(super) struct MainValues {
    /// The largest relative drift of the total energy.
    pub(super) max_relative_drift: f64,
    /// The relative change of the total energy over the run.
    pub(super) final_relative_change: f64,
    /// The peak pressure at the late time (GPa).
    pub(super) peak_p_gpa: f64,
    /// The peak pressure over `p_cj`.
    pub(super) peak_p_over_cj: f64,
    /// The peak density over `rho_cj`.
    pub(super) peak_rho_over_cj: f64,
    /// The peak speed over `u_cj`.
    pub(super) peak_v_over_cj: f64,
    /// `|max p - p_cj| / p_cj`.
    pub(super) peak_p_error_over_cj: f64,
    /// `|max p - p_gamma3| / p_gamma3`.
    pub(super) peak_p_error_over_gamma3: f64,
}

impl MainValues {
    /// The values in the order of [`MAIN_ALWAYS`].
    fn in_order(&self) -> [f64; 8] {
        [
            self.max_relative_drift,
            self.final_relative_change,
            self.peak_p_gpa,
            self.peak_p_over_cj,
            self.peak_rho_over_cj,
            self.peak_v_over_cj,
            self.peak_p_error_over_cj,
            self.peak_p_error_over_gamma3,
        ]
    }
}

/// A main run that reached its end: its measurements at the snapshot times and `t_end`, its
/// energy budget and the figures of its metrics and table row.
#[derive(Debug, Clone)]
pub(super) struct MainRun {
    /// The peak pressure at the first snapshot time, if it was taken.
    pub(super) early_peak_p: Option<f64>,
    /// The measurement at the late time.
    pub(super) late: DetonationMetrics,
    /// The measurement at `t_end`, if the run has a final state.
    pub(super) final_m: Option<DetonationMetrics>,
    /// The energy budget over the run.
    pub(super) budget: EnergyBudget,
    /// The figures of [`MAIN_ALWAYS`].
    pub(super) values: MainValues,
    /// The kinetic energy at the end over the exact.
    pub(super) kinetic_over_exact: f64,
    /// The front's position error over dx, when a front is found.
    pub(super) front_over_dx: Option<f64>,
    /// The flat top's width over the exact one, `u + c - D` and the density over the spacing.
    pub(super) flat_top: Option<[f64; 3]>,
    /// The right-hand peak's state ([`peak_state_values`]).
    pub(super) peak_state: Option<[f64; 3]>,
    /// L1(p) behind the front at `t_end` over `p_cj`.
    pub(super) l1_p_over_cj: Option<f64>,
    /// Every 20th of the late snapshot's pressures (for the golden summary).
    pub(super) profile_p_late: Option<Vec<f64>>,
    /// The run's wall time (s).
    pub(super) wall_seconds: f64,
}

/// One variant of the main comparison: its run, or how it broke down.
#[derive(Debug, Clone)]
pub(super) struct MainEntry {
    /// The variant.
    pub(super) variant: String,
    /// Its run, or its failure.
    pub(super) outcome: Result<MainRun, SimulationFailure>,
}

/// A GSPM form's figure over SPH's: the pair of [`AGAINST_SPH`], the metric of
/// [`AGAINST_SPH_METRICS`] and the ratio.
type OverSph = (&'static str, &'static str, &'static str, f64);

/// The main comparison: every variant of `variants` at the main N that has a run, and the GSPM
/// forms' figures over SPH's.
#[derive(Debug, Clone)]
pub(super) struct MainComparison {
    /// The variants in the order of `variants`.
    pub(super) entries: Vec<MainEntry>,
    /// The ratios of [`against_sph`], where both figures are measured.
    pub(super) against_sph: Vec<OverSph>,
}

impl MainComparison {
    /// The main run of `v`, if it reached its end.
    pub(super) fn ran(&self, v: &str) -> Option<&MainRun> {
        self.entries
            .iter()
            .find(|e| e.variant == v)
            .and_then(|e| e.outcome.as_ref().ok())
    }
}

/// The main comparison of the study `s`.
pub(super) fn evaluate(s: &Study) -> MainComparison {
    let p = s.p;
    let entries: Vec<MainEntry> = p
        .variants
        .iter()
        .filter_map(|v| {
            let d = s.find(v, p.particles)?;
            let outcome = match &d.record.failure {
                Some(f) => Err(*f),
                None => Ok(main_run(s, d)),
            };
            Some(MainEntry {
                variant: v.to_string(),
                outcome,
            })
        })
        .collect();
    let mut out = MainComparison {
        entries,
        against_sph: vec![],
    };
    out.against_sph = against_sph(&out);
    out
}

/// One variant's run of the main comparison, measured.
fn main_run(s: &Study, d: &Done) -> MainRun {
    let (p, cj, g3p, late) = (s.p, s.set.cj, s.set.g3p, s.set.late);
    let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
    let snapshot = d.snapshot(late);
    let late_m = s.measure(d, snapshot.expect("snapshot"), late);
    let final_m = d
        .record
        .final_state
        .as_ref()
        .map(|st| s.measure(d, st, p.t_end));
    let e_exact_k = budget.exact_final_kinetic_per_mass(&d.scene, &s.reference);
    let k_final = *budget.kinetic_per_mass.last().unwrap_or(&f64::NAN);
    let early_peak_p = p
        .snapshots
        .first()
        .and_then(|&t| d.snapshot(t).map(|st| s.measure(d, st, t).peaks.p));
    let peaks = late_m.peaks;
    MainRun {
        early_peak_p,
        values: MainValues {
            max_relative_drift: budget.max_relative_drift,
            final_relative_change: budget.final_relative_change,
            peak_p_gpa: peaks.p / 1e9,
            peak_p_over_cj: peaks.p / cj.p,
            peak_rho_over_cj: peaks.rho / cj.rho,
            peak_v_over_cj: peaks.v / cj.u,
            peak_p_error_over_cj: (peaks.p - cj.p).abs() / cj.p,
            peak_p_error_over_gamma3: (peaks.p - g3p).abs() / g3p,
        },
        kinetic_over_exact: k_final / e_exact_k,
        front_over_dx: late_m.front_position_error.map(|e| e / d.scene.dx()),
        flat_top: late_m.flat_top.map(|f| {
            [
                f.width / s.set.flat_exact,
                f.sonic_excess,
                f.density_over_spacing,
            ]
        }),
        peak_state: peak_state_values(&late_m, &cj),
        l1_p_over_cj: final_m
            .as_ref()
            .and_then(|m| m.errors.get("p"))
            .map(|n| n.l1 / cj.p),
        profile_p_late: snapshot
            .map(|s| s.p.iter().step_by((s.len() / 20).max(1)).copied().collect()),
        wall_seconds: d.record.wall_seconds,
        late: late_m,
        final_m,
        budget,
    }
}

/// The right-hand peak's density over `rho_cj` and its pressure over the Rayleigh line's and
/// the Hugoniot's at that density, when its state is found.
pub(super) fn peak_state_values(m: &DetonationMetrics, cj: &CjState) -> Option<[f64; 3]> {
    m.peak_state
        .map(|ps| [ps.rho / cj.rho, ps.p / ps.rayleigh_p, ps.p / ps.hugoniot_p])
}

/// The figures of [`AGAINST_SPH_METRICS`] of a main run, where measured.
fn against_values(run: &MainRun) -> [Option<f64>; 4] {
    let f = run.late.fluctuation;
    [
        f.map(|f| f.p),
        f.map(|f| f.rho),
        Some(run.values.peak_p_error_over_cj),
        Some(run.values.peak_p_error_over_gamma3),
    ]
}

/// The GSPM forms' fluctuations and peak errors over SPH's.
fn against_sph(main: &MainComparison) -> Vec<OverSph> {
    let mut out = Vec::new();
    for (a, b) in AGAINST_SPH {
        let (Some(x), Some(y)) = (main.ran(a), main.ran(b)) else {
            continue;
        };
        for ((k, x), y) in AGAINST_SPH_METRICS
            .into_iter()
            .zip(against_values(x))
            .zip(against_values(y))
        {
            if let (Some(x), Some(y)) = (x, y) {
                out.push((a, b, k, x / y));
            }
        }
    }
    out
}

/// The main comparison's section: its table, metrics and golden values.
pub(super) fn main_comparison_section(
    p: &Params,
    set: &Setting,
    main: &MainComparison,
    r: &mut Report,
) {
    r.push(&format!("## Main comparison, N = {}\n\n", p.particles));
    let mut rows = Vec::new();
    for e in &main.entries {
        let v = e.variant.as_str();
        match &e.outcome {
            Err(f) => {
                rows.push(vec![label(v), format!("failed: {f}")]);
                r.metric(variant_key(v, FAILED), 1.0);
            }
            Ok(run) => {
                r.metric(variant_key(v, FAILED), 0.0);
                main_metrics(r, v, run);
                main_golden(r, v, run);
                rows.push(main_row(v, run));
            }
        }
    }
    main_table(p, set, r, &rows);
}

/// One variant's row of the main table.
fn main_row(v: &str, run: &MainRun) -> Vec<String> {
    let late_m = &run.late;
    vec![
        label(v),
        run.early_peak_p
            .map(|p| fixed(p / 1e9, 3))
            .unwrap_or_default(),
        fixed(late_m.peaks.p / 1e9, 3),
        fixed(run.values.peak_p_over_cj, 3),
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
        run.front_over_dx
            .map(|e| fixed(e, 2))
            .unwrap_or("n/a".into()),
        late_m
            .fluctuation
            .map(|f| format!("{} / {}", sci(f.p), sci(f.rho)))
            .unwrap_or("n/a".into()),
        late_m
            .flat_top
            .map(|f| format!("{:.2} mm / {:+.0} m/s", f.width * 1e3, f.sonic_excess))
            .unwrap_or("n/a".into()),
        sci(run.budget.max_relative_drift),
        fixed(run.kinetic_over_exact, 3),
        run.l1_p_over_cj.map(sci).unwrap_or_default(),
        format!("{:.2}", run.wall_seconds),
    ]
}

/// One variant's golden values.
fn main_golden(r: &mut Report, v: &str, run: &MainRun) {
    let late_m = &run.late;
    r.golden(
        v,
        serde_json::json!({
            "peak_p_late": round6(late_m.peaks.p),
            "peak_rho_late": round6(late_m.peaks.rho),
            "peak_v_late": round6(late_m.peaks.v),
            "plateau_p_rel": late_m.plateau.map(|x| round6(x.p_relative_error)),
            "front_error_over_dx": run.front_over_dx.map(round6),
            "fluctuation_p": late_m.fluctuation.map(|f| round6(f.p)),
            "fluctuation_rho": late_m.fluctuation.map(|f| round6(f.rho)),
            "energy_drift": round6(run.budget.max_relative_drift),
            "l1_final": run.final_m.as_ref().map(|m| m.errors.iter().filter(|(k, _)| !k.contains('.')).map(|(k, n)| (k.clone(), round6(n.l1))).collect::<BTreeMap<_, _>>()),
            "profile_p_late": run.profile_p_late.as_ref().map(|p| p.iter().map(|v| round6(*v)).collect::<Vec<_>>()),
        }),
    );
}

/// The metrics of one variant of the main comparison at the late time and at `t_end`.
fn main_metrics(r: &mut Report, v: &str, run: &MainRun) {
    let key = |k: &str| variant_key(v, k);
    for (what, value) in MAIN_ALWAYS.into_iter().zip(run.values.in_order()) {
        r.metric(key(what), value);
    }
    let late_m = &run.late;
    if let Some(pl) = late_m.plateau {
        let [p_key, rho_key] = PLATEAU.map(key);
        r.metric(p_key, pl.p_relative_error);
        r.metric(rho_key, pl.rho_relative_error);
    }
    if let Some(e) = run.front_over_dx {
        r.metric(key(FRONT), e);
    }
    if let Some(f) = late_m.fluctuation {
        for (what, value) in FLUCTUATION.into_iter().zip([f.p, f.rho, f.oscillation]) {
            r.metric(key(what), value);
        }
    }
    if let Some(values) = run.flat_top {
        for (what, value) in FLAT_TOP.into_iter().zip(values) {
            r.metric(key(what), value);
        }
    }
    peak_state_metrics(r, v, run.peak_state);
    if let Some(m) = &run.final_m {
        for (q, n) in &m.errors {
            r.metric(l1_key(v, q), n.l1);
        }
        if let Some(f) = m.fluctuation {
            r.metric(key(FINAL_FLUCTUATION), f.p);
        }
    }
    r.metric(key(KINETIC_OVER_EXACT), run.kinetic_over_exact);
}

/// `{prefix}.peak_state.*` from [`peak_state_values`], when the peak's state was found.
pub(super) fn peak_state_metrics(r: &mut Report, prefix: &str, values: Option<[f64; 3]>) {
    if let Some(values) = values {
        for (name, value) in peak_state_names(prefix).into_iter().zip(values) {
            r.metric(name, value);
        }
    }
}

/// The GSPM forms' fluctuations and peak errors over SPH's, as metrics.
pub(super) fn against_sph_metrics(main: &MainComparison, r: &mut Report) {
    for &(a, b, k, value) in &main.against_sph {
        r.metric(over_key(a, b, k), value);
    }
}

fn main_table(p: &Params, set: &Setting, r: &mut Report, rows: &[Vec<String>]) {
    let (cj, late) = (set.cj, set.late);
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
        set.weak_p_gpa(),
        set.g3p / 1e9,
        cj.rho,
        cj.u,
        set.flat_exact * 1e3,
        // u + c - D at the C-J point to the metre per second (+ 0.0 turns a rounded -0 into 0)
        (cj.u + cj.c - cj.d).round() + 0.0,
        round6(100.0 * FLAT_TOP_LEVEL),
    ));
}
