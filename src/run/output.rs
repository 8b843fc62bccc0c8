//! What a finished run hands back: its files (CSV snapshots, `summary.json`) in memory, for
//! the caller to write atomically, and the summary blocks every particle scene shares.

use super::number::csv as csv_number;
use super::request::{RunRequest, Snapshot};
use super::summary::{ConservationSummary, EnergySummary, RunSummary};
use crate::integrator::Budget;
use crate::integrator::run::RunRecord;
use crate::measure::norms::ErrorNorms;
use crate::methods::Method;
use crate::particles::Particles;
use std::collections::BTreeMap;

/// The files and summary of a finished case.
#[derive(Debug, Clone)]
pub struct CaseOutput {
    /// `(file name, contents)` in writing order, `summary.json` last.
    pub files: Vec<(String, String)>,
    /// The summary.
    pub summary: RunSummary,
}

impl CaseOutput {
    /// True if the simulation broke down.
    pub fn failed(&self) -> bool {
        self.summary.outcome.failed()
    }
}

/// The output of a case: its files, with `summary.json` (from `summary`) last.
pub fn finish(mut files: Vec<(String, String)>, summary: RunSummary) -> CaseOutput {
    files.push(("summary.json".into(), summary.to_json()));
    CaseOutput { files, summary }
}

/// Energy and conservation summaries from a run's budgets.
pub fn budget_summaries(
    budgets: &[Budget],
    final_state: Option<&Particles>,
) -> (Option<EnergySummary>, Option<ConservationSummary>) {
    let (Some(first), Some(last)) = (budgets.first(), budgets.last()) else {
        return (None, None);
    };
    let e0 = first.total_energy();
    let drift = budgets
        .iter()
        .map(|b| ((b.total_energy() - e0) / e0).abs())
        .fold(0.0, f64::max);
    let p_drift = budgets
        .iter()
        .map(|b| (b.momentum - first.momentum).abs())
        .fold(0.0, f64::max);
    let scale: f64 = final_state
        .map(|s| s.m.iter().zip(&s.v).map(|(m, v)| m * v.abs()).sum())
        .unwrap_or(f64::NAN);
    (
        Some(EnergySummary {
            initial: e0,
            final_: last.total_energy(),
            max_relative_drift: drift,
        }),
        Some(ConservationSummary {
            mass_relative_drift: ((last.mass - first.mass) / first.mass).abs(),
            momentum_max_abs_drift: p_drift,
            momentum_relative_drift: p_drift / scale,
            momentum_final: last.momentum,
        }),
    )
}

/// The longest row [`particles_csv`] writes: seven cells of at most
/// [`CSV_PLAIN_MAX`](super::number::CSV_PLAIN_MAX) characters, each followed by a comma or the
/// newline.
pub const CSV_ROW_MAX: usize = 7 * (super::number::CSV_PLAIN_MAX + 1);

/// `x,m,rho,v,p,e,h` rows, one per particle, in shortest round-trip form. The text is
/// reserved at its longest ([`CSV_ROW_MAX`] a row), so it is never copied while it grows, and
/// shrunk to its length at the end: it holds at most `CSV_ROW_MAX` bytes a row.
pub fn particles_csv(s: &Particles) -> String {
    let mut csv = String::with_capacity(CSV_ROW_MAX * s.len() + 20);
    csv.push_str("x,m,rho,v,p,e,h\n");
    for i in 0..s.len() {
        let row = [s.x[i], s.m[i], s.rho[i], s.v[i], s.p[i], s.e[i], s.h[i]].map(csv_number);
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    csv.shrink_to_fit();
    csv
}

/// `t_<T>.csv` of every requested snapshot the run reached, `T` as the user wrote it.
pub fn snapshot_files(record: &RunRecord, snapshots: &[Snapshot]) -> Vec<(String, String)> {
    snapshots
        .iter()
        .filter_map(|Snapshot { text, t }| {
            let (_, state) = record.snapshot_for(*t)?;
            Some((format!("t_{text}.csv"), particles_csv(state)))
        })
        .collect()
}

/// `summary.json`'s list of the snapshots written: file, requested time and the time of the
/// step boundary it was taken at (snapshots never shorten a step).
pub fn snapshot_times(record: &RunRecord, snapshots: &[Snapshot]) -> serde_json::Value {
    snapshots
        .iter()
        .filter_map(|Snapshot { text, t }| {
            let (time, _) = record.snapshot_for(*t)?;
            Some(serde_json::json!({"file": format!("t_{text}.csv"), "requested": t, "time": time}))
        })
        .collect()
}

/// The details every particle scene's summary adds from its request: the snapshots' actual
/// times ([`snapshot_times`]), the memory estimate the run was admitted with, the local
/// particle swaps the run went on through (`crossings`, see [`crate::integrator::crossings`]),
/// and the
/// [`pinned_note`] when `h` or `dt` is pinned.
pub fn request_details(
    details: &mut serde_json::Value,
    record: &RunRecord,
    req: &RunRequest,
    memory_estimate_bytes: f64,
) {
    if !req.snapshots.is_empty() {
        details["snapshot_times"] = snapshot_times(record, &req.snapshots);
    }
    details["memory_estimate_bytes"] = serde_json::json!(memory_estimate_bytes);
    details["crossings"] = serde_json::json!(record.crossings);
    if let Some(note) = pinned_note(req) {
        details["refinement"] = serde_json::json!(note);
    }
}

/// What a particle scene's run is, as `summary.json` says it.
#[derive(Debug, Clone, Copy)]
pub struct RunIdentity<'a> {
    /// The scene's name.
    pub scene: &'a str,
    /// The method.
    pub method: &'a Method,
    /// Number of particles.
    pub particles: usize,
    /// End time.
    pub t_end: f64,
}

