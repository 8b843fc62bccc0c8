//! The particle-number study (figures 15-18): the peaks every microsecond at each N,
//! the L1 errors and their observed orders, the work-precision charts and the four properties.

use super::comparison::{peak_state_metrics, peak_state_names, variant_key};
use super::family::{
    FamilyOrder, FamilyOutcome, FamilyResult, FamilyRun, PEAK_QUANTITIES, order_quantities,
    peak_fields, peak_of,
};
use super::params::{Params, label, peak_spacing};
use super::setting::Setting;
use super::similarity::{
    SIMILARITY, Similarity, similarity_keys, similarity_metrics, similarity_text,
};
use super::{Study, families, us};
use crate::evaluation::order;
use crate::problems::tnt_slab::measure::DetonationMetrics;
use crate::problems::tnt_slab::reference::ESTIMATE_GAMMA;
use crate::problems::tnt_slab::{FRONT_BAND_H0, PAPER_DT, PAPER_PARTICLES};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, fixed, joined, round6, sci};
use crate::verify::studies::MetricNames;
use crate::verify::studies::tnt_properties;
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

/// The particle-number study's results: every family measured, figures 15-18 of the first
/// particle-number variant, and the charts and checks over every family.
#[derive(Debug, Clone)]
pub(super) struct ParticleNumber {
    /// Every family, in the order of [`families`].
    pub(super) families: Vec<FamilyResult>,
    /// Figures 15-18: the first particle-number variant's key and, per field of
    /// [`peak_fields`], its lines.
    peak_charts: Option<(String, Vec<Vec<Series>>)>,
    /// Half the range of that variant's peak p (Pa) at the main N, from the second peak time
    /// on.
    peak_jitter: Option<f64>,
    /// L1(p) behind the front against pair interactions and against wall seconds.
    work_series: [Vec<Series>; 2],
    /// L1 of each quantity behind the front against dx, a line per family.
    l1_series: BTreeMap<String, Vec<Series>>,
    /// The similarity check over every family.
    similarity: Similarity,
}

