//! The fluctuation of the main comparison over the snapshot times: the GSPM forms' over
//! SPH's at every time, not at one snapshot.

use super::jobs::{has_run, sorted_times};
use super::params::{Params, label};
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

/// The GSPM forms' fluctuation over SPH's at every fluctuation time: median, worst and the
/// fraction of times it is below 1 (`A_over_sph.fluctuation.q.median`, ...), and a table.
pub(super) fn fluctuation_section(s: &Study, r: &mut Report) {
    let times = fluctuation_times(s.p);
    let pairs: Vec<&str> = FORMS
        .into_iter()
        .filter(|v| s.find(v, s.p.particles).is_some() && s.find("sph", s.p.particles).is_some())
        .collect();
    if pairs.is_empty() {
        return;
    }
    let mut columns = Vec::new();
    for v in &pairs {
        for q in FIELDS {
            let sph = fluctuation_history(s, "sph", q, &times);
            let ratio: Vec<(f64, f64)> = fluctuation_history(s, v, q, &times)
                .iter()
                .zip(&sph)
                .map(|((t, a), (_, b))| (*t, a / b))
                .collect();
            if let Some(stat) = OverSettings::new(&ratio, |x| x < 1.0) {
                let key = ratio_key(v, q);
                stat.record(r, &key);
                r.metric(worst_time_key(&key), stat.worst.1 * 1e6);
            }
            columns.push((format!("{} / SPH, {q}", label(v)), ratio));
        }
    }
    r.push(&format!(
        "## Fluctuation over time\n\nThe fluctuation behind the front (as in the main table) of each GSPM \
         form over SPH's, N = {}, at {} times from {} to {} us: a claim that one scheme is smoother is judged \
         over these times (median, worst, fraction of times smaller than SPH's), not at one snapshot.\n\n",
        s.p.particles,
        times.len(),
        us(times[0]),
        us(*times.last().expect("not empty"))
    ));
    let mut header = vec!["t (us)".to_string()];
    header.extend(columns.iter().map(|c| c.0.clone()));
    let rows: Vec<Vec<String>> = times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let mut row = vec![us(t)];
            row.extend(columns.iter().map(|c| fixed(c.1[i].1, 3)));
            row
        })
        .collect();
    r.table_owned(&header, &rows);
    r.push("\n");
}
