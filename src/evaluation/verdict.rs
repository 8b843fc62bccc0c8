//! The one verdict type and the rules that give it: the interval rule of gates and claims
//! ([`Limits::verdict`]) and the bare "at most" rule of the TNT-slab properties
//! ([`Verdict::at_most`]).
//!
//! A verdict is pass, fail or not established. How a report writes it is rendering:
//! [`Verdict::text`] for the gate tables (`pass`, `**FAIL**`), [`Verdict::claim_text`] for the
//! paper's claims (`holds`, `does not hold`), [`Verdict::property_text`]
//! for the TNT-slab property table (`holds`, `misses`), [`Verdict::target_text`] for the
//! performance targets (`met`, `missed`), [`Verdict::code`] for a metric.

/// How a check came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// The value (the whole interval, if it has one) satisfies the limits.
    Pass,
    /// The value (every point of its interval) violates them, or it is NaN.
    Fail,
    /// The value's interval straddles a limit: the data neither confirm nor refute the check.
    NotEstablished,
}

impl Verdict {
    /// The verdict as the gate tables write it: `**FAIL**` is kept for a gate, which fails
    /// `verify`.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "**FAIL**",
            Verdict::NotEstablished => "not established",
        }
    }

    /// The verdict on a claim of the paper: it holds, does not hold (a result, not a defect),
    /// or is not established.
    pub fn claim_text(self) -> &'static str {
        match self {
            Verdict::Pass => "holds",
            Verdict::Fail => "does not hold",
            Verdict::NotEstablished => "not established",
        }
    }

    /// The verdict as the TNT-slab property table writes it: a property holds or misses.
    pub fn property_text(self) -> &'static str {
        match self {
            Verdict::Pass => "holds",
            Verdict::Fail => "misses",
            Verdict::NotEstablished => "not established",
        }
    }

    /// The verdict as the performance targets' table writes it: a target is met or missed.
    pub fn target_text(self) -> &'static str {
        match self {
            Verdict::Pass => "met",
            Verdict::Fail => "missed",
            Verdict::NotEstablished => "not established",
        }
    }

    /// The verdict as a metric: 1 pass, 0 fail, 0.5 not established.
    pub fn code(self) -> f64 {
        match self {
            Verdict::Pass => 1.0,
            Verdict::Fail => 0.0,
            Verdict::NotEstablished => 0.5,
        }
    }

    /// A property judged at every setting of a sweep (snapshot times, N, steps): it holds only
    /// if it holds at every setting, fails if it fails at any, and is otherwise not
    /// established (some setting's interval straddles its threshold). No setting at all is not
    /// established: a sweep over nothing shows nothing.
    pub fn at_every(verdicts: impl IntoIterator<Item = Verdict>) -> Self {
        let (mut any, mut all_pass, mut any_fail) = (false, true, false);
        for v in verdicts {
            any = true;
            all_pass &= v == Verdict::Pass;
            any_fail |= v == Verdict::Fail;
        }
        match (any, any_fail, all_pass) {
            (false, _, _) => Verdict::NotEstablished,
            (true, true, _) => Verdict::Fail,
            (true, false, true) => Verdict::Pass,
            (true, false, false) => Verdict::NotEstablished,
        }
    }

    /// The interval of the verdict's truth value: `[1, 1]` holds, `[0, 0]` fails, `[0, 1]`
    /// (either) is not established. Recorded beside [`Verdict::code`] ([`Verdict::record`]),
    /// a gate or claim `>= 1` on the metric passes, fails and is not established exactly when
    /// the verdict is ([`Limits::verdict`]).
    pub fn interval(self) -> (f64, f64) {
        match self {
            Verdict::Pass => (1.0, 1.0),
            Verdict::Fail => (0.0, 0.0),
            Verdict::NotEstablished => (0.0, 1.0),
        }
    }

    /// Record the verdict as the metric `key` ([`Verdict::code`]) with its interval
    /// ([`Verdict::interval`]) under `key.ci_low` and `key.ci_high`: the names
    /// [`Verdict::names`] gives.
    pub fn record(self, r: &mut crate::report::Report, key: &str) {
        let (lo, hi) = self.interval();
        r.metric(crate::report::ci_low_key(key), lo);
        r.metric(crate::report::ci_high_key(key), hi);
        r.metric(key.to_string(), self.code());
    }

    /// The metric names [`Verdict::record`] writes under `key`.
    pub fn names(key: &str) -> [String; 3] {
        [
            key.to_string(),
            crate::report::ci_low_key(key),
            crate::report::ci_high_key(key),
        ]
    }

    /// `value <= limit`: a value that is not finite (nothing measured) is not established.
    pub fn at_most(value: f64, limit: f64) -> Self {
        match value.is_finite() {
            false => Verdict::NotEstablished,
            true if value <= limit => Verdict::Pass,
            true => Verdict::Fail,
        }
    }
}

