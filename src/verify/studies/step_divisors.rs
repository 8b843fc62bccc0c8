//! A catalog parameter of the studies that run methods at a scene's step: the variants that
//! run at that step divided by a factor, the same factor at every resolution (one parameter
//! set per variant). SPH with adaptive h resolves the paper's shock tube several times finer
//! than its fixed h, and the leapfrog is unstable at the paper's step there.

use super::StudyError;
use crate::methods::Method;
use serde::Deserialize;
use std::collections::BTreeMap;

/// Canonical method name -> the factor its step is divided by.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(transparent)]
pub struct StepDivisors(BTreeMap<String, f64>);

impl StepDivisors {
    /// Refuse a name that is not a method's canonical name and a factor that is not a finite
    /// number >= 1.
    pub fn validate(&self) -> Result<(), StudyError> {
        for (name, &k) in &self.0 {
            let method = crate::methods::parse_method(name).map_err(|e| {
                StudyError::parameter(format!("step_divisors: '{name}' is not a method: {e}"))
            })?;
            if method.to_string() != *name || !(k >= 1.0 && k.is_finite()) {
                return Err(StudyError::parameter(format!(
                    "step_divisors: '{name}' = {k}: a canonical name and a finite factor, not below one"
                )));
            }
        }
        Ok(())
    }

    /// The factor that `method`'s step is divided by (1 unless listed).
    pub fn of(&self, method: &Method) -> f64 {
        self.0.get(&method.to_string()).copied().unwrap_or(1.0)
    }

    /// The listed variants, `` `name` at dt / k `` each, for report text (`None` if empty).
    pub fn describe(&self) -> Option<String> {
        (!self.0.is_empty()).then(|| {
            self.0
                .iter()
                .map(|(v, k)| format!("`{v}` at dt / {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
    }
}
