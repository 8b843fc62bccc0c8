//! The fluctuation of the main comparison over the snapshot times: the GSPM forms' over
//! SPH's at every time, not at one snapshot.

use super::jobs::{has_run, sorted_times};
use super::params::{Params, label};
use super::particle_number::ParticleNumber;
use super::{Study, us};
use crate::evaluation::over_settings::OverSettings;
use crate::report::{Report, fixed};
use crate::verify::studies::MetricNames;

/// The times the fluctuation claims are judged over.
pub(super) fn fluctuation_times(p: &Params) -> Vec<f64> {
    if p.fluctuation_times.is_empty() {
        p.snapshots.clone()
    } else {
        sorted_times(p.fluctuation_times.clone())
    }
}

/// The GSPM forms compared with SPH over time.
const FORMS: [&str; 2] = ["gspm", "gspm-conservative"];
/// The fluctuations compared.
const FIELDS: [&str; 2] = ["p", "rho"];

/// The prefix of the metrics of `v`'s fluctuation of `q` over SPH's.
fn ratio_key(v: &str, q: &str) -> String {
    format!("{v}_over_sph.fluctuation.{q}")
}

/// The metric of the time (us) of the worst ratio under `key`.
fn worst_time_key(key: &str) -> String {
    format!("{key}.worst_time_us")
}

/// The metrics of the section: per GSPM form with a main run beside SPH's, per field, the
/// statistics over the times (when any ratio is finite).
pub(super) fn fluctuation_metrics(m: &mut MetricNames, p: &Params) {
    if !has_run(p, "sph", p.particles) {
        return;
    }
    for v in FORMS.into_iter().filter(|v| has_run(p, v, p.particles)) {
        for q in FIELDS {
            let key = ratio_key(v, q);
            m.extend_measured(OverSettings::names(&key));
            m.measured(worst_time_key(&key));
        }
    }
}

/// The fluctuation of `q` of the main run of `v` at each of `times` (NaN where not measured).
fn fluctuation_history(s: &Study, v: &str, q: &str, times: &[f64]) -> Vec<(f64, f64)> {
    let Some(d) = s.find(v, s.p.particles) else {
        return vec![];
    };
    times
        .iter()
        .map(|&t| {
            let f = d
                .snapshot(t)
                .and_then(|st| s.measure(d, st, t).fluctuation)
                .map_or(f64::NAN, |f| if q == "p" { f.p } else { f.rho });
            (t, f)
        })
        .collect()
}

/// One column of the table *fluctuation over time*: a GSPM form's fluctuation of a field over
/// SPH's at each time, with its statistic over the times.
#[derive(Debug, Clone)]
pub(super) struct Column {
    /// The GSPM form.
    pub(super) variant: &'static str,
    /// The field.
    pub(super) q: &'static str,
    /// `(t, ratio)` at each time (NaN where either was not measured).
    ratio: Vec<(f64, f64)>,
    /// Median, worst and the fraction of times below 1 (when any ratio is finite).
    pub(super) stat: Option<OverSettings>,
}

/// The GSPM forms' fluctuation over SPH's at every fluctuation time.
#[derive(Debug, Clone)]
pub(super) struct FluctuationOverTime {
    /// The times.
    pub(super) times: Vec<f64>,
    /// Per GSPM form with a main run beside SPH's, per field.
    pub(super) columns: Vec<Column>,
}

impl FluctuationOverTime {
    /// The statistic of `v`'s fluctuation of `q` over SPH's, if measured.
    pub(super) fn stat(&self, v: &str, q: &str) -> Option<&OverSettings> {
        self.columns
            .iter()
            .find(|c| c.variant == v && c.q == q)
            .and_then(|c| c.stat.as_ref())
    }
}