/// The limits of a gate or claim: `value <= max` and/or `value >= min`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower limit.
    pub min: Option<f64>,
    /// Upper limit.
    pub max: Option<f64>,
}

impl Limits {
    /// The verdict on `value` with its 95 % interval `ci`, if it has one (the interval rule):
    /// both ends inside the limits pass, an interval with no point inside fails, anything else
    /// is not established. A quantity without an interval (`None`: a plain measurement) is
    /// decided by its value; one whose interval could not be computed (a fit over too few
    /// points: `Some` with a non-finite end) is not established, unless its value is NaN
    /// (fails): the point estimate never decides a quantity that has an interval.
    pub fn verdict(self, value: f64, ci: Option<(f64, f64)>) -> Verdict {
        let Some((lo, hi)) = ci else {
            return if self.passes(value) {
                Verdict::Pass
            } else {
                Verdict::Fail
            };
        };
        if !(lo.is_finite() && hi.is_finite()) {
            return if value.is_nan() {
                Verdict::Fail
            } else {
                Verdict::NotEstablished
            };
        }
        let below_min = self.min.is_some_and(|m| hi < m);
        let above_max = self.max.is_some_and(|m| lo > m);
        if value.is_nan() || below_min || above_max {
            Verdict::Fail
        } else if self.passes(lo) && self.passes(hi) {
            Verdict::Pass
        } else {
            Verdict::NotEstablished
        }
    }

    /// Whether `value` satisfies the limits (NaN never does).
    pub fn passes(self, value: f64) -> bool {
        !value.is_nan()
            && self.max.is_none_or(|m| value <= m)
            && self.min.is_none_or(|m| value >= m)
    }

