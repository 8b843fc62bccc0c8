//! One call for what `gspm assess` is asked: one state (ranked where asked, [`assess_ranked`])
//! or a series of states (one per `--input`, [`assess_series`]), their files in memory and
//! their summaries, every figure checked finite. The command line writes the files; the Python
//! package's `gspm.assess` hands back `summary.json`'s content: the same call, so the same
//! bits.

use super::series::assess_series;
use super::{AssessError, AssessRequest, RankAsked, assess_ranked, series_report};
use crate::pipeline::Store;
use crate::run::summary::RunSummary;

/// The files (`summary.json` first) and the states' summaries (coarse to fine) of an
/// assessment.
#[derive(Debug, Clone)]
pub struct AssessedStates {
    /// `(file name, contents)`: `summary.json`, `report.md`, the charts.
    pub files: Vec<(String, String)>,
    /// Each state's summary.
    pub states: Vec<RunSummary>,
}

impl AssessedStates {
    /// The text of `summary.json`.
    pub fn summary_json(&self) -> &str {
        &self.files[0].1
    }
}

/// Read, check and measure the states `reqs` name: one state, ranked as `asked`, or a series
/// with its orders (and its states ranked when asked); the ranking's built-in runs read from
/// and saved to `store` when given ([`super::builtin_row`]). A non-finite error norm or energy is refused (the row checks,
/// [`super::validate::check_measurable`], refuse every case known; this guards the rest).
pub fn assess_states(
    reqs: &[AssessRequest],
    asked: RankAsked,
    store: Option<&Store>,
) -> Result<AssessedStates, AssessError> {
    let assessed = if let [req] = reqs {
        let a = assess_ranked(req, asked, store)?;
        AssessedStates {
            files: a.files,
            states: vec![a.summary],
        }
    } else {
        let series = assess_series(reqs, asked, store)?;
        let mut files = vec![(
            "summary.json".to_string(),
            serde_json::to_string_pretty(&series.summary()).expect("the summary is JSON") + "\n",
        )];
        files.extend(series_report::report(&series));
        AssessedStates {
            files,
            states: series.states.into_iter().map(|a| a.summary).collect(),
        }
    };
    debug_assert_eq!(assessed.files[0].0, "summary.json");
    match assessed.states.iter().find_map(non_finite_measure) {
        Some(what) => Err(AssessError::NotFinite(what)),
        None => Ok(assessed),
    }
}

/// The first error norm or energy figure of `s` that is not finite, named.
fn non_finite_measure(s: &RunSummary) -> Option<String> {
    let norms = s.errors.iter().flat_map(|(key, n)| {
        [
            (format!("L1({key})"), n.l1),
            (format!("Linf({key})"), n.linf),
        ]
    });
    let energy = s.energy.iter().flat_map(|e| {
        [
            ("the initial energy".to_string(), e.initial),
            ("the energy".to_string(), e.final_),
        ]
    });
    norms
        .chain(energy)
        .find(|(_, v)| !v.is_finite())
        .map(|(what, v)| format!("{what} = {v}"))
}
