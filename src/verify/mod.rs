//! `gspm verify`: run the catalog, check its gates and claims, write the reports.
//!
//! Studies run in parallel (rayon); each is deterministic on its own, so the results do not
//! depend on the thread count. Every file is written atomically. A failed gate still writes
//! its report; the caller turns [`VerifyOutcome::all_passed`] into the exit code.

pub mod catalog;
pub mod studies;
mod write;

pub use write::{run, run_with_flags};

use catalog::{CatalogError, Check, StudyFile, Verdict};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;
use studies::{Loaded, StudyError, StudyResult};

/// The exit code of `gspm verify` when a gate fails (the command line's code for a failed
/// gate or simulation).
pub const EXIT_GATE_FAILED: i32 = 1;

/// One evaluated gate or claim.
#[derive(Debug, Clone, Serialize)]
pub struct CheckResult {
    /// Study name.
    pub study: String,
    /// Metric name.
    pub metric: String,
    /// Measured value (`null` when NaN).
    pub value: Option<f64>,
    /// The bound that applies.
    pub limit: f64,
    /// The limit as text (`<= 0.05`).
    pub limit_text: String,
    /// Whether it holds (its verdict is [`Verdict::Pass`]).
    pub passed: bool,
    /// Pass, fail, or not established (an interval that straddles a limit).
    pub verdict: Verdict,
    /// Why the limit is what it is.
    pub reason: String,
}

/// What `verify` found.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyOutcome {
    /// Gates (failing one fails `verify`).
    pub gates: Vec<CheckResult>,
    /// Claims of the paper (reported, not fatal).
    pub claims: Vec<CheckResult>,
    /// Whether every gate passed.
    pub all_passed: bool,
    /// Quick mode.
    pub quick: bool,
    /// Wall time of each study.
    pub study_seconds: Vec<(String, f64)>,
    /// Metrics of every study (for golden snapshots and tests).
    #[serde(skip)]
    pub results: Vec<(String, StudyResult)>,
}

/// A catalog or study problem: bad input (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// The catalog could not be read or is malformed.
    #[error(transparent)]
    Catalog(#[from] CatalogError),
    /// A study could not run with its parameters.
    #[error("{file}: {message}")]
    Study {
        /// The study file.
        file: String,
        /// What went wrong.
        message: String,
    },
}

fn check_results(
    study: &StudyFile,
    result: &StudyResult,
    checks: &[Check],
    quick: bool,
) -> Result<Vec<CheckResult>, VerifyError> {
    let mut out = Vec::new();
    for c in checks.iter().filter(|c| c.quick || !quick) {
        let Some(&value) = result.metrics.get(&c.metric) else {
            return Err(VerifyError::Study {
                file: study.file.display().to_string(),
                message: format!(
                    "a check names metric '{}', which study '{}' does not produce",
                    c.metric, study.study.name
                ),
            });
        };
        let interval = |end: &str| result.metrics.get(&format!("{}.{end}", c.metric)).copied();
        let ci = interval("ci_low").zip(interval("ci_high"));
        let verdict = c.verdict(value, ci);
        let reason = c
            .reason_text(&result.metrics)
            .map_err(|message| VerifyError::Study {
                file: study.file.display().to_string(),
                message,
            })?;
        out.push(CheckResult {
            study: study.study.name.clone(),
            metric: c.metric.clone(),
            value: (!value.is_nan()).then_some(value),
            limit: c.limit_value(),
            limit_text: c.limit_text(),
            passed: verdict == Verdict::Pass,
            verdict,
            reason,
        });
    }
    Ok(out)
}

/// One study of the catalog: its file and its typed, validated parameters.
pub struct CatalogStudy {
    /// The file as read.
    pub file: StudyFile,
    /// Its parameters, full and quick.
    pub params: Loaded,
}

/// The catalog, read and checked once: every study file with its typed parameters.
pub struct Catalog {
    /// The studies, in file-name order.
    pub studies: Vec<CatalogStudy>,
}

/// Load and check the catalog in `dir`: every file's keys (with lines), its kind and its
/// parameters (full and quick) typed and validated.
pub fn load_catalog(dir: &Path) -> Result<Catalog, VerifyError> {
    let studies = catalog::load(dir)?
        .into_iter()
        .map(CatalogStudy::load)
        .collect::<Result<_, _>>()?;
    Ok(Catalog { studies })
}

impl CatalogStudy {
    /// Type and validate the parameters of a study file (its kind, keys with lines, values).
    pub fn load(file: StudyFile) -> Result<Self, VerifyError> {
        let params = studies::lookup(&file.study.kind)
            .and_then(|kind| {
                kind.load(
                    &file.text,
                    file.effective_parameters(false),
                    file.effective_parameters(true),
                )
            })
            .map_err(|message| VerifyError::Study {
                file: file.file.display().to_string(),
                message,
            })?;
        let checks = || file.gates.iter().chain(&file.claims);
        let nothing = if checks().next().is_none() {
            Some("neither a [[gate]] nor a [[claim]]")
        } else if !checks().any(|c| c.quick) {
            Some("no gate or claim that applies in quick mode (every one has quick = false)")
        } else {
            None
        };
        if let Some(what) = nothing {
            return Err(VerifyError::Study {
                file: file.file.display().to_string(),
                message: format!(
                    "study '{}' has {what}: it would check nothing",
                    file.study.name
                ),
            });
        }
        Ok(Self { file, params })
    }
}

/// Run the catalog in `catalog_dir` and return the outcome, without writing anything.
pub fn evaluate_catalog(catalog_dir: &Path, quick: bool) -> Result<VerifyOutcome, VerifyError> {
    evaluate(&load_catalog(catalog_dir)?, quick)
}

/// Run a loaded catalog and return the outcome, without writing anything.
pub fn evaluate(catalog: &Catalog, quick: bool) -> Result<VerifyOutcome, VerifyError> {
    let ran: Vec<(Result<StudyResult, StudyError>, f64)> = catalog
        .studies
        .par_iter()
        .map(|s| {
            let start = Instant::now();
            eprintln!("verify: running {}", s.file.study.name);
            let r = s.params.get(quick).run(&s.file.study.name);
            (r, start.elapsed().as_secs_f64())
        })
        .collect();
    let mut outcome = VerifyOutcome {
        gates: vec![],
        claims: vec![],
        all_passed: true,
        quick,
        study_seconds: vec![],
        results: vec![],
    };
    for (s, (result, seconds)) in catalog.studies.iter().zip(ran) {
        let study = &s.file;
        let result = result.map_err(|e| VerifyError::Study {
            file: study.file.display().to_string(),
            message: e.to_string(),
        })?;
        let gates = check_results(study, &result, &study.gates, quick)?;
        let claims = check_results(study, &result, &study.claims, quick)?;
        outcome.gates.extend(gates);
        outcome.claims.extend(claims);
        outcome
            .study_seconds
            .push((study.study.name.clone(), seconds));
        outcome.results.push((study.study.name.clone(), result));
    }
    outcome.all_passed = outcome.gates.iter().all(|g| g.passed);
    Ok(outcome)
}

/// A catalog that cannot be used: bad input.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadCatalog(pub String);
