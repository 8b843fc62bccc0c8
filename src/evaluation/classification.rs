//! The classification of runs, and the counts of runs by class and by cause.
//!
//! One run of the stability study is classified ([`classify`]) as
//!
//! - **broke down**: the run stopped with a [`crate::failure::SimulationFailure`] (non-finite
//!   value, negative density or pressure, tangled particles, vanishing CSPM denominator, or a
//!   physically impossible state: a speed, internal energy, pressure or energy drift beyond the
//!   scene's bounds, [`crate::integrator::bounds`]), or the harness caught a panic of the run
//!   ([`panicked`]), or it ended without a final state. The cause and the simulated time come
//!   from the failure.
//! - **oscillatory**: it reached its end time, but the total-variation excess of `rho` in the
//!   measurement window, `TV(rho_i) / TV(rho_exact(x_i)) - 1`
//!   ([`crate::problems::riemann_tube::measure`]), is above the limit, or could not be measured.
//! - **ok**: it reached its end time within the limit. Ok says nothing about accuracy: the
//!   reports show L1 beside the class.
//!
//! A run of the shock tube's step sweep is only survived or broke ([`survived`]). The classes
//! themselves ([`RunClass`], [`Breakdown`], [`Classification`]) are the vocabulary of
//! [`crate::measure::stability`].

use crate::integrator::run::RunRecord;
use crate::measure::stability::{Breakdown, Classification, NO_STATE_CAUSE, PANIC_CAUSE, RunClass};
use std::collections::BTreeMap;

/// The classification of a run that panicked inside the harness (against `tv_limit`).
pub fn panicked(tv_limit: f64) -> Classification {
    Classification {
        class: RunClass::BrokeDown,
        tv_excess: None,
        tv_limit,
        breakdown: Some(Breakdown {
            cause: PANIC_CAUSE,
            time: None,
        }),
    }
}

/// Classify `record`, whose measured TV excess of `rho` is `tv_excess` (ignored when the run
/// broke down), against `tv_limit`. A non-finite or missing excess of a finished run counts as
/// oscillatory: the run cannot be certified clean.
pub fn classify(record: &RunRecord, tv_excess: Option<f64>, tv_limit: f64) -> Classification {
    let broke = |cause, time| Classification {
        class: RunClass::BrokeDown,
        tv_excess: None,
        tv_limit,
        breakdown: Some(Breakdown { cause, time }),
    };
    if let Some(f) = &record.failure {
        return broke(f.cause.name(), Some(f.time).filter(|t| t.is_finite()));
    }
    if record.final_state.is_none() {
        return broke(NO_STATE_CAUSE, None);
    }
    let tv = tv_excess.filter(|v| v.is_finite());
    let class = match tv {
        Some(v) if v <= tv_limit => RunClass::Ok,
        _ => RunClass::Oscillatory,
    };
    Classification {
        class,
        tv_excess: tv,
        tv_limit,
        breakdown: None,
    }
}

/// Whether a run of the step sweep survived: it stopped without a classified failure.
pub fn survived(record: &RunRecord) -> bool {
    record.failure.is_none()
}

/// How many runs fall in each class, and how many of those that broke down panicked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClassCounts {
    /// Every run.
    pub total: usize,
    /// Ok.
    pub ok: usize,
    /// Oscillatory.
    pub oscillatory: usize,
    /// Broke down.
    pub broke_down: usize,
    /// Broke down by a panic caught by the harness.
    pub panics: usize,
}

impl ClassCounts {
    /// The counts over `runs`.
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a Classification>) -> Self {
        let mut n = Self::default();
        for c in runs {
            n.total += 1;
            match c.class {
                RunClass::Ok => n.ok += 1,
                RunClass::Oscillatory => n.oscillatory += 1,
                RunClass::BrokeDown => n.broke_down += 1,
            }
            if c.breakdown.as_ref().is_some_and(|b| b.cause == PANIC_CAUSE) {
                n.panics += 1;
            }
        }
        n
    }

    /// The count of `class`.
    pub fn of_class(&self, class: RunClass) -> usize {
        match class {
            RunClass::Ok => self.ok,
            RunClass::Oscillatory => self.oscillatory,
            RunClass::BrokeDown => self.broke_down,
        }
    }
}

