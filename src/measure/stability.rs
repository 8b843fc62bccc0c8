//! The vocabulary of a run's stability class: ok, oscillatory, or broke down (with cause and
//! time), and the short numbers the stability tables write. Which class a run falls in is
//! decided by [`crate::evaluation::classification::classify`], which documents the rule.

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

#[cfg(test)]
mod tests {
    use super::*;

    /// The numbers the stability metrics report (`*.class`), as documented: 0, 1, 2.
    #[test]
    fn class_codes_are_the_documented_numbers() {
        let codes = [RunClass::Ok, RunClass::Oscillatory, RunClass::BrokeDown].map(RunClass::code);
        assert_eq!(codes, [0.0, 1.0, 2.0]);
    }

    #[test]
    fn a_breakdown_is_described_with_its_time_when_known() {
        let b = Breakdown {
            cause: "negative-pressure",
            time: Some(0.0125),
        };
        assert_eq!(b.code(), "P");
        assert_eq!(b.describe(), "negative-pressure at t = 0.0125");
        let b = Breakdown {
            cause: PANIC_CAUSE,
            time: None,
        };
        assert_eq!((b.code(), b.describe().as_str()), ("!", "panic"));
        let b = Breakdown {
            cause: "non-finite",
            time: Some(f64::NAN),
        };
        assert_eq!(b.describe(), "non-finite");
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
