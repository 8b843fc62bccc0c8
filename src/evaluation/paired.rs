//! A paired comparison of two settings of one method: the ratio of their errors at each
//! setting of a sweep where both were measured (the same problem at the same resolution),
//! summarised by the geometric mean with a 95 % interval (Student t on the logarithms), and
//! judged by the one interval rule ([`Limits::verdict`]) against a ratio of one.
//!
//! The interval is the spread of the ratio over the paired settings (resolutions), not a
//! run-to-run noise: a deterministic run has none. A ratio that changes with the resolution
//! widens it, so that a comparison holds only where the settings agree.

use super::verdict::{Limits, Verdict};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// The ratio `challenger / incumbent` of the errors over paired settings.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedRatio {
    /// The geometric mean of the paired ratios (NaN without a pair).
    pub ratio: f64,
    /// Its 95 % interval (Student t on the logarithms, `n - 1` degrees of freedom); NaN ends
    /// with fewer than two pairs.
    pub ci95: (f64, f64),
    /// The paired ratios, in the order given.
    pub ratios: Vec<f64>,
}

impl PairedRatio {
    /// The ratio of `(incumbent, challenger)` errors over every pair whose both errors are
    /// finite and positive (a pair with a missing or zero error is left out).
    pub fn of(pairs: &[(f64, f64)]) -> Self {
        let ratios: Vec<f64> = pairs
            .iter()
            .filter(|(a, b)| *a > 0.0 && *b > 0.0 && a.is_finite() && b.is_finite())
            .map(|(a, b)| b / a)
            .collect();
        let logs: Vec<f64> = ratios.iter().map(|r| r.ln()).collect();
        let n = logs.len();
        if n == 0 {
            return Self {
                ratio: f64::NAN,
                ci95: (f64::NAN, f64::NAN),
                ratios,
            };
        }
        let mean = logs.iter().sum::<f64>() / n as f64;
        let half = if n < 2 {
            f64::NAN
        } else {
            let var = logs.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let t = StudentsT::new(0.0, 1.0, (n - 1) as f64)
                .expect("at least one degree of freedom")
                .inverse_cdf(0.975);
            t * (var / n as f64).sqrt()
        };
        Self {
            ratio: mean.exp(),
            ci95: ((mean - half).exp(), (mean + half).exp()),
            ratios,
        }
    }

    /// Whether the incumbent's error is the lower one, by the interval rule: the whole
    /// interval of the ratio above one holds, the whole interval below one fails (the
    /// challenger is established lower), anything else (or no interval) is not established.
    pub fn incumbent_lower(&self) -> Verdict {
        let above_one = Limits {
            min: Some(1.0),
            max: None,
        };
        if self.ratio.is_nan() {
            return Verdict::NotEstablished;
        }
        above_one.verdict(self.ratio, Some(self.ci95))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ratio_and_its_interval_by_hand() {
        // ratios 2 and 8: logs ln 2, 3 ln 2; mean 2 ln 2 (ratio 4); s = sqrt(2) ln 2;
        // t(0.975, 1) = 12.706: half-width 12.706 ln 2
        let r = PairedRatio::of(&[(1.0, 2.0), (1.0, 8.0)]);
        assert!((r.ratio - 4.0).abs() < 1e-12);
        let half = 12.706_204_736 * std::f64::consts::LN_2;
        assert!((r.ci95.0.ln() - (2.0 * std::f64::consts::LN_2 - half)).abs() < 1e-6);
        assert!((r.ci95.1.ln() - (2.0 * std::f64::consts::LN_2 + half)).abs() < 1e-6);
        // the wide interval straddles one: not established, though every ratio is above one
        assert_eq!(r.incumbent_lower(), Verdict::NotEstablished);
    }

    #[test]
    fn consistent_ratios_decide_and_straddling_ones_do_not() {
        let higher = PairedRatio::of(&[(1.0, 1.5), (2.0, 3.1), (4.0, 5.9)]);
        assert_eq!(higher.incumbent_lower(), Verdict::Pass);
        let lower = PairedRatio::of(&[(1.5, 1.0), (3.1, 2.0), (5.9, 4.0)]);
        assert_eq!(lower.incumbent_lower(), Verdict::Fail);
        let mixed = PairedRatio::of(&[(1.0, 1.2), (1.0, 0.8), (1.0, 1.1)]);
        assert_eq!(mixed.incumbent_lower(), Verdict::NotEstablished);
    }

    #[test]
    fn missing_errors_are_left_out_and_too_few_pairs_establish_nothing() {
        let r = PairedRatio::of(&[(1.0, f64::NAN), (0.0, 1.0), (1.0, 2.0)]);
        assert_eq!(r.ratios, vec![2.0]);
        assert!(r.ci95.0.is_nan());
        assert_eq!(r.incumbent_lower(), Verdict::NotEstablished);
        assert_eq!(
            PairedRatio::of(&[]).incumbent_lower(),
            Verdict::NotEstablished
        );
    }
}