/// The causes of breakdown over `runs` with how many runs each stopped, the most frequent
/// first (equal counts by name).
pub fn cause_counts<'a>(
    runs: impl IntoIterator<Item = &'a Classification>,
) -> Vec<(&'static str, usize)> {
    let mut causes: BTreeMap<&'static str, usize> = BTreeMap::new();
    for c in runs {
        if let Some(b) = &c.breakdown {
            *causes.entry(b.cause).or_default() += 1;
        }
    }
    let mut causes: Vec<(&'static str, usize)> = causes.into_iter().collect();
    causes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    causes
}

/// The fraction of `runs` whose class satisfies `f` (0 when there are none).
pub fn fraction<'a>(
    runs: impl IntoIterator<Item = &'a Classification>,
    f: impl Fn(RunClass) -> bool,
) -> f64 {
    let all: Vec<RunClass> = runs.into_iter().map(|c| c.class).collect();
    if all.is_empty() {
        return 0.0;
    }
    all.iter().filter(|c| f(**c)).count() as f64 / all.len() as f64
}

/// The worst class of `runs` (broke down when there are none).
pub fn worst<'a>(runs: impl IntoIterator<Item = &'a Classification>) -> RunClass {
    runs.into_iter()
        .map(|c| c.class)
        .max()
        .unwrap_or(RunClass::BrokeDown)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::failure::{FailureCause, SimulationFailure};
    use crate::particles::Particles;

    fn record(final_state: Option<Particles>, failure: Option<SimulationFailure>) -> RunRecord {
        RunRecord {
            final_state,
            snapshots: vec![],
            requested: vec![],
            snapshot_pairs: vec![],
            steps: 10,
            wall_seconds: 0.0,
            timing_repeats: 1,
            pair_interactions: 0,
            budgets: vec![],
            failure,
            last_good: None,
            crossings: Default::default(),
        }
    }

    #[test]
    fn a_finished_run_within_the_limit_is_ok() {
        let c = classify(&record(Some(Particles::zeros(3)), None), Some(0.05), 0.25);
        assert_eq!(c.class, RunClass::Ok);
        assert_eq!(c.tv_excess, Some(0.05));
        assert!(c.breakdown.is_none());
        // smearing gives a negative excess: still ok
        let c = classify(&record(Some(Particles::zeros(3)), None), Some(-0.3), 0.25);
        assert_eq!(c.class, RunClass::Ok);
    }

    #[test]
    fn a_finished_run_above_the_limit_is_oscillatory() {
        let c = classify(&record(Some(Particles::zeros(3)), None), Some(0.26), 0.25);
        assert_eq!(c.class, RunClass::Oscillatory);
        // exactly on the limit is still ok
        let c = classify(&record(Some(Particles::zeros(3)), None), Some(0.25), 0.25);
        assert_eq!(c.class, RunClass::Ok);
    }

    #[test]
    fn an_unmeasurable_excess_is_oscillatory_and_never_nan_in_the_record() {
        for tv in [None, Some(f64::NAN), Some(f64::INFINITY)] {
            let c = classify(&record(Some(Particles::zeros(3)), None), tv, 0.25);
            assert_eq!(c.class, RunClass::Oscillatory);
            assert_eq!(c.tv_excess, None);
        }
    }

    #[test]
    fn a_failed_run_broke_down_with_its_cause_and_time() {
        let failure = SimulationFailure {
            cause: FailureCause::NegativePressure,
            time: 0.0125,
            particle: 7,
            x: 0.1,
            value: -1e-3,
        };
        // the measured excess of a failed run is ignored
        let c = classify(&record(None, Some(failure)), Some(0.0), 0.25);
        assert_eq!(c.class, RunClass::BrokeDown);
        let b = c.breakdown.unwrap();
        assert_eq!((b.cause, b.time), ("negative-pressure", Some(0.0125)));
        assert_eq!(b.code(), "P");
        assert_eq!(b.describe(), "negative-pressure at t = 0.0125");
        assert_eq!(c.tv_excess, None);
        for (cause, code) in [
            (FailureCause::NonFinite, "N"),
            (FailureCause::NegativeDensity, "D"),
            (FailureCause::TangledParticles, "T"),
            (FailureCause::VanishingDenominator, "C"),
            (FailureCause::SmoothingLength, "H"),
            (FailureCause::RiemannSolver, "R"),
            (FailureCause::UnphysicalSpeed, "V"),
            (FailureCause::UnphysicalInternalEnergy, "E"),
            (FailureCause::UnphysicalPressure, "X"),
            (FailureCause::UnphysicalEnergyDrift, "W"),
        ] {
            let f = SimulationFailure { cause, ..failure };
            let c = classify(&record(None, Some(f)), None, 0.25);
            assert_eq!(c.breakdown.unwrap().code(), code);
        }
    }

    #[test]
    fn a_run_without_state_or_failure_and_a_panic_broke_down() {
        let c = classify(&record(None, None), Some(0.0), 0.25);
        assert_eq!(c.class, RunClass::BrokeDown);
        assert_eq!(c.breakdown.unwrap().cause, NO_STATE_CAUSE);
        let p = panicked(0.25);
        assert_eq!(p.class, RunClass::BrokeDown);
        assert_eq!(p.breakdown.as_ref().unwrap().describe(), "panic");
        assert_eq!(p.breakdown.unwrap().code(), "!");
    }

    fn ok(tv: f64) -> Classification {
        classify(&record(Some(Particles::zeros(3)), None), Some(tv), 0.25)
    }

    #[test]
    fn runs_are_counted_by_class_and_cause() {
        let f = |cause| Classification {
            class: RunClass::BrokeDown,
            tv_excess: None,
            tv_limit: 0.25,
            breakdown: Some(Breakdown { cause, time: None }),
        };
        let runs = [
            ok(0.1),
            ok(0.3),
            f("tangled-particles"),
            panicked(0.25),
            f("tangled-particles"),
            f("non-finite"),
            ok(0.0),
        ];
        let n = ClassCounts::of(&runs);
        assert_eq!(
            n,
            ClassCounts {
                total: 7,
                ok: 2,
                oscillatory: 1,
                broke_down: 4,
                panics: 1
            }
        );
        assert_eq!(n.of_class(RunClass::BrokeDown), 4);
        // the most frequent first, then by name
        assert_eq!(
            cause_counts(&runs),
            [("tangled-particles", 2), ("non-finite", 1), ("panic", 1)]
        );
        assert_eq!(fraction(&runs, |c| c == RunClass::Ok), 2.0 / 7.0);
        assert_eq!(fraction(&runs[..2], |c| c != RunClass::BrokeDown), 1.0);
        assert_eq!(fraction(&[], |_| true), 0.0);
        assert_eq!(worst(&runs[..2]), RunClass::Oscillatory);
        assert_eq!(worst(&runs), RunClass::BrokeDown);
        assert_eq!(worst(&[]), RunClass::BrokeDown);
    }

    #[test]
    fn a_step_sweep_run_survived_unless_it_failed() {
        assert!(survived(&record(Some(Particles::zeros(3)), None)));
        // a run without a final state but without a failure still survived the step sweep
        assert!(survived(&record(None, None)));
        let failure = SimulationFailure {
            cause: FailureCause::NonFinite,
            time: 0.1,
            particle: 0,
            x: 0.0,
            value: f64::NAN,
        };
        assert!(!survived(&record(None, Some(failure))));
    }
}
