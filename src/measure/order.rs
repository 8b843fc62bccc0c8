//! Observed order of convergence from a refinement study.
//!
//! Given resolutions `h` (particle spacing, smoothing length, time step, ...)
//! and the matching error norms, [`observed_order`] fits the power law
//! `error = C * h^p` by linear least squares on
//! `ln(error) = intercept + slope * ln(h)`, so `slope` is the observed order
//! `p` and `intercept` is `ln C`.
//!
//! The least-squares problem is solved with a Householder QR factorisation
//! from `faer`; the slope's standard error comes from the residuals and the
//! `R` factor, and the 95% confidence interval uses the Student-t quantile
//! with `n - 2` degrees of freedom from `statrs`.

use faer::Mat;
use faer::prelude::SolveLstsq;
use statrs::distribution::{ContinuousCDF, StudentsT};

/// Result of fitting `ln(error) = intercept + slope * ln(h)`.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderFit {
    /// Observed order of convergence: the least-squares slope of
    /// `ln(error)` against `ln(h)`.
    pub slope: f64,
    /// Least-squares intercept, i.e. `ln C` in `error = C * h^slope`.
    pub intercept: f64,
    /// Two-sided 95% confidence interval of the slope,
    /// `slope ± t_{0.975, n-2} * std_error`.
    ///
    /// `None` when there are exactly two points: the line then passes
    /// through both points, there are no residual degrees of freedom and no
    /// uncertainty can be estimated from the data.
    pub ci95: Option<(f64, f64)>,
    /// Standard error of the slope estimated from the residuals,
    /// `sqrt(SSR / (n - 2) / Σ(ln h_i - mean)^2)`.
    ///
    /// `None` when there are exactly two points (see [`OrderFit::ci95`]).
    pub std_error: Option<f64>,
    /// Number of `(h, error)` pairs used in the fit.
    pub points: usize,
    /// Orders between consecutive points in input order,
    /// `ln(e_{k+1} / e_k) / ln(h_{k+1} / h_k)`; `points - 1` entries.
    ///
    /// An entry is `NaN` where two consecutive `h` values are equal (the
    /// ratio is undefined there), even though the overall fit may be fine.
    pub pairwise: Vec<f64>,
}

