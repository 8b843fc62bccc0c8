//! One run a study needs: its identity ([`RunKey`]), what it is ([`RunDescription`]), its
//! estimated cost, and the code that runs it.

use super::recorded::{ExternalState, Measure, Measured, Recorded, RunResult};
use super::shared_run::Shareable;
use crate::integrator::run::RunRecord;
use crate::run::checksum::sha256_hex;
use serde::Serialize;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

/// The identity of a run: the SHA-256 (hex) of its [`RunDescription`] as canonical JSON.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct RunKey(String);

impl RunKey {
    /// The key as 64 hex digits.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// What a run is: everything that decides its record, as the plan prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunDescription {
    /// The gspm version that runs it (a record from another version is another run).
    pub gspm: &'static str,
    /// The code path that runs it (`scene`, `timed`, `jittered`, ...): two runners may make
    /// different records of the same scene, so the runner is part of the identity.
    pub runner: &'static str,
    /// The scene's name.
    pub problem: String,
    /// The method's name.
    pub method: String,
    /// Particles at the start.
    pub particles: usize,
    /// The step rule (`dt = 0.005`, `cfl = 0.3`).
    pub step: String,
    /// End time.
    pub t_end: f64,
    /// Snapshot times.
    pub snapshots: Vec<f64>,
    /// The rest of the identity: the scene's and the method's full settings and the runner's
    /// own parameters, as exact text (Rust's `Debug` form, whose numbers round-trip).
    pub settings: String,
    /// What the record keeps, when it keeps only measurements: the measuring function's name
    /// and its parameters as exact text ([`PlannedRun::measured`]); empty for a whole record.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub measure: String,
}

impl RunDescription {
    /// A shock-tube description of `particles` with `settings`, for the pipeline's tests.
    #[cfg(test)]
    pub(crate) fn for_test(particles: usize, settings: &str) -> Self {
        Self {
            gspm: "0",
            runner: "scene",
            problem: "shock-tube".into(),
            method: "sph".into(),
            particles,
            step: "dt = 0.005".into(),
            t_end: 0.2,
            snapshots: vec![],
            settings: settings.into(),
            measure: String::new(),
        }
    }

    /// The identity of this description.
    pub fn key(&self) -> RunKey {
        let json = serde_json::to_vec(self).expect("a description serializes");
        RunKey(sha256_hex(&json))
    }
}

type Runner = dyn Fn() -> RunRecord + Send + Sync;

/// A run a study declares: identity, description, estimated cost and how to run it.
#[derive(Clone)]
pub struct PlannedRun {
    /// Its identity.
    pub key: RunKey,
    /// What it is.
    pub description: RunDescription,
    /// Estimated cost in particle-steps (particles times steps), for ordering and balancing.
    pub cost: f64,
    work: Work,
    measure: Option<Measure>,
    /// What lets the plan run it as part of a shared run ([`super::shared_run`]); `None` for
    /// a run that is never shared.
    share: Option<Arc<Shareable>>,
}

/// What executing a planned run does.
#[derive(Clone)]
enum Work {
    /// Run a simulation.
    Simulation(Arc<Runner>),
    /// Hand back an external state (its record is the state).
    External(Arc<ExternalState>),
}

impl std::fmt::Debug for PlannedRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannedRun")
            .field("key", &self.key)
            .field("description", &self.description)
            .field("cost", &self.cost)
            .finish_non_exhaustive()
    }
}

impl PlannedRun {
    /// A run described by `description`, of about `steps` steps, that `run` carries out.
    pub fn new(
        description: RunDescription,
        steps: f64,
        run: impl Fn() -> RunRecord + Send + Sync + 'static,
    ) -> Self {
        Self {
            key: description.key(),
            cost: description.particles as f64 * steps,
            description,
            work: Work::Simulation(Arc::new(run)),
            measure: None,
            share: None,
        }
    }

    /// This run, which the plan may merge with others of its trajectory (`share`).
    pub(super) fn shareable_as(mut self, share: Shareable) -> Self {
        self.share = Some(Arc::new(share));
        self
    }

    /// What lets the plan merge it with others of its trajectory, if anything.
    pub(super) fn shareable(&self) -> Option<&Shareable> {
        self.share.as_deref()
    }

    /// The record of an external `state` described by `description` (no cost).
    pub(super) fn of_external(description: RunDescription, state: ExternalState) -> Self {
        Self {
            key: description.key(),
            cost: 0.0,
            description,
            work: Work::External(Arc::new(state)),
            measure: None,
            share: None,
        }
    }

    /// This run with a record that keeps only what `measure` takes from it (`what` names the
    /// measurement and its parameters, as exact text: it is part of the run's identity). The
    /// particle states are dropped as the run ends; the study reads the measurement with
    /// [`super::StudyRuns::measurement`].
    pub fn measured(
        mut self,
        what: String,
        measure: impl Fn(&RunResult) -> serde_json::Value + Send + Sync + 'static,
    ) -> Self {
        self.description.measure = what;
        self.key = self.description.key();
        self.measure = Some(Arc::new(measure));
        // a record of measurements only cannot serve another run
        self.share = None;
        self
    }

    /// Run it: its whole record, or its measurements if it is [`Self::measured`]. A panic
    /// becomes its message (the run is then classified by the study).
    pub fn execute(&self) -> Recorded {
        let run = match &self.work {
            Work::Simulation(run) => run,
            Work::External(state) => return Recorded::External(state.clone()),
        };
        let result = Self::run_catching(run.as_ref());
        match &self.measure {
            None => Recorded::Whole(result),
            Some(measure) => Recorded::Measured(Arc::new(Measured::of(&result, measure))),
        }
    }

    fn run_catching(run: &Runner) -> RunResult {
        catch_unwind(AssertUnwindSafe(run))
            .map(Arc::new)
            .map_err(|payload| {
                payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "a panic without a message".into())
            })
    }

    /// The one-line form the plan prints.
    pub fn line(&self) -> String {
        let d = &self.description;
        format!(
            "{} {} {} N={} {} t_end={} snapshots={:?} cost={:.3e}",
            &self.key.as_str()[..12],
            d.problem,
            d.method,
            d.particles,
            d.step,
            d.t_end,
            d.snapshots,
            self.cost
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn description(settings: &str) -> RunDescription {
        RunDescription::for_test(400, settings)
    }

    #[test]
    fn equal_descriptions_have_one_key_and_any_difference_another() {
        assert_eq!(description("h: 0.015").key(), description("h: 0.015").key());
        assert_ne!(
            description("h: 0.015").key(),
            description("h: 0.0150001").key()
        );
        let mut other = description("h: 0.015");
        other.runner = "timed";
        assert_ne!(other.key(), description("h: 0.015").key());
    }

    #[test]
    fn a_panicking_run_is_its_message() {
        let run = PlannedRun::new(description(""), 1.0, || panic!("boom"));
        assert!(matches!(run.execute(), Recorded::Whole(Err(m)) if m == "boom"));
    }
}
