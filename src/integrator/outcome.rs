//! How a run ended: the `outcome` block of `summary.json`.

use crate::failure::FailureCause;
use serde::ser::{Serialize, SerializeStruct, Serializer};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// It reached its end time (for a static scene, time 0).
    Completed {
        /// The end time.
        time: f64,
    },
    /// It broke down.
    Failed {
        /// Why.
        cause: FailureCause,
        /// Simulated time of the step that broke down.
        time: f64,
    },
}

impl Outcome {
    /// `"ok"` or `"failed"`, as `summary.json` writes it.
    pub fn status(&self) -> &'static str {
        match self {
            Outcome::Completed { .. } => "ok",
            Outcome::Failed { .. } => "failed",
        }
    }

    /// Whether the run broke down.
    pub fn failed(&self) -> bool {
        matches!(self, Outcome::Failed { .. })
    }

    /// The failure's cause, if any.
    pub fn cause(&self) -> Option<FailureCause> {
        match self {
            Outcome::Completed { .. } => None,
            Outcome::Failed { cause, .. } => Some(*cause),
        }
    }

    /// The end time, or the time of the failure.
    pub fn time(&self) -> f64 {
        match self {
            Outcome::Completed { time } | Outcome::Failed { time, .. } => *time,
        }
    }
}

impl Serialize for Outcome {
    /// `{"status": "ok"|"failed", "cause": null|"<cause>", "time": t}` (the interface contract).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Outcome", 3)?;
        s.serialize_field("status", self.status())?;
        s.serialize_field("cause", &self.cause().map(FailureCause::name))?;
        s.serialize_field("time", &self.time())?;
        s.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serialises_as_the_contract_says() {
        let ok = serde_json::to_string(&Outcome::Completed { time: 0.2 }).unwrap();
        assert_eq!(ok, r#"{"status":"ok","cause":null,"time":0.2}"#);
        let failed = Outcome::Failed {
            cause: FailureCause::TangledParticles,
            time: 0.1,
        };
        assert_eq!(
            serde_json::to_string(&failed).unwrap(),
            r#"{"status":"failed","cause":"tangled-particles","time":0.1}"#
        );
        assert!(failed.failed() && !Outcome::Completed { time: 0.0 }.failed());
    }
}
