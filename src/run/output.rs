//! What a finished run hands back: its files (CSV snapshots, `summary.json`) in memory, for
//! the caller to write atomically, and the summary blocks every particle scene shares.

use super::summary::{ConservationSummary, EnergySummary, RunSummary};
use crate::integrator::Budget;
use crate::particles::Particles;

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
        }),
    )
}

/// `x,m,rho,v,p,e,h` rows, one per particle, in shortest round-trip form.
pub fn particles_csv(s: &Particles) -> String {
    let mut csv = String::with_capacity(64 * s.len() + 20);
    csv.push_str("x,m,rho,v,p,e,h\n");
    for i in 0..s.len() {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            s.x[i], s.m[i], s.rho[i], s.v[i], s.p[i], s.e[i], s.h[i]
        ));
    }
    csv
}
