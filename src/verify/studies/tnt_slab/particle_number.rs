//! The particle-number study (figures 15-18): the peaks every microsecond at each N,
//! the L1 errors and their observed orders, the work-precision charts and the four properties.

use super::comparison::{peak_state_metrics, peak_state_names, peak_state_values, variant_key};
use super::params::{label, peak_spacing};
use super::similarity::{SIMILARITY, Similarity, similarity, similarity_keys, similarity_text};
use super::{Family, Study, families, us};
use crate::evaluation::order::{self, OrderCells};
use crate::problems::tnt_slab::measure::clear_of_ends_key;
use crate::problems::tnt_slab::measure::{DetonationMetrics, EnergyBudget};
use crate::problems::tnt_slab::reference::{CjState, ESTIMATE_GAMMA};
use crate::problems::tnt_slab::{FRONT_BAND_H0, PAPER_DT, PAPER_PARTICLES, TntSlab};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, fixed, joined, round6, sci};
use crate::verify::studies::MetricNames;
use crate::verify::studies::tnt_properties::{self, PerN};
use std::collections::BTreeMap;

/// The SI unit of a state field of the slab, as its errors are measured.
fn si_unit(q: &str) -> &'static str {
    match q {
        "p" => "Pa",
        "rho" => "kg/m^3",
        "v" => "m/s",
        "e" => "J/kg",
        _ => "unknown unit",
    }
}

/// The quantities of the peaks of figures 15-18.
const PEAK_QUANTITIES: [&str; 4] = ["p", "v", "rho", "e"];

/// The peaks of figures 15-18: quantity, axis label, scale and exact (C-J) value.
fn peak_fields(cj: &CjState) -> [(&'static str, &'static str, f64, f64); 4] {
    let [p, v, rho, e] = PEAK_QUANTITIES;
    [
        (p, "max p (GPa)", 1e-9, cj.p),
        (v, "max |v| (m/s)", 1.0, cj.u),
        (rho, "max rho (kg/m^3)", 1.0, cj.rho),
        (e, "max e (MJ/kg)", 1e-6, cj.e),
    ]
}

/// The quantities whose L1 at `t_end` a family's orders are fitted to: behind the front,
/// then over the whole slab clear of the ends.
fn order_quantities() -> Vec<String> {
    let behind = ["p", "rho", "v"];
    let mut out: Vec<String> = behind.iter().map(|q| q.to_string()).collect();
    out.extend(behind.iter().map(|q| clear_of_ends_key(q)));
    out
}

/// The metric of the observed order of L1(`q`) of family `v`.
pub(super) fn order_key(v: &str, q: &str) -> String {
    format!("{v}.order.l1.{q}")
}

/// The metric `what` of family `v`'s run at `n` particles.
fn run_key(v: &str, n: usize, what: &str) -> String {
    format!("{v}.n{n}.{what}")
}

/// A run that broke down.
const FAILED: &str = "failed";
/// What a run that reached the late time records, in the order written: its oscillation,
/// its peak over `p_cj`, its energy drift.
const RUN_METRICS: [&str; 3] = ["oscillation", "peak_p_over_cj", "energy.max_relative_drift"];

/// The prefix of the metrics of a family's finest run (the last to write them).
fn finest_prefix(v: &str) -> String {
    format!("{v}.finest")
}

/// The metrics of a family's finest run besides its peak state, in the order written.
const FINEST_METRICS: [&str; 3] = ["peak_p_over_cj", "peak_p_gpa", "l1_p_over_cj"];

/// The metrics of the trend of family `v`'s peak of `q` with N: its error ratio (finest
/// over coarsest) and its finest over the exact.
fn trend_keys(v: &str, q: &str) -> [String; 2] {
    [
        format!("{v}.nstudy.{q}_peak_error_ratio"),
        format!("{v}.nstudy.finest.{q}_peak_over_exact"),
    ]
}

/// The metric of the trend of family `v`'s energy drift with N.
fn drift_ratio_key(v: &str) -> String {
    format!("{v}.nstudy.drift_ratio")
}

