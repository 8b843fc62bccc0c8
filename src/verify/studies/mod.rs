//! The studies of the catalog. Each is a type implementing [`Study`] in a file of its own (the
//! large ones a folder with a file per report section); each registers itself ([`kinds`]), and a catalog
//! file names one by its [`Study::KIND`].
//!
//! A study's parameters deserialize into typed values (method names into
//! [`crate::methods::Method`], scene names into [`crate::run::SceneName`]); what the
//! types cannot say ([`Study::validate`]) is checked once, when the catalog loads, for both the
//! full and the quick parameters. Adding a study: see the README's "Adding a study".

pub mod coverage;
pub mod discontinuous_function;
mod error;
pub mod exact_riemann;
pub mod manufactured;
pub mod names;
pub mod operators;
pub mod peers;
pub mod prose;
pub mod riemann_case;
pub mod shock_tube;
pub mod stability;
pub mod step_divisors;
pub mod tnt_properties;
pub mod tnt_slab;
pub mod toro_refinement;
pub mod variants_at_defaults;
pub mod work_precision;

use crate::pipeline::PlannedRun;
pub use crate::pipeline::StudyRuns;
pub use crate::report::StudyResult;
pub use crate::report::finding::{Finding, MethodChoice};
pub use error::StudyError;
pub use names::{MetricNames, Presence};
use serde::Deserialize;
use serde::de::DeserializeOwned;

/// A study of the catalog: typed parameters in, metrics, a report and charts out.
pub trait Study: 'static {
    /// The `kind` a catalog file's `[study]` table names.
    const KIND: &'static str;
    /// The parameters (`[parameters]`, with `[quick]` on top for `--quick`); unknown keys and
    /// values of the wrong type are load errors naming their line.
    type Params: DeserializeOwned + Default + Send + Sync;

    /// What the types cannot say (at least two resolutions for an order, ...): an error naming
    /// the key, checked once when the catalog loads.
    fn validate(params: &Self::Params) -> Result<(), StudyError> {
        let _ = params;
        Ok(())
    }

    /// The simulation runs the study reads (`name` is its catalog name), declared before any
    /// of them runs; equal runs of different studies are run once. A study without
    /// simulations declares none.
    fn plan(params: &Self::Params, name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let _ = (params, name);
        Ok(vec![])
    }

    /// The metrics the study writes under the catalog name `name`, declared before any run:
    /// the catalog's gates, claims and the metrics their reasons quote are checked against
    /// them when it loads, and what [`Study::run`] writes must match them (see [`names`]).
    fn metrics(params: &Self::Params, name: &str) -> MetricNames;

    /// What the study finds, typed: every number, fit, verdict and chart series its report
    /// shows, computed by [`Study::evaluate`] and only formatted by [`Study::render`].
    type Results;

    /// Compute the study's results from its declared runs' records (`name` is its catalog
    /// name): all classification, fits, verdicts and rankings happen here, with no I/O.
    fn evaluate(
        params: &Self::Params,
        name: &str,
        runs: &StudyRuns,
    ) -> Result<Self::Results, StudyError>;

    /// Write the results as metrics, markdown, charts (their files named after `name`) and
    /// a golden summary. Rendering computes nothing: it formats what [`Study::evaluate`]
    /// found.
    fn render(params: &Self::Params, name: &str, results: &Self::Results) -> StudyResult;

    /// What the index's opening summary takes from the results (`name` is the catalog
    /// name), typed; most studies give none.
    fn findings(params: &Self::Params, name: &str, results: &Self::Results) -> Vec<Finding> {
        let _ = (params, name, results);
        vec![]
    }

    /// Evaluate, then render, with the findings beside.
    fn run(params: &Self::Params, name: &str, runs: &StudyRuns) -> Result<StudyResult, StudyError> {
        let results = Self::evaluate(params, name, runs)?;
        let mut result = Self::render(params, name, &results);
        result.findings = Self::findings(params, name, &results);
        Ok(result)
    }
}

/// A study's parameters, typed and validated, ready to plan and run.
pub trait Runnable: Send + Sync {
    /// The runs it declares under the catalog name `name`.
    fn plan(&self, name: &str) -> Result<Vec<PlannedRun>, StudyError>;
    /// The metrics it declares under the catalog name `name`.
    fn metrics(&self, name: &str) -> MetricNames;
    /// Evaluate it under the catalog name `name` from its runs.
    fn run(&self, name: &str, runs: &StudyRuns) -> Result<StudyResult, StudyError>;
}

struct Typed<S: Study>(S::Params);

impl<S: Study> Runnable for Typed<S> {
    fn plan(&self, name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        S::plan(&self.0, name)
    }

    fn metrics(&self, name: &str) -> MetricNames {
        S::metrics(&self.0, name)
    }

