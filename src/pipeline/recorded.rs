//! What a finished run leaves for its studies ([`Recorded`]): its whole record, only the
//! measurements its study declared ([`super::PlannedRun::measured`]), or, for another
//! program's state, the state itself ([`super::PlannedRun::external`]).
//!
//! A study that reads a run's particle states only to reduce them to a few numbers (a class,
//! an error, a step count) measures the run as it finishes: the record then keeps those
//! numbers, its readable outcome and its cost, and the particle states are dropped at once.
//! This is what keeps a catalog's thousands of small runs small, in memory and in a store.

use crate::integrator::run::RunRecord;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;

/// A finished run: its record, or the message of the panic it ended in.
pub type RunResult = Result<Arc<RunRecord>, String>;

/// A study's measurement of a finished run (or of its panic), in exact JSON form ([`exact`]).
pub type Measure = Arc<dyn Fn(&RunResult) -> serde_json::Value + Send + Sync>;

/// Another program's state as named columns of numbers (`x`, `rho`, ... or `x`, `f`, `fx`),
/// exactly as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExternalState {
    /// Each column by name, one value per particle or sample.
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl ExternalState {
    /// The column `name` (empty if the state has none).
    pub fn column(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], Vec::as_slice)
    }
}

/// A run's record as the studies read it.
#[derive(Debug, Clone)]
pub enum Recorded {
    /// The whole record (or the panic the run ended in).
    Whole(RunResult),
    /// Only what the study declared it measures.
    Measured(Arc<Measured>),
    /// Another program's state ([`super::PlannedRun::external`]).
    External(Arc<ExternalState>),
}

/// The measurements of a run, with its outcome and cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measured {
    /// The readable outcome ([`outcome_of`]): status, cause and time, steps, pairs, wall.
    pub outcome: serde_json::Value,
    /// The wall seconds of the run's time loop (exact bits; 0 for a panic).
    pub wall_seconds: u64,
    /// The study's measurements, as its measuring function wrote them (numbers in exact
    /// form, [`exact`]).
    pub value: serde_json::Value,
}

impl Measured {
    /// The measurements of `result` by `measure`.
    pub fn of(result: &RunResult, measure: &Measure) -> Self {
        Self {
            outcome: outcome_of(result),
            wall_seconds: result.as_ref().map_or(0.0, |r| r.wall_seconds).to_bits(),
            value: measure(result),
        }
    }
}

impl Recorded {
    /// The wall seconds of the run's time loop (0 for a panic).
    pub fn wall_seconds(&self) -> f64 {
        match self {
            Recorded::Whole(result) => result.as_ref().map_or(0.0, |r| r.wall_seconds),
            Recorded::Measured(m) => f64::from_bits(m.wall_seconds),
            Recorded::External(_) => 0.0,
        }
    }

    /// The readable outcome of the run ([`outcome_of`]).
    pub fn outcome(&self) -> serde_json::Value {
        match self {
            Recorded::Whole(result) => outcome_of(result),
            Recorded::Measured(m) => m.outcome.clone(),
            Recorded::External(_) => serde_json::json!({"status": "external"}),
        }
    }
}

/// A run's outcome as people read it: `ok` with its steps, pair interactions and wall
/// seconds, `failed` with its cause, time and steps, or `panicked`.
pub fn outcome_of(result: &RunResult) -> serde_json::Value {
    match result {
        Ok(r) => match &r.failure {
            None => serde_json::json!({
                "status": "ok",
                "steps": r.steps,
                "pair_interactions": r.pair_interactions,
                "wall_seconds": r.wall_seconds,
            }),
            Some(f) => serde_json::json!({
                "status": "failed",
                "cause": f.cause.name(),
                "time": f.time,
                "steps": r.steps,
            }),
        },
        Err(_) => serde_json::json!({"status": "panicked"}),
    }
}

/// `#[serde(with = "exact")]` for an `f64` a measurement keeps: its 64 bits, a JSON integer
/// that every parser keeps exactly (NaN and infinities included).
pub mod exact {
    use serde::{Deserialize, Deserializer, Serializer};

    /// The bits of `x`.
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(x.to_bits())
    }

    /// The number of the bits read.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        u64::deserialize(d).map(f64::from_bits)
    }
}

/// `#[serde(with = "exact_option")]` for an `Option<f64>` a measurement keeps ([`exact`]).
pub mod exact_option {
    use serde::{Deserialize, Deserializer, Serializer};

    /// The bits of `x`, or null.
    pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match x {
            Some(x) => s.serialize_some(&x.to_bits()),
            None => s.serialize_none(),
        }
    }

    /// The number of the bits read, or `None` for null.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<u64>::deserialize(d).map(|b| b.map(f64::from_bits))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Serialize, Deserialize)]
    struct Kept {
        #[serde(with = "exact")]
        x: f64,
        #[serde(with = "exact_option")]
        y: Option<f64>,
    }

    #[test]
    fn kept_numbers_survive_json_text_bit_for_bit() {
        for (x, y) in [
            (1.0 / 3.0, Some(f64::NAN)),
            (-0.0, None),
            (f64::INFINITY, Some(f64::MIN_POSITIVE / 2.0)),
        ] {
            let text = serde_json::to_string(&Kept { x, y }).unwrap();
            let back: Kept = serde_json::from_str(&text).unwrap();
            assert_eq!(back.x.to_bits(), x.to_bits());
            assert_eq!(back.y.map(f64::to_bits), y.map(f64::to_bits));
        }
    }

    #[test]
    fn a_panic_is_measured_with_its_outcome() {
        let measure: Measure = std::sync::Arc::new(|r: &RunResult| serde_json::json!(r.is_err()));
        let m = Measured::of(&Err("boom".into()), &measure);
        assert_eq!(m.outcome["status"], "panicked");
        assert_eq!(m.value, serde_json::json!(true));
        assert_eq!(Recorded::Measured(Arc::new(m)).wall_seconds(), 0.0);
    }
}