/// What `summary.json` says of a request that pins `h` or `dt` (from a scene file or a flag):
/// such a run keeps them at every particle count, so a change of `--particles` beside them is
/// not a refinement of the scene (whose `h` and `dt` scale with `1/N`). `None` when neither is
/// pinned.
pub fn pinned_note(req: &RunRequest) -> Option<String> {
    let pinned: Vec<String> = [("h", req.h), ("dt", req.dt)]
        .into_iter()
        .filter_map(|(name, v)| v.map(|v| format!("{name} = {v}")))
        .collect();
    (!pinned.is_empty()).then(|| {
        format!(
            "not a refinement: {} pinned by the request, the same at every particle count \
             (the scene scales h and dt with 1/N)",
            pinned.join(" and ")
        )
    })
}

/// The keys of `expected` (`(key, region)`) that `errors` lacks, each with why: the region it
/// was to be measured over held no particle.
pub fn unmeasured<'a>(
    errors: &BTreeMap<String, ErrorNorms>,
    expected: impl IntoIterator<Item = (String, &'a str)>,
) -> BTreeMap<String, String> {
    expected
        .into_iter()
        .filter(|(key, _)| !errors.contains_key(key))
        .map(|(key, region)| (key, format!("no particle lies {region}")))
        .collect()
}

/// The summary of a particle scene's run: its identity, the record's counts, budgets and
/// outcome, and the scene's errors and details.
pub fn particle_summary(
    id: RunIdentity<'_>,
    record: &RunRecord,
    errors: BTreeMap<String, ErrorNorms>,
    details: serde_json::Value,
) -> RunSummary {
    let (energy, conservation) = budget_summaries(&record.budgets, record.final_state.as_ref());
    RunSummary {
        scene: id.scene.into(),
        scheme: id.method.to_string(),
        particles: id.particles,
        steps: record.steps,
        t_end: id.t_end,
        wall_seconds: record.wall_seconds,
        pair_interactions: record.pair_interactions,
        errors,
        unmeasured: BTreeMap::new(),
        energy,
        conservation,
        outcome: record.outcome(id.t_end),
        details,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_longest_row_fits_the_reserved_row() {
        // the longest plain cell (26 characters) and the longest exponent forms
        let widest = [-1.234_567_890_123_456_7e-7, -f64::MIN_POSITIVE, -f64::MAX];
        let mut s = Particles::zeros(widest.len());
        for (i, &v) in widest.iter().enumerate() {
            for field in s.fields_mut() {
                field[i] = v;
            }
        }
        let csv = particles_csv(&s);
        let longest = csv.lines().skip(1).map(|l| l.len() + 1).max().unwrap();
        assert!(longest <= CSV_ROW_MAX, "{longest} > {CSV_ROW_MAX}");
        // the bound is tight: the 26-character cell fills its row
        assert_eq!(longest, CSV_ROW_MAX);
    }
}
