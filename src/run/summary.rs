//! `summary.json` of a run (the interface contract in the README, "Outputs").

use crate::integrator::run::Outcome;
use crate::measure::norms::ErrorNorms;
use serde::Serialize;
use std::collections::BTreeMap;

/// The energy block: totals at the start and end and the largest relative drift.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySummary {
    /// Total (internal + kinetic) energy at `t = 0`.
    pub initial: f64,
    /// Total energy `sum m (e + v^2 / 2)` of the final state (`final.csv`); of the last healthy
    /// time level when the run failed.
    pub final_: f64,
    /// `max_t |E(t) - E(0)| / |E(0)|`.
    pub max_relative_drift: f64,
}

/// Mass and momentum conservation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConservationSummary {
    /// `|M(t_end) - M(0)| / M(0)`.
    pub mass_relative_drift: f64,
    /// `max_t |P(t) - P(0)|`, absolute (the initial momentum is often zero).
    pub momentum_max_abs_drift: f64,
    /// The momentum drift relative to `sum m |v|` at the end (a scale for "how much").
    pub momentum_relative_drift: f64,
    /// `sum m v` of the final state (`final.csv`).
    pub momentum_final: f64,
}

/// The version of `summary.json`'s schema (`docs/summary.schema.json`), written as its
/// `schema_version`: raised when a field is removed, renamed or changes meaning.
pub const SUMMARY_SCHEMA_VERSION: u32 = 1;

/// `summary.json` of one `gspm run`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// Scene name.
    pub scene: String,
    /// Scheme name (with its variant, e.g. `gspm`).
    pub scheme: String,
    /// Number of particles.
    pub particles: usize,
    /// Steps taken (0 for the static function scene).
    pub steps: usize,
    /// End time.
    pub t_end: f64,
    /// Wall-clock seconds of the computation.
    pub wall_seconds: f64,
    /// Pairs visited by all rate evaluations.
    pub pair_interactions: u64,
    /// Errors per quantity.
    pub errors: BTreeMap<String, ErrorNorms>,
    /// Errors that could not be measured, with why (a region that holds no particle); such a
    /// run exits 1. Left out of the JSON when empty.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub unmeasured: BTreeMap<String, String>,
    /// Energy budget, where it applies.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<EnergySummary>,
    /// Mass and momentum, where they apply.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conservation: Option<ConservationSummary>,
    /// How the run ended.
    pub outcome: Outcome,
    /// Scene-specific figures (window, shock position error, ...).
    pub details: serde_json::Value,
}

impl RunSummary {
    /// Pretty JSON with `final_` written as `final`, the build's provenance under `gspm`
    /// ([`crate::run::provenance`]) and [`SUMMARY_SCHEMA_VERSION`] as `schema_version`.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).expect("summary serialises") + "\n"
    }

    /// The JSON value of [`Self::to_json`] (for a caller that adds blocks to it).
    pub fn to_value(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(self).expect("summary serialises");
        value["gspm"] = crate::run::provenance::BUILD.to_value();
        value["schema_version"] = SUMMARY_SCHEMA_VERSION.into();
        if let Some(energy) = value.get_mut("energy").and_then(|e| e.as_object_mut())
            && let Some(v) = energy.remove("final_")
        {
            energy.insert("final".into(), v);
        }
        value
    }
}