impl ParticleNumber {
    /// The family of key `key`.
    pub(super) fn family(&self, key: &str) -> Option<&FamilyResult> {
        self.families.iter().find(|f| f.key == key)
    }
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

/// The particle-number study of the study `s`.
pub(super) fn evaluate(s: &Study) -> ParticleNumber {
    let p = s.p;
    let mut out = ParticleNumber {
        families: vec![],
        peak_charts: None,
        peak_jitter: None,
        work_series: [vec![], vec![]],
        l1_series: BTreeMap::new(),
        similarity: Similarity::default(),
    };
    for f in families(p) {
        let fam = super::family::evaluate(s, &f);
        if f.candidate.is_none() && Some(f.variant) == p.refinement_variants.first() {
            out.peak_charts = Some((fam.key.clone(), peak_series(s, &fam.histories)));
            out.peak_jitter = fam
                .histories
                .iter()
                .find(|(n, _)| *n == p.particles)
                .map(|(_, h)| peak_jitter(h));
        }
        order_series(&fam, &mut out);
        out.similarity.add(fam.similarity);
        out.families.push(fam);
    }
    out
}

/// A family's lines of the work-precision and L1 charts.
fn order_series(f: &FamilyResult, out: &mut ParticleNumber) {
    for o in &f.orders {
        if let Some(work) = &o.work {
            for (k, pts) in work.iter().enumerate() {
                out.work_series[k].push(Series {
                    label: f.label.clone(),
                    x: pts.iter().map(|x| x.0).collect(),
                    y: pts.iter().map(|x| x.1).collect(),
                    style: SeriesStyle::LineAndPoints,
                });
            }
        }
        if !o.q.contains('.') {
            out.l1_series.entry(o.q.clone()).or_default().push(Series {
                label: f.label.clone(),
                x: o.hs.clone(),
                y: o.es.clone(),
                style: SeriesStyle::LineAndPoints,
            });
        }
    }
}

/// Figures 15-18's lines: the peaks every microsecond at each N against the exact ones.
fn peak_series(s: &Study, histories: &[(usize, Vec<DetonationMetrics>)]) -> Vec<Vec<Series>> {
    let p = s.p;
    peak_fields(&s.set.cj)
        .into_iter()
        .map(|(q, _, scale, exact)| {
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
            series
        })
        .collect()
}

/// The rows the families fill: the particle-number table's and the order table's.
#[derive(Default)]
struct FamilyRows {
    nstudy: Vec<Vec<String>>,
    orders: Vec<Vec<String>>,
}

/// The particle-number study's section: figures 15-18, the tables, the charts, the
/// similarity check and the four properties, with every family's metrics.
pub(super) fn particle_number_section(
    p: &Params,
    set: &Setting,
    name: &str,
    pn: &ParticleNumber,
    r: &mut Report,
) {
    r.push(&format!(
        "## Particle-number study (figures 15-18)\n\nN = {:?}, dt = {PAPER_DT:e} ({PAPER_PARTICLES}/N) s, h0 = {} dx, w = {} dx; peaks every \
         {} us from {} to {} us.\n\n",
        p.refinement,
        round6(set.scene.h0 / set.scene.dx()),
        round6(set.scene.burn_width / set.scene.dx()),
        us(peak_spacing(p)),
        us(p.peak_times[0]),
        us(*p.peak_times.last().unwrap_or(&p.t_end))
    ));
    let mut rows = FamilyRows::default();
    for f in &pn.families {
        family_metrics(set, r, f, &mut rows.nstudy);
        if let Some((v, charts)) = &pn.peak_charts
            && *v == f.key
        {
            peak_charts(set, name, r, v, charts);
        }
        for o in &f.orders {
            rows.orders.push(order_row(r, f, o));
        }
        similarity_metrics(r, &f.key, &f.similarity);
        tnt_properties::record(r, &f.key, &f.judged);
    }
    particle_number_tables(p, set, name, r, pn, &rows);
    similarity_text(r, &pn.similarity);
    properties_section(p, set, pn, r);
}

/// A family's runs: their table rows, metrics and golden values, its finest run's and its
/// trends' metrics.
fn family_metrics(set: &Setting, r: &mut Report, f: &FamilyResult, nstudy: &mut Vec<Vec<String>>) {
    let v = f.key.as_str();
    for run in &f.runs {
        match run {
            FamilyOutcome::Failed(n, failure) => {
                nstudy.push(vec![
                    f.label.clone(),
                    n.to_string(),
                    format!("failed: {failure}"),
                ]);
                r.metric(run_key(v, *n, FAILED), 1.0);
            }
            FamilyOutcome::Ran(run) => {
                if let Some(row) = run_metrics(r, f, run) {
                    nstudy.push(row);
                }
            }
        }
    }
    let finest = finest_prefix(v);
    peak_state_metrics(r, &finest, f.finest_peak_state);
    if let Some(values) = f.finest {
        for (what, value) in FINEST_METRICS.into_iter().zip(values) {
            r.metric(variant_key(&finest, what), value);
        }
    }
    if let Some(t) = &f.trends {
        for ((q, _, _, _), (ratio, over_exact)) in peak_fields(&set.cj).into_iter().zip(t.peaks) {
            let [ratio_key, over_exact_key] = trend_keys(v, q);
            r.metric(ratio_key, ratio);
            r.metric(over_exact_key, over_exact);
        }
        r.metric(drift_ratio_key(v), t.drift_ratio);
    }
}

/// One run of a family: its metrics, golden values and, when it took a peak time, its row.
fn run_metrics(r: &mut Report, f: &FamilyResult, run: &FamilyRun) -> Option<Vec<String>> {
    let (v, n) = (f.key.as_str(), run.n);
    let [oscillation_key, peak_key, drift_key] = RUN_METRICS.map(|what| run_key(v, n, what));
    if let Some(at) = run.at_late {
        r.metric(oscillation_key, at.oscillation);
    }
    let row = run.last.as_ref().map(|last| {
        let m = &last.m;
        r.metric(peak_key, last.peak_p_over_cj);
        r.metric(drift_key, run.drift);
        vec![
            f.label.clone(),
            n.to_string(),
            fixed(m.peaks.p / 1e9, 3),
            fixed(last.mean_peak_p / 1e9, 3),
            fixed(m.peaks.v, 1),
            fixed(m.peaks.rho, 1),
            fixed(m.peaks.e / 1e6, 4),
            m.plateau
                .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
                .unwrap_or("n/a".into()),
            m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
            sci(run.drift),
            run.l1_p_over_cj.map(sci).unwrap_or_default(),
            format!("{:.2}", run.wall_seconds),
        ]
    });
    r.golden(
        format!("{v}.n{n}"),
        serde_json::json!({
            "peaks_p": run.peaks_p.iter().map(|p| round6(*p)).collect::<Vec<_>>(),
            "peaks_rho": run.peaks_rho.iter().map(|p| round6(*p)).collect::<Vec<_>>(),
            "l1_p": run.l1_p.map(round6),
            "drift": round6(run.drift),
        }),
    );
    row
}
/// A family's order of L1(`q`): recorded under its key, and its row of the order table.
fn order_row(r: &mut Report, f: &FamilyResult, o: &FamilyOrder) -> Vec<String> {
    order::fitted_row(
        r,
        order_key(&f.key, &o.q),
        &o.fit,
        order::OrderCells::WithPairwise,
        vec![f.label.clone(), o.q.clone()],
        vec![joined(&o.es, |e| sci(*e))],
    )
}

/// Figures 15-18: the peaks every microsecond at each N against the exact ones.
fn peak_charts(set: &Setting, name: &str, r: &mut Report, v: &str, charts: &[Vec<Series>]) {
    for ((q, unit, _, _), series) in peak_fields(&set.cj).into_iter().zip(charts) {
        let chart = Chart {
            title: format!("Peak {q} every microsecond, {}", label(v)),
            x_label: "t (us)".into(),
            y_label: unit.into(),
            series: series.clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-peak-{q}-{v}.svg", name));
    }
}

/// The TNT slab's work-precision charts: L1(p) behind the front at t_end against the pair
/// interactions of the run (deterministic) and against its wall seconds (this machine, its
/// load: charted, never gated).
fn work_precision_charts(name: &str, r: &mut Report, pn: &ParticleNumber) {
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
            series: pn.work_series[k].clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-work-{suffix}.svg", name));
    }
}

/// The four properties of every family, and what each one misses.
fn properties_section(p: &Params, set: &Setting, pn: &ParticleNumber, r: &mut Report) {
    let last = p.peak_times.iter().copied().fold(set.late, f64::max);
    r.push(&tnt_properties::reading_preamble(
        &p.targets,
        &us(set.late),
        &us(last),
    ));
    let rows: Vec<Vec<String>> = pn
        .families
        .iter()
        .map(|f| tnt_properties::row(&f.label, &f.judged))
        .collect();
    r.table(&tnt_properties::HEADER, &rows);
    let shortfalls: Vec<(&String, Vec<String>)> = pn
        .families
        .iter()
        .map(|f| (&f.label, tnt_properties::shortfalls(&f.judged)))
        .collect();
    let complete: Vec<&String> = shortfalls
        .iter()
        .filter(|(_, short)| short.is_empty())
        .map(|(l, _)| *l)
        .collect();
    let mut text = if complete.is_empty() {
        "\nNo family has all of them. What each misses or leaves unestablished:\n\n".to_string()
    } else {
        format!(
            "\nEvery target holds for: {}. What the others miss or leave unestablished:\n\n",
            joined(&complete, |l| l.to_string())
        )
    };
    for (l, short) in shortfalls.iter().filter(|(_, v)| !v.is_empty()) {
        text.push_str(&format!("- {l}: {}.\n", short.join("; ")));
    }
    text.push('\n');
    r.push(&text);
}

fn particle_number_tables(
    p: &Params,
    set: &Setting,
    name: &str,
    r: &mut Report,
    pn: &ParticleNumber,
    rows: &FamilyRows,
) {
    let cj = set.cj;
    r.push(&format!(
        "\nAt the last peak time ({} us); *mean max p* averages the peaks from the second peak time on (the first \
         is still marked by the initiation): the peak of a single snapshot jitters by about +-{} GPa with the phase \
         of the burn ramp against the particle spacing.\n\n",
        us(*p.peak_times.last().unwrap_or(&p.t_end)),
        pn.peak_jitter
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
        &rows.nstudy,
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
        &rows.orders,
    );
    r.push("\n");
    work_precision_charts(name, r, pn);
    for (q, series) in pn.l1_series.clone() {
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
