//! A ratio of two timings of a noisy machine, from paired timings, with a distribution-free
//! interval for its median.
//!
//! On a shared machine the load moves between two timings taken a minute apart, so a ratio of
//! two separate medians mixes the ratio sought with the change in load. Here every timing of
//! the numerator is taken right beside a timing of the denominator (the same work on one
//! thread and in the pool; gspm's step and the C loop's), and each pair gives its own ratio.
//! Of `n` such independent ratios, the smallest and the largest bracket their population
//! median with probability `1 - 2 / 2^n` (the order-statistic interval for a median: each
//! ratio falls on either side of it with probability 1/2), whatever their distribution. Six
//! pairs give 96.9 %, five 93.8 %.
//!
//! The verdict against a target is the harness's interval rule
//! ([`crate::evaluation::verdict::Limits::verdict`]): met only when the whole interval is on
//! the target's side, missed only when the whole interval is on the other side, and not
//! established when the interval straddles it.

use crate::evaluation::verdict::{Limits, Verdict};

/// The probability that the smallest and the largest of `pairs` independent ratios bracket
/// their population median: `1 - 2 (1/2)^pairs` (0 for a single pair).
pub fn coverage(pairs: usize) -> f64 {
    if pairs == 0 {
        return 0.0;
    }
    1.0 - 2.0 * 0.5f64.powi(pairs as i32)
}

/// A ratio from paired timings: the median of the per-pair ratios and the interval
/// `[low, high]` that brackets the population median with [`PairedRatio::coverage`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairedRatio {
    /// Median of the per-pair ratios `numerator / denominator`.
    pub median: f64,
    /// The smallest ratio.
    pub low: f64,
    /// The largest ratio.
    pub high: f64,
    /// Number of pairs.
    pub pairs: usize,
}

impl PairedRatio {
    /// The ratio from paired seconds `(numerator, denominator)`; `None` without a pair or with
    /// a timing that is not a positive finite number.
    pub fn from_pairs(pairs: &[(f64, f64)]) -> Option<Self> {
        let valid = |t: f64| t.is_finite() && t > 0.0;
        if pairs.is_empty() || !pairs.iter().all(|&(num, den)| valid(num) && valid(den)) {
            return None;
        }
        let mut ratios: Vec<f64> = pairs.iter().map(|&(num, den)| num / den).collect();
        ratios.sort_by(f64::total_cmp);
        let n = ratios.len();
        Some(Self {
            median: super::median(ratios.clone()),
            low: ratios[0],
            high: ratios[n - 1],
            pairs: n,
        })
    }

    /// The probability that `[low, high]` brackets the population median:
    /// `1 - 2 (1/2)^pairs` (0 for a single pair).
    pub fn coverage(&self) -> f64 {
        coverage(self.pairs)
    }

    /// The verdict on "a ratio of at least `target`" by the harness's interval rule
    /// ([`Limits::verdict`]): pass (met) when the whole interval is at or above it, fail
    /// (missed) when the whole interval is below it, not established when it straddles it.
    pub fn at_least(&self, target: f64) -> Verdict {
        self.within(Limits {
            min: Some(target),
            max: None,
        })
    }

    /// The verdict on "a ratio of at most `target`", by the same rule.
    pub fn at_most(&self, target: f64) -> Verdict {
        self.within(Limits {
            min: None,
            max: Some(target),
        })
    }

    fn within(&self, limits: Limits) -> Verdict {
        limits.verdict(self.median, Some((self.low, self.high)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ratio_is_the_median_of_the_paired_ratios() {
        // ratios 2, 1.5, 1.8, 1.6 (by hand): median (1.6 + 1.8) / 2 = 1.7
        let g = PairedRatio::from_pairs(&[(2.0, 1.0), (3.0, 2.0), (1.8, 1.0), (1.6, 1.0)]).unwrap();
        assert!((g.median - 1.7).abs() < 1e-15, "{g:?}");
        assert_eq!((g.low, g.high, g.pairs), (1.5, 2.0, 4));
        // odd count: the middle one
        let g = PairedRatio::from_pairs(&[(1.0, 1.0), (3.0, 1.0), (2.0, 1.0)]).unwrap();
        assert_eq!(g.median, 2.0);
    }

    #[test]
    fn pairs_are_ratios_of_their_own_timings() {
        // a load that doubles every timing of the second pair leaves its ratio at 2; the
        // ratio of the separate medians would not see the pairing
        let g = PairedRatio::from_pairs(&[(2.0, 1.0), (4.0, 2.0)]).unwrap();
        assert_eq!((g.low, g.high), (2.0, 2.0));
    }

    #[test]
    fn six_pairs_cover_the_median_with_96_9_percent() {
        let g = PairedRatio::from_pairs(&[(1.0, 1.0); 6]).unwrap();
        assert!((g.coverage() - 0.968_75).abs() < 1e-15);
        let five = PairedRatio::from_pairs(&[(1.0, 1.0); 5]).unwrap();
        assert!((five.coverage() - 0.9375).abs() < 1e-15);
        let one = PairedRatio::from_pairs(&[(1.0, 1.0)]).unwrap();
        assert_eq!(one.coverage(), 0.0, "one pair brackets nothing");
    }

    #[test]
    fn the_verdict_needs_the_whole_interval() {
        let g = |low: f64, high: f64| PairedRatio {
            median: 0.5 * (low + high),
            low,
            high,
            pairs: 6,
        };
        assert_eq!(g(1.7, 2.0).at_least(1.7), Verdict::Pass);
        assert_eq!(g(1.2, 1.69).at_least(1.7), Verdict::Fail);
        assert_eq!(g(1.6, 1.8).at_least(1.7), Verdict::NotEstablished);
        // an interval that reaches the target is not below it
        assert_eq!(g(1.6, 1.7).at_least(1.7), Verdict::NotEstablished);
        // at most: the mirror image
        assert_eq!(g(0.3, 0.5).at_most(0.5), Verdict::Pass);
        assert_eq!(g(0.51, 0.9).at_most(0.5), Verdict::Fail);
        assert_eq!(g(0.4, 0.6).at_most(0.5), Verdict::NotEstablished);
    }

    #[test]
    fn no_ratio_from_nothing_or_from_bad_timings() {
        assert_eq!(PairedRatio::from_pairs(&[]), None);
        assert_eq!(PairedRatio::from_pairs(&[(1.0, 0.0)]), None);
        assert_eq!(PairedRatio::from_pairs(&[(f64::NAN, 1.0)]), None);
        assert_eq!(PairedRatio::from_pairs(&[(1.0, -1.0)]), None);
    }
}
