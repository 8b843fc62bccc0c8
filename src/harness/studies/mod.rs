//! Study runners: each turns its catalog parameters into metrics, a report and charts.

pub mod discontinuous;
pub mod exact_riemann;
pub mod manufactured;
pub mod operators;
pub mod shock_tube;
pub mod stability;
pub mod tnt;
pub mod work_precision;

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
pub const KINDS: [&str; 8] = [
    "discontinuous-function",
    "exact-riemann",
    "manufactured",
    "operators",
    "shock-tube",
    "stability",
    "tnt-slab",
    "work-precision",
];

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
        "shock-tube" => check_keys::<shock_tube::Params>(text),
        "exact-riemann" => check_keys::<exact_riemann::Params>(text),
        "operators" => check_keys::<operators::Params>(text),
        "manufactured" => check_keys::<manufactured::Params>(text),
        "stability" => check_keys::<stability::Params>(text),
        "work-precision" => check_keys::<work_precision::Params>(text),
        "tnt-slab" => check_keys::<tnt::Params>(text),
        other => Err(format!(
            "unknown study kind '{other}' (known: {})",
            KINDS.join(", ")
        )),
    }
}

/// Record an order fit under `key`: the slope and its 95 % interval in `metrics`
/// (`key`, `key.ci_low`, `key.ci_high`), the rounded triple in `golden`; returns the interval
/// (NaN when there are too few points for one).
pub(crate) fn record_order(
    metrics: &mut BTreeMap<String, f64>,
    golden: &mut serde_json::Map<String, serde_json::Value>,
    key: String,
    fit: &crate::measure::order::OrderFit,
) -> (f64, f64) {
    use super::report::round6;
    let (lo, hi) = fit.ci95.unwrap_or((f64::NAN, f64::NAN));
    metrics.insert(format!("{key}.ci_low"), lo);
    metrics.insert(format!("{key}.ci_high"), hi);
    metrics.insert(key.clone(), fit.slope);
    golden.insert(
        key,
        serde_json::json!([round6(fit.slope), round6(lo), round6(hi)]),
    );
    (lo, hi)
}

/// Parameters that can be checked for consistency before a study runs.
pub trait CheckParams {
    /// An error naming the offending key, or `Ok`.
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// At least two resolutions, or an error naming `key`.
pub(crate) fn need_two(key: &str, count: usize) -> Result<(), String> {
    if count < 2 {
        Err(format!(
            "{key}: an observed order needs at least two resolutions, got {count}"
        ))
    } else {
        Ok(())
    }
}

fn checked<P: DeserializeOwned + CheckParams>(study: &Study) -> Result<(), String> {
    for quick in [false, true] {
        let p: P = params(study, quick)?;
        p.check().map_err(|e| {
            if quick {
                format!("[quick] {e}")
            } else {
                format!("[parameters] {e}")
            }
        })?;
    }
    Ok(())
}

/// Check a study's parameters for consistency (both full and quick), without running it.
pub fn check_params(study: &Study) -> Result<(), String> {
    match study.study.kind.as_str() {
        "discontinuous-function" => checked::<discontinuous::Params>(study),
        "shock-tube" => checked::<shock_tube::Params>(study),
        "exact-riemann" => checked::<exact_riemann::Params>(study),
        "operators" => checked::<operators::Params>(study),
        "manufactured" => checked::<manufactured::Params>(study),
        "stability" => checked::<stability::Params>(study),
        "work-precision" => checked::<work_precision::Params>(study),
        "tnt-slab" => checked::<tnt::Params>(study),
        other => Err(format!("unknown study kind '{other}'")),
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
        "shock-tube" => shock_tube::run(&params(study, quick)?),
        "exact-riemann" => exact_riemann::run(&params(study, quick)?),
        "operators" => operators::run(&params(study, quick)?),
        "manufactured" => manufactured::run(&params(study, quick)?),
        "stability" => stability::run(&params(study, quick)?),
        "work-precision" => work_precision::run(&params(study, quick)?),
        "tnt-slab" => tnt::run(&params(study, quick)?, &study.study.name),
        other => Err(format!("unknown study kind '{other}'")),
    }
}