    fn run(&self, name: &str, runs: &StudyRuns) -> Result<StudyResult, StudyError> {
        S::run(&self.0, name, runs)
    }
}

/// The full and the quick parameters of one study file.
pub struct Loaded {
    /// `[parameters]`.
    pub full: Box<dyn Runnable>,
    /// `[parameters]` with `[quick]` on top.
    pub quick: Box<dyn Runnable>,
}

impl Loaded {
    /// The parameters of this mode.
    pub fn get(&self, quick: bool) -> &dyn Runnable {
        if quick { &*self.quick } else { &*self.full }
    }
}

/// A registered study kind.
pub struct Kind {
    /// The kind's name.
    pub name: &'static str,
    load: fn(&str, toml::Table, toml::Table) -> Result<Loaded, String>,
}

impl Kind {
    /// Type and validate a study file's parameters: `text` is the whole file (for line numbers
    /// of unknown keys), `full` and `quick` the effective parameter tables.
    pub fn load(
        &self,
        text: &str,
        full: toml::Table,
        quick: toml::Table,
    ) -> Result<Loaded, String> {
        (self.load)(text, full, quick)
    }
}

impl Kind {
    /// The kind of study `S`, for its file to register with `inventory::submit!`.
    pub const fn of<S: Study>() -> Kind {
        Kind {
            name: S::KIND,
            load: load::<S>,
        }
    }
}

inventory::collect!(Kind);

/// Every registered study kind, by name. A study registers itself in its own file
/// (`inventory::submit! { super::Kind::of::<MyStudy>() }`), so adding a study edits no list.
pub fn kinds() -> Vec<&'static Kind> {
    let mut all: Vec<&'static Kind> = inventory::iter::<Kind>.into_iter().collect();
    all.sort_by_key(|k| k.name);
    all
}

/// The registered kind of this name.
pub fn lookup(name: &str) -> Result<&'static Kind, String> {
    let all = kinds();
    all.iter().find(|k| k.name == name).copied().ok_or_else(|| {
        let known: Vec<&str> = all.iter().map(|k| k.name).collect();
        format!("unknown study kind '{name}' (known: {})", known.join(", "))
    })
}

/// A typed view of a study file, used to check its keys with line numbers.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct FileKeys<P> {
    study: toml::Table,
    #[serde(default)]
    parameters: P,
    #[serde(default)]
    quick: P,
    #[serde(default)]
    gate: Vec<toml::Table>,
    #[serde(default)]
    claim: Vec<toml::Table>,
}

fn load<S: Study>(text: &str, full: toml::Table, quick: toml::Table) -> Result<Loaded, String> {
    toml::from_str::<FileKeys<S::Params>>(text).map_err(|e| e.to_string())?;
    let typed = |table: toml::Table, section: &str| -> Result<S::Params, String> {
        let p: S::Params = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| format!("[{section}] {e}"))?;
        S::validate(&p).map_err(|e| format!("[{section}] {e}"))?;
        Ok(p)
    };
    Ok(Loaded {
        full: Box::new(Typed::<S>(typed(full, "parameters")?)),
        quick: Box::new(Typed::<S>(typed(quick, "quick")?)),
    })
}

/// Plan, run and evaluate study `S` on its own (for tests and tools): its runs run here,
/// then it is evaluated from them as `verify` evaluates it.
pub fn alone<S: Study>(params: &S::Params, name: &str) -> Result<StudyResult, StudyError> {
    let declared = S::plan(params, name)?;
    let mut plan = crate::pipeline::Plan::new();
    plan.add(name, &declared);
    let runs = crate::pipeline::Runs::execute(&plan);
    let result = S::run(params, name, &runs.for_study(&declared))?;
    S::metrics(params, name)
        .check(&result.metrics)
        .map_err(StudyError::Metrics)?;
    Ok(result)
}

/// At least two resolutions, or an error naming `key`.
pub(crate) fn need_two(key: &str, count: usize) -> Result<(), StudyError> {
    if count < 2 {
        Err(StudyError::parameter(format!(
            "{key}: an observed order needs at least two resolutions, got {count}"
        )))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each kind registers once: two registrations of one name would make a catalog's
    /// `kind` ambiguous.
    #[test]
    fn every_kind_is_registered_once_and_found_by_its_name() {
        let all = kinds();
        assert!(!all.is_empty());
        for pair in all.windows(2) {
            assert!(pair[0].name < pair[1].name, "{} twice", pair[1].name);
        }
        for k in &all {
            assert_eq!(lookup(k.name).map(|found| found.name), Ok(k.name));
        }
        assert!(lookup("no-such-study").is_err_and(|e| e.contains("known: ")));
    }
}