/// The metrics of the particle-number study over the families `families` (key, counts):
/// each run's (as it ran), the trends and orders (as measured), the similarity and the four
/// properties (always).
pub(super) fn particle_number_metrics(m: &mut MetricNames, families: &[(String, Vec<usize>)]) {
    for (v, ns) in families {
        for &n in ns {
            m.measured(run_key(v, n, FAILED));
            m.extend_measured(RUN_METRICS.map(|what| run_key(v, n, what)));
        }
        let finest = finest_prefix(v);
        m.extend_measured(FINEST_METRICS.map(|what| variant_key(&finest, what)));
        m.extend_measured(peak_state_names(&finest));
        for q in PEAK_QUANTITIES {
            m.extend_measured(trend_keys(v, q));
        }
        m.measured(drift_ratio_key(v));
        for q in order_quantities() {
            m.order(&order_key(v, &q), ns.len());
        }
        m.extend(similarity_keys(v));
        m.extend(tnt_properties::judged_names(v));
    }
    m.extend(SIMILARITY.map(String::from));
}

fn peak_of(m: &DetonationMetrics, q: &str) -> f64 {
    match q {
        "p" => m.peaks.p,
        "v" => m.peaks.v,
        "rho" => m.peaks.rho,
        _ => m.peaks.e,
    }
}

/// The mean peak from the second peak time on (the first is still marked by the initiation).
fn mean_peak(h: &[DetonationMetrics], q: &str) -> f64 {
    let later = if h.len() > 1 { &h[1..] } else { h };
    later.iter().map(|m| peak_of(m, q)).sum::<f64>() / later.len() as f64
}

/// The tables the families fill: the particle-number rows, the order rows and the L1 lines.
#[derive(Default)]
struct FamilyTables {
    nstudy_rows: Vec<Vec<String>>,
    order_rows: Vec<Vec<String>>,
    l1_series: BTreeMap<String, Vec<Series>>,
    property_rows: Vec<Vec<String>>,
    /// L1(p) behind the front against pair interactions and against wall seconds.
    work_series: [Vec<Series>; 2],
    /// Each family's label and what it misses of the four properties.
    shortfalls: Vec<(String, Vec<String>)>,
    /// The similarity check over every family.
    similarity: Similarity,
    /// Half the range of the first particle-number variant's peak p (Pa) at the main N, from
    /// the second peak time on.
    peak_jitter: Option<f64>,
}

/// Half the range of the peak pressure over a history, from its second time on (the first
/// is still marked by the initiation).
fn peak_jitter(h: &[DetonationMetrics]) -> f64 {
    let later = if h.len() > 1 { &h[1..] } else { h };
    let (lo, hi) = later
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), m| {
            (lo.min(m.peaks.p), hi.max(m.peaks.p))
        });
    0.5 * (hi - lo)
}

/// The measurements of a family's runs: peak histories per N, and L1 errors at `t_end`
/// against dx.
#[derive(Default)]
struct FamilyRuns {
    histories: Vec<(usize, Vec<DetonationMetrics>)>,
    dxs: Vec<f64>,
    /// Pair interactions and wall seconds of each run (the work of the work-precision charts).
    pairs: Vec<f64>,
    wall: Vec<f64>,
    l1: BTreeMap<String, Vec<f64>>,
    /// The late snapshot's measurements at each N, for the four properties.
    per_n: PerN,
}

pub(super) fn particle_number_section(s: &Study, name: &str, r: &mut Report) {
    let p = s.p;
    r.push(&format!(
        "## Particle-number study (figures 15-18)\n\nN = {:?}, dt = {PAPER_DT:e} ({PAPER_PARTICLES}/N) s, h0 = {} dx, w = {} dx; peaks every \
         {} us from {} to {} us.\n\n",
        p.refinement,
        round6(s.set.scene.h0 / s.set.scene.dx()),
        round6(s.set.scene.burn_width / s.set.scene.dx()),
        us(peak_spacing(p)),
        us(p.peak_times[0]),
        us(*p.peak_times.last().unwrap_or(&p.t_end))
    ));
    let mut tables = FamilyTables::default();
    for f in families(p) {
        let runs = family_runs(s, r, &f, &mut tables.nstudy_rows);
        family_trends(s, r, &f.key, &runs.histories);
        if f.candidate.is_none() && Some(f.variant) == p.refinement_variants.first() {
            peak_charts(s, name, r, &f.key, &runs.histories);
            tables.peak_jitter = runs
                .histories
                .iter()
                .find(|(n, _)| *n == p.particles)
                .map(|(_, h)| peak_jitter(h));
        }
        family_orders(r, &f, &runs, &mut tables);
        // the same h0/dx, ramp and layout about the detonation point in cells (N odd puts a
        // particle on it; a candidate's h0/dx may grow with N), and nothing of the coarse run
        // has met an end
        let similar = |n: usize, t: f64| {
            let (coarse, fine) = (f.scene(p, n), f.scene(p, 2 * n));
            let cells = |s: &TntSlab| (s.h0 / s.dx(), s.burn_width / s.dx(), s.grid_offset());
            let ((h, w, o), (h2, w2, o2)) = (cells(&coarse), cells(&fine));
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
            same(h, h2) && same(w, w2) && same(o, o2) && coarse.front_far_from_ends(t)
        };
        tables
            .similarity
            .add(similarity(r, &f.key, &runs.histories, s.set.cj.p, &similar));
        let judged = tnt_properties::judge(r, &f.key, &f.label(), &runs.per_n, &p.targets);
        tables.property_rows.push(judged.row);
        tables.shortfalls.push((f.label(), judged.shortfalls));
    }
    particle_number_tables(s, name, r, &tables);
    similarity_text(r, &tables.similarity);
    properties_section(s, r, &tables);
}

