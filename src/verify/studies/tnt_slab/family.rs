//! One family of the particle-number study, measured: its runs at each N, the trends of its
//! peaks with N, its observed L1 orders, its similarity check and the four properties.

use super::comparison::peak_state_values;
use super::similarity::{Similarity, similarity};
use super::{Family, Study};
use crate::failure::SimulationFailure;
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::measure::{DetonationMetrics, EnergyBudget, clear_of_ends_key};
use crate::problems::tnt_slab::reference::CjState;
use crate::verify::studies::tnt_properties::{self, Judgement, PerN, Snapshot, TimedOrder};
use std::collections::BTreeMap;

/// The quantities of the peaks of figures 15-18.
pub(super) const PEAK_QUANTITIES: [&str; 4] = ["p", "v", "rho", "e"];

/// The peaks of figures 15-18: quantity, axis label, scale and exact (C-J) value.
pub(super) fn peak_fields(cj: &CjState) -> [(&'static str, &'static str, f64, f64); 4] {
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
pub(super) fn order_quantities() -> Vec<String> {
    let behind = ["p", "rho", "v"];
    let mut out: Vec<String> = behind.iter().map(|q| q.to_string()).collect();
    out.extend(behind.iter().map(|q| clear_of_ends_key(q)));
    out
}

/// What a run of a family records at the late time.
#[derive(Debug, Clone, Copy)]
pub(super) struct AtLate {
    /// The oscillation of p (NaN when not measured).
    pub(super) oscillation: f64,
}

/// What the last peak time of a run shows (the particle-number table's row).
#[derive(Debug, Clone)]
pub(super) struct LastPeak {
    /// The measurement at the last peak time.
    pub(super) m: DetonationMetrics,
    /// The mean peak p from the second peak time on.
    pub(super) mean_peak_p: f64,
    /// Its peak p over `p_cj`.
    pub(super) peak_p_over_cj: f64,
}

/// A run of a family that reached its end.
#[derive(Debug, Clone)]
pub(super) struct FamilyRun {
    /// Its particle count.
    pub(super) n: usize,
    /// The peaks at the peak times it took.
    pub(super) peaks_p: Vec<f64>,
    pub(super) peaks_rho: Vec<f64>,
    /// L1(p) behind the front at `t_end`.
    pub(super) l1_p: Option<f64>,
    /// L1(p) behind the front at `t_end` over `p_cj`.
    pub(super) l1_p_over_cj: Option<f64>,
    /// The largest relative energy drift.
    pub(super) drift: f64,
    /// The run's wall time (s).
    pub(super) wall_seconds: f64,
    /// What it records at the late time, when a peak time is the late time.
    pub(super) at_late: Option<AtLate>,
    /// The last peak time's row, when it took any peak time.
    pub(super) last: Option<LastPeak>,
}

/// A run of a family: reached its end, or broke down (a run without a final state and no
/// failure is left out).
#[derive(Debug, Clone)]
pub(super) enum FamilyOutcome {
    /// It broke down.
    Failed(usize, SimulationFailure),
    /// It reached its end.
    Ran(Box<FamilyRun>),
}

/// The trend of a family's peaks with N (coarsest against finest).
#[derive(Debug, Clone, Copy)]
pub(super) struct Trends {
    /// Per quantity of [`peak_fields`]: the time-averaged peak error's ratio (finest over
    /// coarsest) and the finest's mean peak over the exact.
    pub(super) peaks: [(f64, f64); 4],
    /// The energy drift's ratio (finest over coarsest).
    pub(super) drift_ratio: f64,
}

/// An observed L1 order of a family: the quantity, the errors fitted and the fit.
#[derive(Debug, Clone)]
pub(super) struct FamilyOrder {
    /// The quantity (an error key of the measurement).
    pub(super) q: String,
    /// The finite positive errors, coarse to fine, and their dx.
    pub(super) hs: Vec<f64>,
    pub(super) es: Vec<f64>,
    /// The fit of `es` against `hs`.
    pub(super) fit: Result<OrderFit, OrderError>,
    /// L1 against pair interactions and against wall seconds (for L1(p) only).
    pub(super) work: Option<[Vec<(f64, f64)>; 2]>,
}

impl FamilyOrder {
    /// `(slope, ci_low, ci_high)`, NaN where not fitted.
    pub(super) fn triple(&self) -> (f64, f64, f64) {
        fit_triple(&self.fit)
    }
}

/// `(slope, ci_low, ci_high)` of a fit, NaN where not fitted.
fn fit_triple(fit: &Result<OrderFit, OrderError>) -> (f64, f64, f64) {
    fit.as_ref().map_or((f64::NAN, f64::NAN, f64::NAN), |f| {
        let (lo, hi) = f.ci95.unwrap_or((f64::NAN, f64::NAN));
        (f.slope, lo, hi)
    })
}

/// `slope [low, high]` of an order (NaN where not fitted).
pub(super) fn order_text(order: Option<&FamilyOrder>) -> String {
    let (slope, lo, hi) = order.map_or((f64::NAN, f64::NAN, f64::NAN), FamilyOrder::triple);
    format!("{slope:.2} [{lo:.2}, {hi:.2}]")
}

/// A family, measured.
#[derive(Debug, Clone)]
pub(super) struct FamilyResult {
    /// Its key in metrics (a method or a candidate's name) and its label.
    pub(super) key: String,
    pub(super) label: String,
    /// Its particle counts.
    pub(super) ns: Vec<usize>,
    /// Its runs in the order of `ns`.
    pub(super) runs: Vec<FamilyOutcome>,
    /// The peak histories of the runs that reached their end.
    pub(super) histories: Vec<(usize, Vec<DetonationMetrics>)>,
    /// The finest N's (the last run's with a late time) peak over `p_cj`, in GPa and L1(p)
    /// over `p_cj`.
    pub(super) finest: Option<[f64; 3]>,
    /// The finest N's (the last run's with it) peak state.
    pub(super) finest_peak_state: Option<[f64; 3]>,
    /// The trends with N, when a run reached its end.
    pub(super) trends: Option<Trends>,
    /// The observed orders, by quantity.
    pub(super) orders: Vec<FamilyOrder>,
    /// The similarity check.
    pub(super) similarity: Similarity,
    /// The four properties.
    pub(super) judged: Judgement,
}

impl FamilyResult {
    /// The observed order of L1(`q`).
    pub(super) fn order(&self, q: &str) -> Option<&FamilyOrder> {
        self.orders.iter().find(|o| o.q == q)
    }

    /// The run at `n` that reached its end.
    pub(super) fn ran(&self, n: usize) -> Option<&FamilyRun> {
        self.runs.iter().find_map(|r| match r {
            FamilyOutcome::Ran(run) if run.n == n => Some(&**run),
            _ => None,
        })
    }
}

/// The measurements of a family's runs that its orders and properties are fitted to.
#[derive(Default)]
struct Measured {
    dxs: Vec<f64>,
    pairs: Vec<f64>,
    wall: Vec<f64>,
    l1: BTreeMap<String, Vec<f64>>,
    per_n: PerN,
    /// Per run with the late snapshot: its dx and L1(p) behind the front at each snapshot
    /// from the late one on, `(t, L1)`.
    later_l1: Vec<(f64, Vec<(f64, f64)>)>,
}

/// Measure family `f` of the study `s`.
pub(super) fn evaluate(s: &Study, f: &Family) -> FamilyResult {
    let mut measured = Measured::default();
    let mut runs = Vec::new();
    let mut histories = Vec::new();
    let (mut finest, mut finest_peak_state) = (None, None);
    for &n in f.ns {
        let Some(d) = s.find(&f.key, n) else { continue };
        if let Some(failure) = &d.record.failure {
            runs.push(FamilyOutcome::Failed(n, *failure));
            continue;
        }
        let Some((run, hist, late)) = family_run(s, d, n, &mut measured) else {
            continue;
        };
        if let Some((values, peak_state)) = late {
            finest = Some(values);
            finest_peak_state = peak_state.or(finest_peak_state);
        }
        runs.push(FamilyOutcome::Ran(Box::new(run)));
        histories.push((n, hist));
    }
    let orders = family_orders(&measured);
    let p_order = orders
        .iter()
        .find(|o| o.q == "p")
        .map_or((f64::NAN, f64::NAN, f64::NAN), FamilyOrder::triple);
    FamilyResult {
        key: f.key.clone(),
        label: f.label(),
        ns: f.ns.to_vec(),
        trends: trends(s, &f.key, &histories),
        similarity: family_similarity(s, f, &histories),
        judged: tnt_properties::judge(
            p_order,
            later_orders(&measured.later_l1),
            &measured.per_n,
            &s.p.targets,
        ),
        runs,
        histories,
        finest,
        finest_peak_state,
        orders,
    }
}

/// The finest values and peak state a run records at the late time.
type LateValues = ([f64; 3], Option<[f64; 3]>);

/// One run of a family that has a final state, measured; its peak history and what it
/// records at the late time.
fn family_run(
    s: &Study,
    d: &super::Done,
    n: usize,
    measured: &mut Measured,
) -> Option<(FamilyRun, Vec<DetonationMetrics>, Option<LateValues>)> {
    let (p, cj, late) = (s.p, s.set.cj, s.set.late);
    let hist: Vec<DetonationMetrics> = p
        .peak_times
        .iter()
        .filter_map(|&t| d.snapshot(t).map(|st| s.measure(d, st, t)))
        .collect();
    let final_state = d.record.final_state.as_ref()?;
    let fm = s.measure(d, final_state, p.t_end);
    measured.dxs.push(d.scene.dx());
    measured.pairs.push(d.record.pair_interactions as f64);
    measured.wall.push(d.record.wall_seconds);
    for q in order_quantities() {
        let e = fm.errors.get(&q).map(|e| e.l1).unwrap_or(f64::NAN);
        measured.l1.entry(q).or_default().push(e);
    }
    let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
    let l1_p = fm.errors.get("p").map(|e| e.l1);
    let mut late_values = None;
    let mut at_late = None;
    if let Some(m) = hist.iter().find(|m| at_time(m.time, late)) {
        let pn = &mut measured.per_n;
        pn.n.push(n);
        pn.snapshots.push(
            hist.iter()
                .filter(|m| m.time >= late || at_time(m.time, late))
                .map(|m| snapshot(m, &cj))
                .collect(),
        );
        pn.drift.push(budget.max_relative_drift);
        measured.later_l1.push((
            d.scene.dx(),
            hist.iter()
                .filter(|m| m.time >= late || at_time(m.time, late))
                .map(|m| (m.time, m.errors.get("p").map_or(f64::NAN, |e| e.l1)))
                .collect(),
        ));
        let oscillation = m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation);
        at_late = Some(AtLate { oscillation });
        let l1 = l1_p.unwrap_or(f64::NAN);
        let values = [m.peaks.p / cj.p, m.peaks.p / 1e9, l1 / cj.p];
        late_values = Some((values, peak_state_values(m, &cj)));
    }
    let last = hist.last().map(|m| LastPeak {
        m: m.clone(),
        mean_peak_p: mean_peak(&hist, "p"),
        peak_p_over_cj: m.peaks.p / cj.p,
    });
    let run = FamilyRun {
        n,
        peaks_p: hist.iter().map(|m| m.peaks.p).collect(),
        peaks_rho: hist.iter().map(|m| m.peaks.rho).collect(),
        l1_p,
        l1_p_over_cj: l1_p.map(|l1| l1 / cj.p),
        drift: budget.max_relative_drift,
        wall_seconds: d.record.wall_seconds,
        at_late,
        last,
    };
    Some((run, hist, late_values))
}

