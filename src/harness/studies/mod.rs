//! Study runners: each turns its catalog parameters into metrics, a report and charts.

pub mod discontinuous;
pub mod tnt;

use super::catalog::Study;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use std::collections::BTreeMap;

/// What a study produces.
#[derive(Debug, Clone, Default)]
pub struct StudyResult {
    /// Named figures that gates and claims refer to.
    pub metrics: BTreeMap<String, f64>,
    /// The report body (markdown, without the gate table, which `verify` adds).
    pub markdown: String,
    /// `(file name, SVG text)` of the charts the report links.
    pub charts: Vec<(String, String)>,
    /// A rounded, deterministic summary for golden snapshots.
    pub golden: serde_json::Value,
}

/// The study kinds the catalog may name.
pub const KINDS: [&str; 2] = ["discontinuous-function", "tnt-slab"];

/// A typed view of a study file, used to check its keys with line numbers.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Typed<P> {
    #[allow(dead_code)]
    study: toml::Table,
    #[serde(default)]
    #[allow(dead_code)]
    parameters: P,
    #[serde(default)]
    #[allow(dead_code)]
    quick: P,
    #[serde(default)]
    #[allow(dead_code)]
    gate: Vec<toml::Table>,
    #[serde(default)]
    #[allow(dead_code)]
    claim: Vec<toml::Table>,
}

fn check_keys<P: DeserializeOwned + Default>(text: &str) -> Result<(), String> {
    toml::from_str::<Typed<P>>(text)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Check a study file's parameter keys for its kind (message carries line and key).
pub fn validate(kind: &str, text: &str) -> Result<(), String> {
    match kind {
        "discontinuous-function" => check_keys::<discontinuous::Params>(text),
        "tnt-slab" => check_keys::<tnt::Params>(text),
        other => Err(format!(
            "unknown study kind '{other}' (known: {})",
            KINDS.join(", ")
        )),
    }
}

fn params<P: DeserializeOwned>(study: &Study, quick: bool) -> Result<P, String> {
    toml::Value::Table(study.effective_parameters(quick))
        .try_into()
        .map_err(|e: toml::de::Error| e.to_string())
}

/// Run a study.
pub fn run(study: &Study, quick: bool) -> Result<StudyResult, String> {
    match study.study.kind.as_str() {
        "discontinuous-function" => Ok(discontinuous::run(
            &params(study, quick)?,
            &study.study.name,
        )),
        "tnt-slab" => tnt::run(&params(study, quick)?, &study.study.name),
        other => Err(format!("unknown study kind '{other}'")),
    }
}
