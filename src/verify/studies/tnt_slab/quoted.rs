//! The metrics the report's reading quotes (`reading.rs`, `corrected.rs`), read back by
//! name: the string-keyed view that typed results are to replace.

use super::params::label;
use crate::report::joined;
use std::collections::BTreeMap;

/// The metrics the reading quotes, over the methods of the main comparison.
pub(super) struct Metrics<'a> {
    pub(super) m: &'a BTreeMap<String, f64>,
    pub(super) variants: Vec<String>,
}

impl<'a> Metrics<'a> {
    /// The metrics `m`, quoted over the main comparison's methods `variants`.
    pub(super) fn new(m: &'a BTreeMap<String, f64>, variants: Vec<String>) -> Self {
        Self { m, variants }
    }

    pub(super) fn g(&self, k: &str) -> f64 {
        self.m.get(k).copied().unwrap_or(f64::NAN)
    }

    /// `slope [low, high]` of the order metric `k`.
    pub(super) fn order(&self, k: &str) -> String {
        format!(
            "{:.2} [{:.2}, {:.2}]",
            self.g(k),
            self.g(&format!("{k}.ci_low")),
            self.g(&format!("{k}.ci_high"))
        )
    }

    /// `<label> <value>` for every method of the main comparison that has `key`.
    pub(super) fn list(&self, key: &str, fmt: &dyn Fn(f64) -> String) -> String {
        let with: Vec<&String> = self
            .variants
            .iter()
            .filter(|v| self.m.contains_key(&format!("{v}.{key}")))
            .collect();
        joined(with, |v| {
            format!("{} {}", label(v), fmt(self.g(&format!("{v}.{key}"))))
        })
    }
}
