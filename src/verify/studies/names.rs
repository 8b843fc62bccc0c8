//! The metrics a study declares before it runs ([`super::Study::metrics`]).
//!
//! A catalog's gates and claims name metrics, and their reasons quote metrics as `{name}`;
//! both are checked against the declaration when the catalog loads, before any run starts.
//! After evaluation the metrics a study wrote are checked against the same declaration
//! ([`MetricNames::check`]): a metric written but not declared, or declared but not written,
//! is a defect of the study. Each name is built by one key function that the evaluation and
//! the declaration both call, so the two cannot drift apart.
//!
//! A metric that exists only when something was measured (a run that did not fail, an order
//! fit over enough valid errors, a plateau that was found) is declared with
//! [`MetricNames::measured`]: it may be missing from the result, never undeclared.

use std::collections::BTreeMap;

/// Whether a declared metric is always written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Presence {
    /// Every evaluation writes it (NaN when it cannot be computed).
    Always,
    /// Written only when its measurement exists (a run that did not fail, a fit).
    IfMeasured,
}

/// The declared metric names of a study, each with its [`Presence`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MetricNames {
    names: BTreeMap<String, Presence>,
}

/// How many differing names an error lists.
const LISTED: usize = 5;

impl MetricNames {
    /// No names yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declare `name`, always written (an earlier [`Self::measured`] of it stays
    /// conditional: a name one branch may leave out is conditional).
    pub fn add(&mut self, name: impl Into<String>) {
        self.names.entry(name.into()).or_insert(Presence::Always);
    }

    /// Declare `name`, written only when measured.
    pub fn measured(&mut self, name: impl Into<String>) {
        self.names.insert(name.into(), Presence::IfMeasured);
    }

    /// Declare every name of `names`, always written.
    pub fn extend(&mut self, names: impl IntoIterator<Item = String>) {
        for n in names {
            self.add(n);
        }
    }

    /// Declare every name of `names`, written only when measured.
    pub fn extend_measured(&mut self, names: impl IntoIterator<Item = String>) {
        for n in names {
            self.measured(n);
        }
    }

    /// Declare the names of an order fit over `points` points recorded under `key`
    /// ([`crate::report::order_names`]), written only when the fit exists: a fit needs
    /// finite, positive errors, which only the runs can tell.
    pub fn order(&mut self, key: &str, points: usize) {
        self.extend_measured(crate::report::order_names(key, points));
    }

    /// Declare every name of `other` with its presence.
    pub fn merge(&mut self, other: MetricNames) {
        for (n, p) in other.names {
            match p {
                Presence::Always => self.add(n),
                Presence::IfMeasured => self.measured(n),
            }
        }
    }

    /// Whether `name` is declared.
    pub fn contains(&self, name: &str) -> bool {
        self.names.contains_key(name)
    }

    /// The presence of `name`, if declared.
    pub fn presence(&self, name: &str) -> Option<Presence> {
        self.names.get(name).copied()
    }

    /// Every declared name with its presence, sorted.
    pub fn iter(&self) -> impl Iterator<Item = (&str, Presence)> {
        self.names.iter().map(|(n, p)| (n.as_str(), *p))
    }

    /// How many names are declared.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The declared names closest to `name` (at most three, by edit distance, only those
    /// within a third of its length), for an error message.
    pub fn closest(&self, name: &str) -> Vec<&str> {
        let limit = (name.chars().count() / 3).max(2);
        let mut scored: Vec<(usize, &str)> = self
            .names
            .keys()
            .map(|k| (edit_distance(name, k), k.as_str()))
            .filter(|(d, _)| *d <= limit)
            .collect();
        scored.sort();
        scored.into_iter().take(3).map(|(_, k)| k).collect()
    }

    /// Check the metrics a study wrote against this declaration: every written name is
    /// declared and every name declared [`Presence::Always`] is written. The error names the
    /// first few names that differ.
    pub fn check(&self, produced: &BTreeMap<String, f64>) -> Result<(), String> {
        let undeclared: Vec<&str> = produced
            .keys()
            .filter(|k| !self.names.contains_key(*k))
            .map(String::as_str)
            .collect();
        let unwritten: Vec<&str> = self
            .names
            .iter()
            .filter(|(k, p)| **p == Presence::Always && !produced.contains_key(*k))
            .map(|(k, _)| k.as_str())
            .collect();
        let list = |names: &[&str]| {
            let mut s = names
                .iter()
                .take(LISTED)
                .map(|n| format!("'{n}'"))
                .collect::<Vec<_>>()
                .join(", ");
            if names.len() > LISTED {
                s.push_str(&format!(" and {} more", names.len() - LISTED));
            }
            s
        };
        let mut parts = Vec::new();
        if !undeclared.is_empty() {
            parts.push(format!(
                "it wrote {} metrics it does not declare: {}",
                undeclared.len(),
                list(&undeclared)
            ));
        }
        if !unwritten.is_empty() {
            parts.push(format!(
                "it declares {} metrics it did not write: {}",
                unwritten.len(),
                list(&unwritten)
            ));
        }
        if parts.is_empty() {
            Ok(())
        } else {
            Err(parts.join("; "))
        }
    }
}

/// The Levenshtein distance of two names (by characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_check_names_undeclared_and_unwritten_metrics() {
        let mut d = MetricNames::new();
        d.add("a");
        d.add("b");
        d.measured("c");
        let produced = BTreeMap::from([("a".to_string(), 1.0), ("b".to_string(), 2.0)]);
        assert_eq!(d.check(&produced), Ok(()));
        let produced = BTreeMap::from([("a".to_string(), 1.0), ("x".to_string(), 2.0)]);
        let e = d.check(&produced).unwrap_err();
        assert!(e.contains("does not declare: 'x'"), "{e}");
        assert!(e.contains("did not write: 'b'"), "{e}");
    }

    #[test]
    fn a_name_one_branch_may_leave_out_stays_conditional() {
        let mut d = MetricNames::new();
        d.measured("a");
        d.add("a");
        assert_eq!(d.presence("a"), Some(Presence::IfMeasured));
    }

    #[test]
    fn the_closest_names_are_offered() {
        let mut d = MetricNames::new();
        d.extend(["sph.l1.rho", "sph.l1.p", "gsph.l1.rho", "unrelated"].map(String::from));
        assert_eq!(
            d.closest("sph.l1.rh"),
            vec!["sph.l1.rho", "gsph.l1.rho", "sph.l1.p"]
        );
        assert!(d.closest("zzzzzzzzzzzz").is_empty());
    }
}
