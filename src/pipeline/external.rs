//! A state another program wrote, as one more record of the pipeline: its identity is its
//! source files (names, formats, SHA-256 checksums), the columns read from them and the time,
//! in place of a run specification ([`PlannedRun::external`]). `gspm assess` judges such a
//! record with the same code that judges the harness's own runs, and a plan may hold several
//! of them beside the built-in methods' runs.

use super::planned_run::{PlannedRun, RunDescription};
use super::recorded::ExternalState;

/// The runner name of an external state's record.
pub const EXTERNAL_RUNNER: &str = "external";

/// Where an external state comes from: what identifies it.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalSource {
    /// The scene it is judged on.
    pub scene: String,
    /// The name it is reported under (the assessed code).
    pub label: String,
    /// Particles (or samples).
    pub particles: usize,
    /// The time of the state.
    pub t: f64,
    /// The source files with their SHA-256, the columns used and the time, as JSON (the
    /// `source` block of `summary.json`).
    pub source: serde_json::Value,
}

impl PlannedRun {
    /// The record of the external `state` from `source`. It costs nothing to "run": its record
    /// is the state itself.
    pub fn external(source: &ExternalSource, state: ExternalState) -> Self {
        let description = RunDescription {
            gspm: env!("CARGO_PKG_VERSION"),
            runner: EXTERNAL_RUNNER,
            problem: source.scene.clone(),
            method: source.label.clone(),
            particles: source.particles,
            step: "none (another program's state)".into(),
            t_end: source.t,
            snapshots: vec![],
            settings: source.source.to_string(),
            measure: String::new(),
        };
        PlannedRun::of_external(description, state)
    }
}