/// The TNT slab's work-precision charts: L1(p) behind the front at t_end against the pair
/// interactions of the run (deterministic) and against its wall seconds (this machine, its
/// load: charted, never gated).
fn work_precision_charts(name: &str, r: &mut Report, tables: &FamilyTables) {
    r.push(
        "Work against precision for every family: L1(p) behind the front at t_end against the pair interactions \
         of each run and against its wall time on this machine (charts *work-pairs* and *work-wall*).\n\n",
    );
    for (k, (suffix, x_label)) in [
        ("pairs", "pair interactions (count)"),
        ("wall", "wall time on this machine (s)"),
    ]
    .into_iter()
    .enumerate()
    {
        let chart = Chart {
            title: format!("L1(p) behind the front at t_end against {x_label}"),
            x_label: x_label.into(),
            y_label: "L1(p) (Pa)".into(),
            log_x: true,
            log_y: true,
            series: tables.work_series[k].clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-work-{suffix}.svg", name));
    }
}

/// The four properties of every family, and what each one misses.
fn properties_section(s: &Study, r: &mut Report, tables: &FamilyTables) {
    r.push(&tnt_properties::reading_preamble(
        &s.p.targets,
        &us(s.set.late),
    ));
    r.table(&tnt_properties::HEADER, &tables.property_rows);
    let complete: Vec<&String> = tables
        .shortfalls
        .iter()
        .filter(|(_, short)| short.is_empty())
        .map(|(l, _)| l)
        .collect();
    let mut text = if complete.is_empty() {
        "\nNo family has all of them. What each misses or leaves unestablished:\n\n".to_string()
    } else {
        format!(
            "\nEvery target holds for: {}. What the others miss or leave unestablished:\n\n",
            joined(&complete, |l| l.to_string())
        )
    };
    for (l, short) in tables.shortfalls.iter().filter(|(_, v)| !v.is_empty()) {
        text.push_str(&format!("- {l}: {}.\n", short.join("; ")));
    }
    text.push('\n');
    r.push(&text);
}

/// Measure a family's runs, with their table rows, metrics and golden values.
fn family_runs(
    s: &Study,
    r: &mut Report,
    f: &Family,
    nstudy_rows: &mut Vec<Vec<String>>,
) -> FamilyRuns {
    let (p, cj) = (s.p, s.set.cj);
    let v = f.key.as_str();
    let mut runs = FamilyRuns::default();
    for &n in f.ns {
        let Some(d) = s.find(v, n) else { continue };
        if let Some(failure) = &d.record.failure {
            nstudy_rows.push(vec![f.label(), n.to_string(), format!("failed: {failure}")]);
            r.metric(run_key(v, n, FAILED), 1.0);
            continue;
        }
        let hist: Vec<DetonationMetrics> = p
            .peak_times
            .iter()
            .filter_map(|&t| d.snapshot(t).map(|st| s.measure(d, st, t)))
            .collect();
        let Some(final_state) = &d.record.final_state else {
            continue;
        };
        let fm = s.measure(d, final_state, p.t_end);
        runs.dxs.push(d.scene.dx());
        runs.pairs.push(d.record.pair_interactions as f64);
        runs.wall.push(d.record.wall_seconds);
        for q in order_quantities() {
            runs.l1
                .entry(q.clone())
                .or_default()
                .push(fm.errors.get(&q).map(|e| e.l1).unwrap_or(f64::NAN));
        }
        let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
        if let Some(m) = hist
            .iter()
            .find(|m| (m.time - s.set.late).abs() <= 1e-9 * s.set.late)
        {
            let pn = &mut runs.per_n;
            pn.n.push(n);
            pn.peak_over_cj.push(m.peaks.p / cj.p);
            pn.plateau_error
                .push(m.plateau.map_or(f64::NAN, |pl| pl.p_relative_error));
            pn.drift.push(budget.max_relative_drift);
            pn.oscillation
                .push(m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation));
            let [oscillation_key, _, _] = RUN_METRICS.map(|what| run_key(v, n, what));
            r.metric(
                oscillation_key,
                m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation),
            );
            // the finest N's (the last to write it)
            let finest = finest_prefix(v);
            peak_state_metrics(r, &finest, peak_state_values(m, &cj));
            let l1 = fm.errors.get("p").map_or(f64::NAN, |e| e.l1);
            let values = [m.peaks.p / cj.p, m.peaks.p / 1e9, l1 / cj.p];
            for (what, value) in FINEST_METRICS.into_iter().zip(values) {
                r.metric(variant_key(&finest, what), value);
            }
        }
        if let Some(m) = hist.last() {
            nstudy_rows.push(vec![
                f.label(),
                n.to_string(),
                fixed(m.peaks.p / 1e9, 3),
                fixed(mean_peak(&hist, "p") / 1e9, 3),
                fixed(m.peaks.v, 1),
                fixed(m.peaks.rho, 1),
                fixed(m.peaks.e / 1e6, 4),
                m.plateau
                    .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
                    .unwrap_or("n/a".into()),
                m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
                sci(budget.max_relative_drift),
                fm.errors
                    .get("p")
                    .map(|e| sci(e.l1 / cj.p))
                    .unwrap_or_default(),
                format!("{:.2}", d.record.wall_seconds),
            ]);
            let [_, peak_key, drift_key] = RUN_METRICS.map(|what| run_key(v, n, what));
            r.metric(peak_key, m.peaks.p / cj.p);
            r.metric(drift_key, budget.max_relative_drift);
        }
        r.golden(
            format!("{v}.n{n}"),
            serde_json::json!({
                "peaks_p": hist.iter().map(|m| round6(m.peaks.p)).collect::<Vec<_>>(),
                "peaks_rho": hist.iter().map(|m| round6(m.peaks.rho)).collect::<Vec<_>>(),
                "l1_p": fm.errors.get("p").map(|e| round6(e.l1)),
                "drift": round6(budget.max_relative_drift),
            }),
        );
        runs.histories.push((n, hist));
    }
    runs
}