/// Why an order could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrderError {
    /// Fewer than two `(h, error)` pairs were given.
    #[error("need at least 2 points to fit an order, got {points}")]
    TooFewPoints {
        /// Number of points given.
        points: usize,
    },
    /// `h` and `error` have different lengths.
    #[error("length mismatch: {h_len} resolutions but {error_len} errors")]
    LengthMismatch {
        /// Length of the `h` slice.
        h_len: usize,
        /// Length of the `error` slice.
        error_len: usize,
    },
    /// A resolution is NaN, infinite, zero or negative.
    #[error("h[{index}] = {value} is not a finite positive number")]
    InvalidResolution {
        /// Index of the offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// An error value is NaN, infinite, zero or negative.
    #[error("error[{index}] = {value} is not a finite positive number")]
    InvalidError {
        /// Index of the offending entry.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// All resolutions are equal, so the slope is undetermined.
    #[error("all {points} resolutions are equal (h = {h}); the order is undetermined")]
    DegenerateResolutions {
        /// Number of points given.
        points: usize,
        /// The common resolution.
        h: f64,
    },
}

/// Fits the observed order of convergence `p` in `error ≈ C * h^p`.
///
/// `h[i]` and `error[i]` belong together; any order of the pairs is
/// accepted (the fit does not depend on it, [`OrderFit::pairwise`] follows
/// the input order).
///
/// # Errors
///
/// * [`OrderError::LengthMismatch`] if the slices differ in length;
/// * [`OrderError::TooFewPoints`] if there are fewer than two pairs;
/// * [`OrderError::InvalidResolution`] / [`OrderError::InvalidError`] for the
///   first (lowest-index) value that is not finite and strictly positive;
/// * [`OrderError::DegenerateResolutions`] if every `h` is the same.
///
/// # Panics
///
/// Never: the only internal `expect` builds a Student-t distribution with
/// `n - 2 >= 1` degrees of freedom, which is always valid.
pub fn observed_order(h: &[f64], error: &[f64]) -> Result<OrderFit, OrderError> {
    if h.len() != error.len() {
        return Err(OrderError::LengthMismatch {
            h_len: h.len(),
            error_len: error.len(),
        });
    }
    let n = h.len();
    if n < 2 {
        return Err(OrderError::TooFewPoints { points: n });
    }
    for (index, (&hv, &ev)) in h.iter().zip(error).enumerate() {
        if !(hv.is_finite() && hv > 0.0) {
            return Err(OrderError::InvalidResolution { index, value: hv });
        }
        if !(ev.is_finite() && ev > 0.0) {
            return Err(OrderError::InvalidError { index, value: ev });
        }
    }
    if h.iter().all(|&v| v == h[0]) {
        return Err(OrderError::DegenerateResolutions { points: n, h: h[0] });
    }

    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = error.iter().map(|v| v.ln()).collect();

    // Centre ln(h) so that the two design columns are orthogonal: this keeps
    // the QR well conditioned even when ln(h) is far from zero.
    let x_mean = x.iter().sum::<f64>() / n as f64;
    let design = Mat::<f64>::from_fn(n, 2, |i, j| if j == 0 { 1.0 } else { x[i] - x_mean });
    let rhs = Mat::<f64>::from_fn(n, 1, |i, _| y[i]);
    let qr = design.qr();
    let coef = qr.solve_lstsq(&rhs);
    let centred_intercept = coef[(0, 0)];
    let slope = coef[(1, 0)];
    let intercept = centred_intercept - slope * x_mean;

    // |R[1,1]|^2 = Σ(x_i - mean)^2 because the columns are orthogonal, and
    // Var(slope) = σ² [(RᵀR)⁻¹]₁₁ = σ² / R[1,1]².
    let r11 = qr.thin_R()[(1, 1)];

    let std_error = if n > 2 {
        let dof = (n - 2) as f64;
        let ssr: f64 = x
            .iter()
            .zip(&y)
            .map(|(&xi, &yi)| {
                let r = yi - (centred_intercept + slope * (xi - x_mean));
                r * r
            })
            .sum();
        Some((ssr / dof).sqrt() / r11.abs())
    } else {
        None
    };
    let ci95 = std_error.map(|se| {
        let t = StudentsT::new(0.0, 1.0, (n - 2) as f64)
            .expect("n - 2 >= 1 degrees of freedom is a valid Student-t")
            .inverse_cdf(0.975);
        (slope - t * se, slope + t * se)
    });

    let pairwise = (0..n - 1)
        .map(|k| {
            let dx = x[k + 1] - x[k];
            if dx == 0.0 {
                f64::NAN
            } else {
                (y[k + 1] - y[k]) / dx
            }
        })
        .collect();

    Ok(OrderFit {
        slope,
        intercept,
        ci95,
        std_error,
        points: n,
        pairwise,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use proptest::prelude::*;

    fn power_law(c: f64, p: f64, h: &[f64]) -> Vec<f64> {
        h.iter().map(|&v| c * v.powf(p)).collect()
    }

    fn halvings(h0: f64, n: usize) -> Vec<f64> {
        (0..n).map(|k| h0 / 2f64.powi(k as i32)).collect()
    }

    /// Deterministic uniform numbers in [-1, 1) (64-bit LCG, top 53 bits).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    #[test]
    fn exact_power_law_recovers_order() {
        let h = halvings(0.1, 6);
        let e = power_law(3.7, 2.0, &h);
        let fit = observed_order(&h, &e).unwrap();
        assert_abs_diff_eq!(fit.slope, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(fit.intercept, 3.7f64.ln(), epsilon = 1e-12);
        assert_eq!(fit.points, 6);
        let se = fit.std_error.unwrap();
        assert!(se < 1e-12, "std error {se}");
        let (lo, hi) = fit.ci95.unwrap();
        assert!(lo <= fit.slope && fit.slope <= hi);
        assert!(hi - lo < 1e-11, "CI width {}", hi - lo);
        assert_eq!(fit.pairwise.len(), 5);
        for p in &fit.pairwise {
            assert_abs_diff_eq!(*p, 2.0, epsilon = 1e-12);
        }
    }

    /// h = 1, 2, 4, 8, 16 with errors h^2 times 1, 1, 1.1, 1, 1: in `x = ln h` (0, a, .., 4a,
    /// `a = ln 2`) the data are `2x` plus `d = ln 1.1` at the middle point, which has
    /// `x - mean = 0`, so the slope stays 2. The residuals about the fit are `-d/5` four times
    /// and `4d/5`, `SSR = 4 d^2 / 5` on 3 degrees of freedom, `sum (x - mean)^2 = 10 a^2`, so the
    /// standard error is `sqrt(4 d^2 / 15) / (sqrt(10) a) = 2 d / (sqrt(150) a)`; Student's t at
    /// 0.975 with 3 degrees of freedom is 3.182446305284 (tables), the interval `2 -/+ t se`.
    #[test]
    fn a_perturbed_point_gives_the_hand_computed_interval() {
        let h = [1.0, 2.0, 4.0, 8.0, 16.0];
        let fit = observed_order(&h, &[1.0, 4.0, 17.6, 64.0, 256.0]).unwrap();
        let se = 2.0 * 1.1f64.ln() / (150f64.sqrt() * 2f64.ln());
        assert_abs_diff_eq!(fit.slope, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(fit.std_error.unwrap(), se, epsilon = 1e-12);
        let t = 3.182_446_305_284;
        let (lo, hi) = fit.ci95.unwrap();
        assert_abs_diff_eq!(lo, 2.0 - t * se, epsilon = 1e-11);
        assert_abs_diff_eq!(hi, 2.0 + t * se, epsilon = 1e-11);
    }

    #[test]
    fn two_points_give_exact_slope_and_no_interval() {
        let fit = observed_order(&[0.1, 0.05], &[1e-2, 2.5e-3]).unwrap();
        assert_abs_diff_eq!(fit.slope, 2.0, epsilon = 1e-12);
        assert_eq!(fit.ci95, None);
        assert_eq!(fit.std_error, None);
        assert_eq!(fit.pairwise.len(), 1);
        assert_abs_diff_eq!(fit.pairwise[0], 2.0, epsilon = 1e-12);
    }

    #[test]
    fn noisy_power_law_interval_contains_true_order() {
        let true_order = 1.5;
        let h = halvings(0.2, 8);
        let mut rng = Lcg(0x5eed_1234);
        let e: Vec<f64> = power_law(0.8, true_order, &h)
            .into_iter()
            .map(|v| v * (0.1 * rng.next()).exp())
            .collect();
        let fit = observed_order(&h, &e).unwrap();
        let (lo, hi) = fit.ci95.unwrap();
        assert!(lo < true_order && true_order < hi, "CI ({lo}, {hi})");
        assert!(fit.std_error.unwrap() > 0.0);
        // The noise is small: the interval is informative, not huge.
        assert!(hi - lo < 0.3, "CI width {}", hi - lo);
        assert!((fit.slope - true_order).abs() < 0.1);
    }

    #[test]
    fn matches_textbook_regression_with_t_quantile() {
        // ln e against ln h by hand: x = ln h, y = ln e.
        let h = [1.0, 0.5, 0.25, 0.125];
        let e = [1.0, 0.3, 0.05, 0.02];
        let fit = observed_order(&h, &e).unwrap();
        let x: Vec<f64> = h.iter().map(|v: &f64| v.ln()).collect();
        let y: Vec<f64> = e.iter().map(|v: &f64| v.ln()).collect();
        let n = 4.0;
        let xm = x.iter().sum::<f64>() / n;
        let ym = y.iter().sum::<f64>() / n;
        let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - xm) * (b - ym)).sum();
        let slope = sxy / sxx;
        let icpt = ym - slope * xm;
        let ssr: f64 = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (b - icpt - slope * a).powi(2))
            .sum();
        let se = (ssr / (n - 2.0) / sxx).sqrt();
        // t_{0.975, 2} = 4.302652729911275
        let t = 4.302_652_729_911_275;
        assert_abs_diff_eq!(fit.slope, slope, epsilon = 1e-12);
        assert_abs_diff_eq!(fit.intercept, icpt, epsilon = 1e-12);
        assert_abs_diff_eq!(fit.std_error.unwrap(), se, epsilon = 1e-12);
        let (lo, hi) = fit.ci95.unwrap();
        assert_abs_diff_eq!(lo, slope - t * se, epsilon = 1e-9);
        assert_abs_diff_eq!(hi, slope + t * se, epsilon = 1e-9);
    }

    #[test]
    fn rejects_bad_input_with_index_and_value() {
        assert_eq!(
            observed_order(&[0.1], &[0.1]),
            Err(OrderError::TooFewPoints { points: 1 })
        );
        assert_eq!(
            observed_order(&[], &[]),
            Err(OrderError::TooFewPoints { points: 0 })
        );
        assert_eq!(
            observed_order(&[0.1, 0.2], &[0.1]),
            Err(OrderError::LengthMismatch {
                h_len: 2,
                error_len: 1
            })
        );
        let err = observed_order(&[0.1, -0.2, 0.3], &[1.0, 1.0, 1.0]).unwrap_err();
        assert_eq!(
            err,
            OrderError::InvalidResolution {
                index: 1,
                value: -0.2
            }
        );
        assert_eq!(
            err.to_string(),
            "h[1] = -0.2 is not a finite positive number"
        );
        let err = observed_order(&[0.1, 0.2, 0.3], &[1.0, 1.0, 0.0]).unwrap_err();
        assert_eq!(
            err,
            OrderError::InvalidError {
                index: 2,
                value: 0.0
            }
        );
        assert!(err.to_string().contains("error[2] = 0"));
        assert!(matches!(
            observed_order(&[f64::INFINITY, 0.2], &[1.0, 1.0]),
            Err(OrderError::InvalidResolution { index: 0, .. })
        ));
        match observed_order(&[0.1, 0.2], &[1.0, f64::NAN]) {
            Err(OrderError::InvalidError { index: 1, value }) => assert!(value.is_nan()),
            other => panic!("unexpected {other:?}"),
        }
        assert_eq!(
            observed_order(&[0.1, 0.1, 0.1], &[1.0, 2.0, 3.0]),
            Err(OrderError::DegenerateResolutions { points: 3, h: 0.1 })
        );
    }

    #[test]
    fn repeated_resolution_gives_nan_pairwise_but_valid_fit() {
        let h = [0.1, 0.1, 0.05];
        let e = [1e-2, 1.1e-2, 2.5e-3];
        let fit = observed_order(&h, &e).unwrap();
        assert!(fit.pairwise[0].is_nan());
        assert!(fit.pairwise[1].is_finite());
        assert!(fit.slope.is_finite());
        assert!(fit.ci95.is_some());
    }

    proptest! {
        #[test]
        fn recovers_random_power_laws(
            order in 0.25f64..6.0,
            ln_c in -10.0f64..10.0,
            h0 in 1e-3f64..1.0,
            ratio in 1.2f64..4.0,
            n in 2usize..10,
        ) {
            let h: Vec<f64> = (0..n).map(|k| h0 / ratio.powi(k as i32)).collect();
            let e: Vec<f64> = h.iter().map(|&v| (ln_c + order * v.ln()).exp()).collect();
            let fit = observed_order(&h, &e).unwrap();
            prop_assert!((fit.slope - order).abs() < 1e-9, "slope {} vs {}", fit.slope, order);
            prop_assert!((fit.intercept - ln_c).abs() < 1e-8, "intercept {} vs {}", fit.intercept, ln_c);
            prop_assert_eq!(fit.pairwise.len(), n - 1);
            for p in &fit.pairwise {
                prop_assert!((p - order).abs() < 1e-8);
            }
            match fit.ci95 {
                None => prop_assert_eq!(n, 2),
                Some((lo, hi)) => {
                    prop_assert!(lo <= fit.slope && fit.slope <= hi);
                    prop_assert!(hi - lo < 1e-8, "CI width {}", hi - lo);
                }
            }
        }

        #[test]
        fn fit_ignores_point_order(
            order in 0.5f64..4.0,
            seed in any::<u64>(),
            n in 3usize..9,
        ) {
            let h = halvings(0.3, n);
            let mut rng = Lcg(seed);
            let e: Vec<f64> = power_law(2.0, order, &h)
                .into_iter()
                .map(|v| v * (0.2 * rng.next()).exp())
                .collect();
            let fwd = observed_order(&h, &e).unwrap();
            let hr: Vec<f64> = h.iter().rev().copied().collect();
            let er: Vec<f64> = e.iter().rev().copied().collect();
            let rev = observed_order(&hr, &er).unwrap();
            prop_assert!((fwd.slope - rev.slope).abs() < 1e-10);
            prop_assert!((fwd.intercept - rev.intercept).abs() < 1e-10);
            let (a, b) = (fwd.std_error.unwrap(), rev.std_error.unwrap());
            prop_assert!((a - b).abs() <= 1e-10 * (1.0 + a));
        }
    }
}
