//! Stability classification of one run: ok, oscillatory, or broke down (with cause and time).
//!
//! - **Broke down**: the run stopped with a [`SimulationFailure`] (non-finite value, negative
//!   density or pressure, tangled particles, vanishing CSPM denominator, or a physically
//!   impossible state: a speed, internal energy, pressure or energy drift beyond the scene's
//!   bounds, [`crate::integrator::bounds`]), or the harness caught
//!   a panic of the run, or it ended without a final state. The cause and the simulated time
//!   come from the failure.
//! - **Oscillatory**: it reached its end time, but the total-variation excess of `rho` in the
//!   measurement window, `TV(rho_i) / TV(rho_exact(x_i)) - 1`
//!   ([`crate::problems::riemann_tube::measure`]), is above the limit, or could not be measured.
//! - **Ok**: it reached its end time within the limit. Ok says nothing about accuracy: the
//!   reports show L1 beside the class.

use crate::integrator::run::RunRecord;
use serde::Serialize;

/// The three classes, ordered from best to worst.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunClass {
    /// Reached the end within the oscillation limit.
    Ok,
    /// Reached the end with a total-variation excess above the limit.
    Oscillatory,
    /// Stopped early.
    BrokeDown,
}

impl RunClass {
    /// Name in reports.
    pub fn name(self) -> &'static str {
        match self {
            RunClass::Ok => "ok",
            RunClass::Oscillatory => "oscillatory",
            RunClass::BrokeDown => "broke down",
        }
    }

    /// Number in metrics: 0 ok, 1 oscillatory, 2 broke down.
    pub fn code(self) -> f64 {
        match self {
            RunClass::Ok => 0.0,
            RunClass::Oscillatory => 1.0,
            RunClass::BrokeDown => 2.0,
        }
    }
}

/// Cause name of a run that panicked (caught by the harness).
pub const PANIC_CAUSE: &str = "panic";
/// Cause name of a run that ended without failure and without a final state (never expected).
pub const NO_STATE_CAUSE: &str = "no-final-state";

/// Why and when a run broke down.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakdown {
    /// [`crate::failure::FailureCause::name`], [`PANIC_CAUSE`] or [`NO_STATE_CAUSE`].
    pub cause: &'static str,
    /// Simulated time of the failing step (`None` when unknown, as for a panic).
    pub time: Option<f64>,
}

impl Breakdown {
    /// One letter for charts.
    pub fn code(&self) -> &'static str {
        match self.cause {
            "non-finite" => "N",
            "negative-density" => "D",
            "negative-pressure" => "P",
            "tangled-particles" => "T",
            "vanishing-cspm-denominator" => "C",
            "smoothing-length-not-converged" => "H",
            "riemann-solver" => "R",
            "unphysical-speed" => "V",
            "unphysical-internal-energy" => "E",
            "unphysical-pressure" => "X",
            "unphysical-energy-drift" => "W",
            PANIC_CAUSE => "!",
            _ => "?",
        }
    }

    /// `cause at t = ...` (or the cause alone when the time is unknown); never `NaN`.
    pub fn describe(&self) -> String {
        match self.time {
            Some(t) if t.is_finite() => format!("{} at t = {}", self.cause, short(t)),
            _ => self.cause.to_string(),
        }
    }
}

/// A number in at most 4 significant digits, without trailing zeros, for tables.
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return "failed".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

/// The class of one run and what it rests on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Classification {
    /// The class.
    pub class: RunClass,
    /// The measured TV excess of `rho` (`None` if the run broke down or it is not finite).
    pub tv_excess: Option<f64>,
    /// The limit it was compared with.
    pub tv_limit: f64,
    /// Why it broke down.
    pub breakdown: Option<Breakdown>,
}

impl Classification {
    /// A run that panicked inside the harness.
    pub fn panicked(tv_limit: f64) -> Self {
        Self {
            class: RunClass::BrokeDown,
            tv_excess: None,
            tv_limit,
            breakdown: Some(Breakdown {
                cause: PANIC_CAUSE,
                time: None,
            }),
        }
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

    /// The numbers the stability metrics report (`*.class`), as documented: 0, 1, 2.
    #[test]
    fn class_codes_are_the_documented_numbers() {
        let codes = [RunClass::Ok, RunClass::Oscillatory, RunClass::BrokeDown].map(RunClass::code);
        assert_eq!(codes, [0.0, 1.0, 2.0]);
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
        let p = Classification::panicked(0.25);
        assert_eq!(p.class, RunClass::BrokeDown);
        assert_eq!(p.breakdown.as_ref().unwrap().describe(), "panic");
        assert_eq!(p.breakdown.unwrap().code(), "!");
    }

    #[test]
    fn classes_order_from_best_to_worst() {
        assert!(RunClass::Ok < RunClass::Oscillatory);
        assert!(RunClass::Oscillatory < RunClass::BrokeDown);
    }

    #[test]
    fn short_numbers_never_say_nan() {
        assert_eq!(short(f64::NAN), "failed");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(0.012), "0.012");
        assert_eq!(short(1.25), "1.25");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(3.0), "3");
        assert_eq!(short(1.234e-5), "1.234e-5");
    }
}