/// The trend of the time-averaged peak errors with N (coarsest against finest).
fn family_trends(
    s: &Study,
    r: &mut Report,
    v: &str,
    histories: &[(usize, Vec<DetonationMetrics>)],
) {
    let (Some(first), Some(last)) = (histories.first(), histories.last()) else {
        return;
    };
    for (q, _, _, exact) in peak_fields(&s.set.cj) {
        let (a, b) = (mean_peak(&first.1, q), mean_peak(&last.1, q));
        let (ea, eb) = ((a - exact).abs(), (b - exact).abs());
        let [ratio_key, over_exact_key] = trend_keys(v, q);
        r.metric(ratio_key, eb / ea);
        r.metric(over_exact_key, b / exact);
    }
    let drift = |n: usize| {
        s.find(v, n)
            .map(|d| EnergyBudget::new(&d.scene, &d.record.budgets).max_relative_drift)
            .unwrap_or(f64::NAN)
    };
    r.metric(drift_ratio_key(v), drift(last.0) / drift(first.0));
}

/// Figures 15-18: the peaks every microsecond at each N against the exact ones.
fn peak_charts(
    s: &Study,
    name: &str,
    r: &mut Report,
    v: &str,
    histories: &[(usize, Vec<DetonationMetrics>)],
) {
    let p = s.p;
    for (q, unit, scale, exact) in peak_fields(&s.set.cj) {
        let mut series: Vec<Series> = histories
            .iter()
            .map(|(n, h)| Series {
                label: format!("N = {n}"),
                x: h.iter().map(|m| m.time * 1e6).collect(),
                y: h.iter().map(|m| peak_of(m, q) * scale).collect(),
                style: SeriesStyle::LineAndPoints,
            })
            .collect();
        let (t0, t1) = (
            p.peak_times[0] * 1e6,
            p.peak_times.last().unwrap_or(&p.t_end) * 1e6,
        );
        series.push(Series {
            label: "exact (C-J)".into(),
            x: vec![t0, t1],
            y: vec![exact * scale; 2],
            style: SeriesStyle::Dashed,
        });
        if q == "p" {
            series.push(Series {
                label: format!(
                    "gamma = {ESTIMATE_GAMMA} estimate ({:.2} GPa)",
                    s.set.g3p / 1e9
                ),
                x: vec![t0, t1],
                y: vec![s.set.g3p * scale; 2],
                style: SeriesStyle::Dashed,
            });
        }
        let chart = Chart {
            title: format!("Peak {q} every microsecond, {}", label(v)),
            x_label: "t (us)".into(),
            y_label: unit.into(),
            series,
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-peak-{q}-{v}.svg", name));
    }
}

/// The observed L1 orders of a family, and its lines of the L1 charts.
fn family_orders(r: &mut Report, f: &Family, runs: &FamilyRuns, tables: &mut FamilyTables) {
    let v = f.key.as_str();
    for (q, errs) in &runs.l1 {
        let ok: Vec<(f64, f64)> = runs
            .dxs
            .iter()
            .zip(errs)
            .filter(|(_, e)| e.is_finite() && **e > 0.0)
            .map(|(h, e)| (*h, *e))
            .collect();
        let hs: Vec<f64> = ok.iter().map(|x| x.0).collect();
        let es: Vec<f64> = ok.iter().map(|x| x.1).collect();
        if q == "p" {
            for (k, work) in [&runs.pairs, &runs.wall].into_iter().enumerate() {
                let pts: Vec<(f64, f64)> = work
                    .iter()
                    .zip(errs)
                    .filter(|(w, e)| e.is_finite() && **e > 0.0 && **w > 0.0)
                    .map(|(w, e)| (*w, *e))
                    .collect();
                tables.work_series[k].push(Series {
                    label: f.label(),
                    x: pts.iter().map(|x| x.0).collect(),
                    y: pts.iter().map(|x| x.1).collect(),
                    style: SeriesStyle::LineAndPoints,
                });
            }
        }
        if !q.contains('.') {
            tables.l1_series.entry(q.clone()).or_default().push(Series {
                label: f.label(),
                x: hs.clone(),
                y: es.clone(),
                style: SeriesStyle::LineAndPoints,
            });
        }
        let row = order::fit_row(
            r,
            order_key(v, q),
            &hs,
            &es,
            OrderCells::WithPairwise,
            vec![f.label(), q.clone()],
            vec![joined(&es, |e| sci(*e))],
        );
        tables.order_rows.push(row);
    }
}

fn particle_number_tables(s: &Study, name: &str, r: &mut Report, tables: &FamilyTables) {
    let (p, cj) = (s.p, s.set.cj);
    r.push(&format!(
        "\nAt the last peak time ({} us); *mean max p* averages the peaks from the second peak time on (the first \
         is still marked by the initiation): the peak of a single snapshot jitters by about +-{} GPa with the phase \
         of the burn ramp against the particle spacing.\n\n",
        us(*p.peak_times.last().unwrap_or(&p.t_end)),
        tables
            .peak_jitter
            .map_or("n/a".into(), |j| crate::verify::studies::prose::about(j / 1e9)),
    ));
    r.table(
        &[
            "variant",
            "N",
            "max p (GPa)",
            "mean max p (GPa)",
            "max |v|",
            "max rho",
            "max e (MJ/kg)",
            "plateau p error",
            "fluctuation p",
            "max energy drift",
            "L1(p)/p_cj at t_end",
            "wall s",
        ],
        &tables.nstudy_rows,
    );
    r.push(&format!(
        "\nExact: max p = {:.3} GPa, max |v| = {:.1} m/s, max rho = {:.1} kg/m^3, max e = {:.4} MJ/kg (the C-J state).\n\n",
        cj.p / 1e9,
        cj.u,
        cj.rho,
        cj.e / 1e6
    ));
    r.push(&format!(
        "### L1 errors against the exact reference and observed orders\n\nAt t_end = {} us. Order = least-squares slope \
         of log L1 against log dx with its 95 % confidence interval (Student t), and the pairwise orders from coarse to \
         fine. `q` = behind the front (|x| <= D t - {FRONT_BAND_H0} h0); `q.all` = the whole slab clear of the ends, front \
         included.\n\n",
        us(p.t_end)
    ));
    r.table(
        &[
            "variant",
            "quantity",
            "order",
            "95 % CI",
            "pairwise",
            "L1 (coarse to fine)",
        ],
        &tables.order_rows,
    );
    r.push("\n");
    work_precision_charts(name, r, tables);
    for (q, series) in tables.l1_series.clone() {
        let chart = Chart {
            title: format!("L1({q}) behind the front at t_end against dx"),
            x_label: "dx (m)".into(),
            y_label: format!("L1({q}) ({})", si_unit(&q)),
            log_x: true,
            log_y: true,
            series,
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-l1-{q}.svg", name));
    }
}