/// Whether `t` is the time `at` (to a relative 1e-9).
fn at_time(t: f64, at: f64) -> bool {
    (t - at).abs() <= 1e-9 * at
}

/// What the four properties read from a measurement at one time.
fn snapshot(m: &DetonationMetrics, cj: &CjState) -> Snapshot {
    Snapshot {
        t: m.time,
        peak_over_cj: m.peaks.p / cj.p,
        plateau_error: m.plateau.map_or(f64::NAN, |pl| pl.p_relative_error),
        oscillation: m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation),
    }
}

/// The peak of `q` of a measurement.
pub(super) fn peak_of(m: &DetonationMetrics, q: &str) -> f64 {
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

/// The trend of the time-averaged peak errors with N (coarsest against finest).
fn trends(s: &Study, v: &str, histories: &[(usize, Vec<DetonationMetrics>)]) -> Option<Trends> {
    let (first, last) = (histories.first()?, histories.last()?);
    let peaks = peak_fields(&s.set.cj).map(|(q, _, _, exact)| {
        let (a, b) = (mean_peak(&first.1, q), mean_peak(&last.1, q));
        let (ea, eb) = ((a - exact).abs(), (b - exact).abs());
        (eb / ea, b / exact)
    });
    let drift = |n: usize| {
        s.find(v, n)
            .map(|d| EnergyBudget::new(&d.scene, &d.record.budgets).max_relative_drift)
            .unwrap_or(f64::NAN)
    };
    Some(Trends {
        peaks,
        drift_ratio: drift(last.0) / drift(first.0),
    })
}

/// The observed order of L1(p) behind the front at each snapshot time from the late one on,
/// over the runs that have it (`later`: per run, its dx and `(t, L1)`; the times of the
/// first run).
fn later_orders(later: &[(f64, Vec<(f64, f64)>)]) -> Vec<TimedOrder> {
    let Some((_, times)) = later.first() else {
        return vec![];
    };
    times
        .iter()
        .map(|&(t, _)| {
            let (hs, es): (Vec<f64>, Vec<f64>) = later
                .iter()
                .filter_map(|(dx, l1)| {
                    let e = l1.iter().find(|(u, _)| at_time(*u, t))?.1;
                    (e.is_finite() && e > 0.0).then_some((*dx, e))
                })
                .unzip();
            (t, fit_triple(&observed_order(&hs, &es)))
        })
        .collect()
}

/// The observed L1 orders of a family, by quantity.
fn family_orders(m: &Measured) -> Vec<FamilyOrder> {
    m.l1.iter()
        .map(|(q, errs)| {
            let ok: Vec<(f64, f64)> = m
                .dxs
                .iter()
                .zip(errs)
                .filter(|(_, e)| e.is_finite() && **e > 0.0)
                .map(|(h, e)| (*h, *e))
                .collect();
            let hs: Vec<f64> = ok.iter().map(|x| x.0).collect();
            let es: Vec<f64> = ok.iter().map(|x| x.1).collect();
            let work = (q == "p").then(|| {
                [&m.pairs, &m.wall].map(|work| {
                    work.iter()
                        .zip(errs)
                        .filter(|(w, e)| e.is_finite() && **e > 0.0 && **w > 0.0)
                        .map(|(w, e)| (*w, *e))
                        .collect()
                })
            });
            FamilyOrder {
                q: q.clone(),
                fit: observed_order(&hs, &es),
                hs,
                es,
                work,
            }
        })
        .collect()
}

/// The similarity check of family `f`: the same h0/dx, ramp and layout about the detonation
/// point in cells (N odd puts a particle on it; a candidate's h0/dx may grow with N), and
/// nothing of the coarse run has met an end.
fn family_similarity(
    s: &Study,
    f: &Family,
    histories: &[(usize, Vec<DetonationMetrics>)],
) -> Similarity {
    let p = s.p;
    let similar = |n: usize, t: f64| {
        let (coarse, fine) = (f.scene(p, n), f.scene(p, 2 * n));
        let cells = |s: &TntSlab| (s.h0 / s.dx(), s.burn_width / s.dx(), s.grid_offset());
        let ((h, w, o), (h2, w2, o2)) = (cells(&coarse), cells(&fine));
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
        same(h, h2) && same(w, w2) && same(o, o2) && coarse.front_far_from_ends(t)
    };
    similarity(histories, s.set.cj.p, &similar)
}