    /// The limit as text, e.g. `<= 0.05`.
    pub fn text(self) -> String {
        let f = |v: f64| {
            if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        };
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("in [{}, {}]", f(lo), f(hi)),
            (Some(lo), None) => format!(">= {}", f(lo)),
            (None, Some(hi)) => format!("<= {}", f(hi)),
            (None, None) => "(no limit)".into(),
        }
    }

    /// The limit as a number for `summary.json` (the bound that applies).
    pub fn value(self) -> f64 {
        self.max.or(self.min).unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(min: Option<f64>, max: Option<f64>) -> Limits {
        Limits { min, max }
    }

    #[test]
    fn an_interval_straddling_its_limit_is_not_established() {
        // manufactured.md's SPH order with h ~ dx^1/2: 1.11 [0.49, 1.74] against >= 1
        let c = limits(Some(1.0), None);
        assert_eq!(c.verdict(1.11, Some((0.49, 1.74))), Verdict::NotEstablished);
        assert_eq!(c.verdict(1.11, Some((1.02, 1.2))), Verdict::Pass);
        assert_eq!(c.verdict(0.8, Some((0.6, 0.9))), Verdict::Fail);
        assert_eq!(c.verdict(1.11, None), Verdict::Pass);
        assert_eq!(c.verdict(f64::NAN, Some((0.5, 1.5))), Verdict::Fail);
        // a NaN interval (too few points) is not established: no point-estimate path
        assert_eq!(
            c.verdict(1.11, Some((f64::NAN, f64::NAN))),
            Verdict::NotEstablished
        );
        assert_eq!(c.verdict(f64::NAN, Some((f64::NAN, 1.0))), Verdict::Fail);
        let upper = limits(None, Some(0.5));
        assert_eq!(
            upper.verdict(0.3, Some((0.1, 0.6))),
            Verdict::NotEstablished
        );
        assert_eq!(upper.verdict(0.7, Some((0.6, 0.8))), Verdict::Fail);
        let range = limits(Some(0.0), Some(1.0));
        assert_eq!(range.verdict(0.5, Some((0.2, 0.9))), Verdict::Pass);
        assert_eq!(
            range.verdict(0.9, Some((0.5, 1.5))),
            Verdict::NotEstablished
        );
        assert_eq!(range.verdict(2.0, Some((1.5, 2.5))), Verdict::Fail);
    }

    #[test]
    fn limits_are_written_as_the_tables_show_them() {
        assert_eq!(limits(None, Some(0.05)).text(), "<= 0.05");
        assert_eq!(limits(Some(1.0), None).text(), ">= 1");
        assert_eq!(limits(Some(0.0), Some(2.5e-4)).text(), "in [0, 2.5e-4]");
        assert_eq!(limits(None, Some(2e5)).text(), "<= 2e5");
        assert_eq!(limits(Some(0.5), Some(2.0)).value(), 2.0);
        assert!(limits(None, None).value().is_nan());
    }

    #[test]
    fn a_property_over_a_sweep_holds_only_at_every_setting() {
        use Verdict::*;
        assert_eq!(Verdict::at_every([Pass, Pass, Pass]), Pass);
        // one straddling interval among passes: not established, never "holds"
        assert_eq!(
            Verdict::at_every([Pass, NotEstablished, Pass]),
            NotEstablished
        );
        // one refuting setting refutes "at every setting"
        assert_eq!(Verdict::at_every([Pass, NotEstablished, Fail]), Fail);
        assert_eq!(Verdict::at_every([]), NotEstablished);
    }

    /// A claim `>= 1` on a recorded verdict gives the verdict back, not established included
    /// (a bare code of 0.5 against `>= 1` would read as a failure).
    #[test]
    fn a_recorded_verdict_is_judged_as_it_was() {
        let claim = limits(Some(1.0), None);
        for v in [Verdict::Pass, Verdict::Fail, Verdict::NotEstablished] {
            assert_eq!(claim.verdict(v.code(), Some(v.interval())), v);
        }
    }

    #[test]
    fn at_most_needs_a_measured_value() {
        assert_eq!(Verdict::at_most(0.005, 0.005), Verdict::Pass);
        assert_eq!(Verdict::at_most(0.006, 0.005), Verdict::Fail);
        assert_eq!(Verdict::at_most(f64::NAN, 0.005), Verdict::NotEstablished);
        assert_eq!(
            Verdict::at_most(f64::INFINITY, 0.005),
            Verdict::NotEstablished
        );
    }

    #[test]
    fn one_verdict_is_written_for_gates_claims_and_properties() {
        let all = [Verdict::Pass, Verdict::Fail, Verdict::NotEstablished];
        assert_eq!(
            all.map(Verdict::text),
            ["pass", "**FAIL**", "not established"]
        );
        assert_eq!(
            all.map(Verdict::claim_text),
            ["holds", "does not hold", "not established"]
        );
        assert_eq!(
            all.map(Verdict::property_text),
            ["holds", "misses", "not established"]
        );
        assert_eq!(all.map(Verdict::code), [1.0, 0.0, 0.5]);
        let json = serde_json::to_string(&all).unwrap();
        assert_eq!(json, r#"["pass","fail","not-established"]"#);
    }
}