/// The GSPM forms' fluctuation over SPH's at every fluctuation time: median, worst and the
/// fraction of times it is below 1; `None` without a GSPM form beside SPH.
pub(super) fn evaluate(s: &Study) -> Option<FluctuationOverTime> {
    let times = fluctuation_times(s.p);
    let pairs: Vec<&'static str> = FORMS
        .into_iter()
        .filter(|v| s.find(v, s.p.particles).is_some() && s.find("sph", s.p.particles).is_some())
        .collect();
    if pairs.is_empty() {
        return None;
    }
    let mut columns = Vec::new();
    for v in pairs {
        for q in FIELDS {
            let sph = fluctuation_history(s, "sph", q, &times);
            let ratio: Vec<(f64, f64)> = fluctuation_history(s, v, q, &times)
                .iter()
                .zip(&sph)
                .map(|((t, a), (_, b))| (*t, a / b))
                .collect();
            let stat = OverSettings::new(&ratio, |x| x < 1.0);
            columns.push(Column {
                variant: v,
                q,
                ratio,
                stat,
            });
        }
    }
    Some(FluctuationOverTime { times, columns })
}

/// The section *fluctuation over time*: its metrics (`A_over_sph.fluctuation.q.median`, ...)
/// and table.
pub(super) fn fluctuation_section(p: &Params, f: &FluctuationOverTime, r: &mut Report) {
    for c in &f.columns {
        if let Some(stat) = &c.stat {
            let key = ratio_key(c.variant, c.q);
            stat.record(r, &key);
            r.metric(worst_time_key(&key), stat.worst.1 * 1e6);
        }
    }
    let times = &f.times;
    r.push(&format!(
        "## Fluctuation over time\n\nThe fluctuation behind the front (as in the main table) of each GSPM \
         form over SPH's, N = {}, at {} times from {} to {} us: a claim that one scheme is smoother is judged \
         over these times (median, worst, fraction of times smaller than SPH's), not at one snapshot.\n\n",
        p.particles,
        times.len(),
        us(times[0]),
        us(*times.last().expect("not empty"))
    ));
    let mut header = vec!["t (us)".to_string()];
    header.extend(
        f.columns
            .iter()
            .map(|c| format!("{} / SPH, {}", label(c.variant), c.q)),
    );
    let rows: Vec<Vec<String>> = times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let mut row = vec![us(t)];
            row.extend(f.columns.iter().map(|c| fixed(c.ratio[i].1, 3)));
            row
        })
        .collect();
    r.table(&header, &rows);
    r.push("\n");
}

/// A GSPM form's fluctuation of p over SPH's at one N of the particle-number study, over the
/// peak times from the first fluctuation time on.
#[derive(Debug, Clone)]
pub(super) struct AtN {
    /// The GSPM form.
    pub(super) variant: &'static str,
    /// The particle count.
    pub(super) n: usize,
    /// The ratio's statistic over those peak times (fraction of times below 1).
    pub(super) stat: OverSettings,
}

/// The GSPM forms' fluctuation of p over SPH's at every N at which both families ran, over
/// their common peak times from `from` (s) on: the sweep over N that the main comparison's
/// one N leaves out.
pub(super) fn over_n(pn: &ParticleNumber, from: f64) -> Vec<AtN> {
    let Some(sph) = pn.family("sph") else {
        return vec![];
    };
    let history = |f: &super::family::FamilyResult, n: usize| {
        f.histories
            .iter()
            .find(|(m, _)| *m == n)
            .map(|(_, h)| h.clone())
    };
    let mut out = Vec::new();
    for v in FORMS {
        let Some(form) = pn.family(v) else { continue };
        for &n in &form.ns {
            let (Some(a), Some(b)) = (history(form, n), history(sph, n)) else {
                continue;
            };
            let ratio: Vec<(f64, f64)> = a
                .iter()
                .filter(|m| m.time >= from * (1.0 - 1e-9))
                .filter_map(|m| {
                    let other = b
                        .iter()
                        .find(|o| (o.time - m.time).abs() <= 1e-9 * m.time)?;
                    Some((m.time, m.fluctuation?.p / other.fluctuation?.p))
                })
                .collect();
            if let Some(stat) = OverSettings::new(&ratio, |x| x < 1.0) {
                out.push(AtN {
                    variant: v,
                    n,
                    stat,
                });
            }
        }
    }
    out
}
