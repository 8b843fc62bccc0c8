//! Error norms over particles (docs/conventions.md, section 3).
//!
//! `L1 = sum_i |q_i - q_exact(x_i)| V_i / sum_i V_i` with `V_i = m_i / rho_i`, the continuum L1
//! (a mean error per unit length) on uneven layouts; `L_inf = max_i |q_i - q_exact(x_i)|`.

use serde::{Deserialize, Serialize};

/// L1 and L∞ of one quantity over a set of particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorNorms {
    /// Volume-weighted mean absolute error.
    pub l1: f64,
    /// Largest absolute error.
    pub linf: f64,
}

/// A norm asked for over a region that holds no particle: an error, never a perfect score.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("no particle lies in the region measured")]
pub struct EmptyRegion;

/// Norms of `values - exact` weighted by `volume`, over the particles `selected` accepts.
///
/// # Errors
///
/// [`EmptyRegion`] when no particle is selected. A non-finite value makes both norms NaN, which
/// a gate then fails.
pub fn error_norms(
    values: &[f64],
    exact: &[f64],
    volume: &[f64],
    selected: impl Fn(usize) -> bool,
) -> Result<ErrorNorms, EmptyRegion> {
    let mut weighted = 0.0;
    let mut total_volume = 0.0;
    let mut linf: f64 = 0.0;
    let mut any = false;
    for i in 0..values.len() {
        if !selected(i) {
            continue;
        }
        any = true;
        let err = (values[i] - exact[i]).abs();
        weighted += err * volume[i];
        total_volume += volume[i];
        // `f64::max` drops NaN; keep it so a broken run cannot look accurate.
        linf = if err.is_nan() || linf.is_nan() {
            f64::NAN
        } else {
            linf.max(err)
        };
    }
    if !any {
        return Err(EmptyRegion);
    }
    Ok(ErrorNorms {
        l1: weighted / total_volume,
        linf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_mean_and_max() {
        let n = error_norms(&[1.0, 2.0, 4.0], &[1.0, 1.0, 1.0], &[1.0, 1.0, 2.0], |_| {
            true
        })
        .unwrap();
        assert!((n.l1 - (0.0 + 1.0 + 6.0) / 4.0).abs() < 1e-15);
        assert_eq!(n.linf, 3.0);
        let sub = error_norms(&[1.0, 2.0, 4.0], &[1.0, 1.0, 1.0], &[1.0, 1.0, 2.0], |i| {
            i < 2
        })
        .unwrap();
        assert_eq!(sub.l1, 0.5);
        assert_eq!(
            error_norms(&[1.0], &[1.0], &[1.0], |_| false),
            Err(EmptyRegion)
        );
    }

    #[test]
    fn nan_propagates() {
        let n = error_norms(&[f64::NAN, 1.0], &[0.0, 0.0], &[1.0, 1.0], |_| true).unwrap();
        assert!(n.l1.is_nan() && n.linf.is_nan());
    }
}
