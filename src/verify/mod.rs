//! `gspm verify`: run the catalog, check its gates and claims, write the reports.
//!
//! Studies run in parallel (rayon); each is deterministic on its own, so the results do not
//! depend on the thread count. Every file is written atomically. A failed gate still writes
//! its report; the caller turns [`VerifyOutcome::all_passed`] into the exit code.

pub mod catalog;
mod failures;
mod index_summary;
mod list;
mod sources;
pub mod studies;
mod write;

pub use list::{ListedMetric, ListedStudy, list, list_text};
pub use sources::{RunSource, ShardReport, catalog_hash, shard};
pub use write::{run, run_from, run_with_flags};

use crate::pipeline::{Plan, PlannedRun, Runs, StudyRuns};
use catalog::{CatalogError, Check, StudyFile, Verdict};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;
use studies::{Loaded, MetricNames, StudyError, StudyResult};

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
    /// Seconds of each study: its evaluation plus the wall time of the runs it declared.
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
    /// A results store cannot be used (or a merge lacks a run).
    #[error(transparent)]
    Store(#[from] crate::pipeline::StoreError),
    /// A `--study` selection names no study of the catalog.
    #[error("{0}")]
    Selection(String),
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
        let interval = |key: String| result.metrics.get(&key).copied();
        let ci = interval(crate::report::ci_low_key(&c.metric))
            .zip(interval(crate::report::ci_high_key(&c.metric)));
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

impl Catalog {
    /// Only the studies named in `names` (all of them when `names` is empty), in catalog
    /// order; a name the catalog does not hold is an error naming it and the known names.
    pub fn select(self, names: &[String]) -> Result<Self, VerifyError> {
        if names.is_empty() {
            return Ok(self);
        }
        let known: Vec<&str> = self
            .studies
            .iter()
            .map(|s| s.file.study.name.as_str())
            .collect();
        if let Some(unknown) = names.iter().find(|n| !known.contains(&n.as_str())) {
            return Err(VerifyError::Selection(format!(
                "--study {unknown}: no study of that name in the catalog (known: {})",
                known.join(", ")
            )));
        }
        let studies = self
            .studies
            .into_iter()
            .filter(|s| names.contains(&s.file.study.name))
            .collect();
        Ok(Self { studies })
    }
}

impl CatalogStudy {
    /// Plan, run and evaluate this study on its own (as a full run evaluates it).
    pub fn run_alone(&self, quick: bool) -> Result<StudyResult, StudyError> {
        let params = self.params.get(quick);
        let declared = params.plan(&self.file.study.name)?;
        let mut plan = Plan::new();
        plan.add(&self.file.study.name, &declared);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&declared);
        let result = params.run(&self.file.study.name, &view)?;
        let result = every_run_read(&view, result)?;
        let result = with_failures(&view, result);
        as_declared(params, &self.file.study.name, result)
    }

    /// Type and validate the parameters of a study file (its kind, keys with lines, values).
    pub fn load(file: StudyFile) -> Result<Self, VerifyError> {
        let params = studies::lookup(&file.study.kind)
            .and_then(|kind| {
                // an extending file's own parameters are partial: the keys are checked, with
                // their lines, in the base's text, and the merged table is typed as a whole
                let keys_text = file.base.as_ref().map_or(&file.text, |base| &base.text);
                kind.load(
                    keys_text,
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
        for quick in [false, true] {
            let declared = params.get(quick).metrics(&file.study.name);
            check_declared(&file, &declared, quick).map_err(|message| VerifyError::Study {
                file: file.file.display().to_string(),
                message,
            })?;
        }
        Ok(Self { file, params })
    }
}

/// The metrics a reason quotes as `{name}`, in order; an unclosed `{` is an error.
fn quoted(check: &Check) -> Result<Vec<&str>, String> {
    let mut out = Vec::new();
    let mut rest = check.reason.as_str();
    while let Some(start) = rest.find('{') {
        let tail = &rest[start + 1..];
        let end = tail
            .find('}')
            .ok_or_else(|| format!("reason of '{}' has an unclosed '{{'", check.metric))?;
        out.push(&tail[..end]);
        rest = &tail[end + 1..];
    }
    Ok(out)
}

/// Every metric that a gate or claim of `file` that applies in this mode names or quotes is
/// one its study declares with these parameters: else an error naming the check, the
/// metric and the closest declared names. Checked when the catalog loads, before any run.
fn check_declared(file: &StudyFile, declared: &MetricNames, quick: bool) -> Result<(), String> {
    let mode = if quick {
        "with its [quick] parameters"
    } else {
        "with its [parameters]"
    };
    let kinds = [("[[gate]]", &file.gates), ("[[claim]]", &file.claims)];
    for (kind, checks) in kinds {
        for (i, c) in checks.iter().enumerate() {
            if quick && !c.quick {
                continue;
            }
            let which = format!("{kind} #{}", i + 1);
            let undeclared = |what: String, name: &str| {
                let closest = declared.closest(name);
                let hint = if closest.is_empty() {
                    format!(
                        "it declares {} metrics (gspm verify --list names them)",
                        declared.len()
                    )
                } else {
                    let names: Vec<String> = closest.iter().map(|n| format!("'{n}'")).collect();
                    format!("the closest it declares: {}", names.join(", "))
                };
                format!(
                    "{what} metric '{name}', which study '{}' does not declare {mode}; {hint}",
                    file.study.name
                )
            };
            if !declared.contains(&c.metric) {
                return Err(undeclared(format!("{which} names"), &c.metric));
            }
            for name in quoted(c)? {
                if !declared.contains(name) {
                    return Err(undeclared(
                        format!("the reason of {which} on '{}' quotes", c.metric),
                        name,
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The metrics a study wrote must be the ones it declares ([`MetricNames::check`]): a study
/// that writes a metric it does not declare, or does not write one it declares always, is a
/// defect of the study.
fn as_declared(
    params: &dyn studies::Runnable,
    name: &str,
    result: StudyResult,
) -> Result<StudyResult, StudyError> {
    params
        .metrics(name)
        .check(&result.metrics)
        .map_err(StudyError::Metrics)?;
    Ok(result)
}

/// Run the catalog in `catalog_dir` and return the outcome, without writing anything.
pub fn evaluate_catalog(catalog_dir: &Path, quick: bool) -> Result<VerifyOutcome, VerifyError> {
    evaluate(&load_catalog(catalog_dir)?, quick)
}

/// The plan of a loaded catalog: every run its studies declare, equal runs merged, with the
/// runs each study declared (in catalog order).
pub fn plan(catalog: &Catalog, quick: bool) -> Result<(Plan, Vec<Vec<PlannedRun>>), VerifyError> {
    let declared: Vec<Vec<PlannedRun>> = catalog
        .studies
        .iter()
        .map(|s| {
            s.params
                .get(quick)
                .plan(&s.file.study.name)
                .map_err(|e| VerifyError::Study {
                    file: s.file.file.display().to_string(),
                    message: e.to_string(),
                })
        })
        .collect::<Result<_, _>>()?;
    let mut plan = Plan::new();
    for (s, runs) in catalog.studies.iter().zip(&declared) {
        plan.add(&s.file.study.name, runs);
    }
    Ok((plan, declared))
}

/// Run a loaded catalog and return the outcome, without writing anything: its plan's unique
/// runs once, then every study from its runs' records.
pub fn evaluate(catalog: &Catalog, quick: bool) -> Result<VerifyOutcome, VerifyError> {
    evaluate_from(catalog, quick, &RunSource::Memory)
}

/// [`evaluate`] with the runs taken from `source`: run here, kept in a store, or merged
/// from the stores of shards. The outcome is the same whichever the source.
pub fn evaluate_from(
    catalog: &Catalog,
    quick: bool,
    source: &RunSource,
) -> Result<VerifyOutcome, VerifyError> {
    let (plan, declared) = plan(catalog, quick)?;
    eprintln!(
        "verify: {} runs declared, {} unique",
        plan.declared(),
        plan.entries().len()
    );
    let started = Instant::now();
    let runs = source.runs(&plan, catalog)?;
    let run_seconds = started.elapsed().as_secs_f64();
    eprintln!("verify: the runs took {run_seconds:.1} s; evaluating the studies");
    let ran: Vec<(Result<StudyResult, StudyError>, f64)> = catalog
        .studies
        .par_iter()
        .zip(&declared)
        .map(|(s, declared)| {
            let start = Instant::now();
            let view = runs.for_study(declared);
            let params = s.params.get(quick);
            let r = params
                .run(&s.file.study.name, &view)
                .and_then(|result| every_run_read(&view, result))
                .map(|result| with_failures(&view, result))
                .and_then(|result| as_declared(params, &s.file.study.name, result));
            (r, start.elapsed().as_secs_f64() + view.run_seconds())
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
    eprintln!(
        "verify: the studies took {:.1} s",
        started.elapsed().as_secs_f64() - run_seconds
    );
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

/// `result` with the section listing the study's runs that broke down at the end of its
/// report ([`failures::section`]).
fn with_failures(view: &StudyRuns, mut result: StudyResult) -> StudyResult {
    result.markdown.push_str(&failures::section(view));
    result
}

/// A study that declared a run it never read would make every plan run more than it needs.
fn every_run_read(view: &StudyRuns, result: StudyResult) -> Result<StudyResult, StudyError> {
    match view.unread() {
        0 => Ok(result),
        n => Err(crate::pipeline::UndeclaredRun::Unread(n).into()),
    }
}

/// A catalog that cannot be used: bad input.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadCatalog(pub String);

#[cfg(test)]
mod tests {
    use super::*;
    use studies::Runnable as _;

    /// A study that declares the metrics `.0` and writes `.1`.
    struct Toy(&'static [&'static str], &'static [&'static str]);

    impl studies::Runnable for Toy {
        fn plan(&self, _: &str) -> Result<Vec<PlannedRun>, StudyError> {
            Ok(vec![])
        }

        fn metrics(&self, _: &str) -> MetricNames {
            let mut m = MetricNames::new();
            m.extend(self.0.iter().map(|n| n.to_string()));
            m
        }

        fn run(&self, _: &str, _: &StudyRuns) -> Result<StudyResult, StudyError> {
            let mut r = crate::report::Report::new();
            for n in self.1 {
                r.metric(*n, 1.0);
            }
            Ok(r.finish())
        }
    }

    fn evaluated(toy: &Toy) -> Result<StudyResult, StudyError> {
        let runs = Runs::execute(&Plan::new());
        let result = toy.run("toy", &runs.for_study(&[]))?;
        as_declared(toy, "toy", result)
    }

    #[test]
    fn a_study_must_write_exactly_what_it_declares() {
        assert!(evaluated(&Toy(&["a", "b"], &["a", "b"])).is_ok());
        let e = evaluated(&Toy(&["a"], &["a", "b"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a defect of the study"), "{e}");
        assert!(e.contains("1 metrics it does not declare: 'b'"), "{e}");
        let e = evaluated(&Toy(&["a", "b"], &["a"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 metrics it did not write: 'b'"), "{e}");
    }
}
