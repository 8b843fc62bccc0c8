//! Static particle estimates of a field `f` and its derivative `df/dx` (paper section 2-3, 5.1).
//!
//! Given particle positions, volumes `V_j = m_j / rho_j`, smoothing lengths and values `f_j`,
//! [`estimate`] computes at every particle:
//!
//! - **SPH** (eqs 1-2): `<f>_i = sum_j V_j f_j W_ij` and `<f_x>_i = sum_j V_j f_j dW_ij/dx_i`.
//!   The sums run over all particles including `j = i` (the self term of `W` is `W(0)`).
//! - **CSPM** (eqs 8-9): `<f>_i = sum_j V_j f_j W_ij / sum_j V_j W_ij` and
//!   `<f_x>_i = sum_j V_j (f_j - f_i) W_ij,x / sum_j V_j (x_j - x_i) W_ij,x` with
//!   `W_ij,x = dW_ij/dx_j`.
//! - **GSPM, static reading**. The paper shows "GSPM" estimates of a fixed function in its
//!   figures 3-4 but defines GSPM only for the flow equations (eqs 18-23). Without motion the
//!   Godunov idea reduces to: evaluate the CSPM sums with *interface* quantities in place of
//!   the neighbour's. The interface sits at `x*_ij - x_i = (x_j - x_i) V_i / (V_i + V_j)`
//!   (eq. 18 without the `v* dt` term), carries the volume `m*_ij / rho*_ij = (V_i + V_j) / 2`
//!   (eqs 19-20), and the value `f*_ij = (f_i + f_j) / 2`: the acoustic Riemann solution of
//!   eqs 15-16 for equal impedances with no second field to couple to, which is the arithmetic
//!   mean. Hence
//!   `<f>_i = sum_j V*_ij f*_ij W_ij / sum_j V*_ij W_ij` and
//!   `<f_x>_i = sum_j V*_ij (f*_ij - f_i) W_ij,x / sum_j V*_ij (x*_ij - x_i) W_ij,x`.
//!   Honest consequence: on a uniform layout `f*_ij - f_i` and `x*_ij - x_i` are both exactly
//!   half of the CSPM differences, so the static GSPM derivative *equals* the CSPM one; the
//!   value estimate is a smoother (the mean of neighbour pairs) than CSPM's. Any advantage the
//!   paper shows for GSPM over CSPM on a fixed function cannot come from this reading. On
//!   unequal volumes the mean value sits at the midpoint while eq. (18) puts the interface at
//!   the volume-weighted point, so the static GSPM derivative is then *not* exact for linear
//!   fields (CSPM's is, on any layout).
//!
//! CSPM-type denominators vanish for a particle without neighbours on both sides in reach;
//! [`estimate`] refuses to divide by a denominator below [`MIN_CSPM_DENOMINATOR`].

use super::Scheme;
pub use crate::failure::MIN_CSPM_DENOMINATOR;
use crate::kernel;
use crate::neighbors::PairList;

/// Field values and derivatives at the particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Estimated `f` at each particle.
    pub f: Vec<f64>,
    /// Estimated `df/dx` at each particle.
    pub fx: Vec<f64>,
}

/// A CSPM-type denominator too small to divide by.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "vanishing CSPM denominator {value:.3e} at particle {particle} (x = {x}): too few neighbours in its support"
)]
pub struct VanishingDenominator {
    /// Index of the particle.
    pub particle: usize,
    /// Its position.
    pub x: f64,
    /// The denominator found.
    pub value: f64,
}

/// Estimate `f` and `df/dx` at every particle by `method` (see the module docs for the formulas).
///
/// `pairs` must hold every interacting pair once (from [`crate::neighbors::NeighborSearch`]);
/// the kernel of a pair uses `h_ij = (h_i + h_j) / 2`.
pub fn estimate(
    method: Scheme,
    x: &[f64],
    volume: &[f64],
    h: &[f64],
    f: &[f64],
    pairs: &PairList,
) -> Result<Estimate, VanishingDenominator> {
    let n = x.len();
    // Self terms: W(0) for the value sums; the gradient's self term is zero.
    let mut num_f: Vec<f64> = (0..n)
        .map(|i| volume[i] * f[i] * kernel::w(0.0, h[i]))
        .collect();
    let mut den_f: Vec<f64> = (0..n).map(|i| volume[i] * kernel::w(0.0, h[i])).collect();
    let mut num_fx = vec![0.0; n];
    let mut den_fx = vec![0.0; n];
    for (&a, &b) in pairs.i().iter().zip(pairs.j()) {
        let (i, j) = (a as usize, b as usize);
        let hij = 0.5 * (h[i] + h[j]);
        // dwi = dW_ij/dx_i; W_ij,x (= dW_ij/dx_j) = -dwi; W_ji,x = dwi.
        let (wij, dwi) = kernel::w_and_dw_dx(x[i] - x[j], hij);
        match method {
            // GSPH interpolates as SPH does (its summation density, eq. 52)
            Scheme::Sph | Scheme::Gsph => {
                num_f[i] += volume[j] * f[j] * wij;
                num_f[j] += volume[i] * f[i] * wij;
                num_fx[i] += volume[j] * f[j] * dwi;
                num_fx[j] -= volume[i] * f[i] * dwi;
            }
            Scheme::Cspm => {
                num_f[i] += volume[j] * f[j] * wij;
                num_f[j] += volume[i] * f[i] * wij;
                den_f[i] += volume[j] * wij;
                den_f[j] += volume[i] * wij;
                let df = f[j] - f[i];
                let dx = x[j] - x[i];
                num_fx[i] -= volume[j] * df * dwi;
                num_fx[j] -= volume[i] * df * dwi;
                den_fx[i] -= volume[j] * dx * dwi;
                den_fx[j] -= volume[i] * dx * dwi;
            }
            Scheme::Gspm => {
                let v_star = 0.5 * (volume[i] + volume[j]);
                let f_star = 0.5 * (f[i] + f[j]);
                let dx = x[j] - x[i];
                let share_i = volume[i] / (volume[i] + volume[j]);
                num_f[i] += v_star * f_star * wij;
                num_f[j] += v_star * f_star * wij;
                den_f[i] += v_star * wij;
                den_f[j] += v_star * wij;
                // interface offsets: x*_ij - x_i = dx share_i, x*_ji - x_j = -dx (1 - share_i)
                num_fx[i] -= v_star * (f_star - f[i]) * dwi;
                num_fx[j] += v_star * (f_star - f[j]) * dwi;
                den_fx[i] -= v_star * dx * share_i * dwi;
                den_fx[j] -= v_star * dx * (1.0 - share_i) * dwi;
            }
        }
    }
    if matches!(method, Scheme::Sph | Scheme::Gsph) {
        return Ok(Estimate {
            f: num_f,
            fx: num_fx,
        });
    }
    let mut out = Estimate {
        f: vec![0.0; n],
        fx: vec![0.0; n],
    };
    for i in 0..n {
        if den_fx[i].abs() < MIN_CSPM_DENOMINATOR {
            return Err(VanishingDenominator {
                particle: i,
                x: x[i],
                value: den_fx[i],
            });
        }
        out.f[i] = num_f[i] / den_f[i];
        out.fx[i] = num_fx[i] / den_fx[i];
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::{NeighborSearch, SearchMethod};
    use proptest::prelude::*;

    fn run(method: Scheme, x: &[f64], vol: &[f64], h: f64, f: &[f64]) -> Estimate {
        let hs = vec![h; x.len()];
        let mut pairs = PairList::default();
        NeighborSearch::new(SearchMethod::Sorted).find(x, &hs, &mut pairs);
        estimate(method, x, vol, &hs, f, &pairs).expect("denominators are fine here")
    }

    /// A layout on [-1, 1]: cell centres, each moved by up to `jitter` of a cell.
    fn layout(n: usize, jitter: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let dx = 2.0 / n as f64;
        let x: Vec<f64> = (0..n)
            .map(|k| -1.0 + (k as f64 + 0.5 + jitter.get(k).copied().unwrap_or(0.0)) * dx)
            .collect();
        // volumes from the cell each particle owns (midpoints to neighbours)
        let vol = (0..n)
            .map(|k| {
                let left = if k == 0 {
                    -1.0
                } else {
                    0.5 * (x[k - 1] + x[k])
                };
                let right = if k == n - 1 {
                    1.0
                } else {
                    0.5 * (x[k] + x[k + 1])
                };
                right - left
            })
            .collect();
        (x, vol)
    }

    proptest! {
        #[test]
        fn cspm_derivative_is_exact_for_linear_fields(
            jitter in prop::collection::vec(-0.3f64..0.3, 40),
            slope in -5.0f64..5.0, offset in -3.0f64..3.0, h_ratio in 1.0f64..2.0,
        ) {
            let (x, vol) = layout(40, &jitter);
            let f: Vec<f64> = x.iter().map(|x| offset + slope * x).collect();
            let est = run(Scheme::Cspm, &x, &vol, h_ratio * 0.05, &f);
            for (i, fx) in est.fx.iter().enumerate() {
                prop_assert!((fx - slope).abs() < 1e-12 * (1.0 + slope.abs()),
                    "fx[{}] = {} for slope {}", i, fx, slope);
            }
        }

        #[test]
        fn gspm_derivative_is_exact_for_linear_fields_on_equal_volumes(
            slope in -5.0f64..5.0, offset in -3.0f64..3.0, h_ratio in 1.0f64..2.0,
        ) {
            let (x, vol) = layout(40, &[]);
            let f: Vec<f64> = x.iter().map(|x| offset + slope * x).collect();
            let est = run(Scheme::Gspm, &x, &vol, h_ratio * 0.05, &f);
            for (i, fx) in est.fx.iter().enumerate() {
                prop_assert!((fx - slope).abs() < 1e-12 * (1.0 + slope.abs()),
                    "fx[{}] = {} for slope {}", i, fx, slope);
            }
        }

        #[test]
        fn cspm_reproduces_constants_exactly(
            jitter in prop::collection::vec(-0.3f64..0.3, 40), value in -3.0f64..3.0,
        ) {
            let (x, vol) = layout(40, &jitter);
            let f = vec![value; 40];
            let est = run(Scheme::Cspm, &x, &vol, 0.075, &f);
            for fi in &est.f {
                prop_assert!((fi - value).abs() < 1e-12 * (1.0 + value.abs()));
            }
        }
    }

    #[test]
    fn cspm_value_is_exact_for_linear_fields_on_symmetric_interior_stencils() {
        let (x, vol) = layout(40, &[]);
        let f: Vec<f64> = x.iter().map(|x| 0.3 + 2.0 * x).collect();
        let est = run(Scheme::Cspm, &x, &vol, 0.075, &f);
        // interior: support 2h = 0.15 does not reach the boundary
        for (i, (estimated, exact)) in est.f.iter().zip(&f).enumerate().take(37).skip(3) {
            assert!(
                (estimated - exact).abs() < 1e-12,
                "f[{i}] = {estimated} vs {exact}"
            );
        }
    }

    #[test]
    fn sph_misses_linear_fields_at_the_boundary() {
        let (x, vol) = layout(40, &[]);
        let f: Vec<f64> = x.iter().map(|x| 0.3 + 2.0 * x).collect();
        let est = run(Scheme::Sph, &x, &vol, 0.075, &f);
        assert!(
            (est.fx[0] - 2.0).abs() > 0.5,
            "SPH boundary derivative {} should be off",
            est.fx[0]
        );
        assert!(
            (est.f[0] - f[0]).abs() > 0.1,
            "SPH boundary value {} should be off",
            est.f[0]
        );
    }

    /// The interface value (the mean) sits at the midpoint while eq. (18) puts the interface
    /// at the volume-weighted point: on unequal volumes the static GSPM derivative of a linear
    /// field is not exact. This documents the paper's inconsistency rather than hiding it.
    #[test]
    fn gspm_derivative_is_not_linear_exact_on_unequal_volumes() {
        let jitter: Vec<f64> = (0..40)
            .map(|k| if k % 2 == 0 { 0.2 } else { -0.1 })
            .collect();
        let (x, vol) = layout(40, &jitter);
        let f: Vec<f64> = x.iter().map(|x| 2.0 * x).collect();
        let est = run(Scheme::Gspm, &x, &vol, 0.075, &f);
        let worst = est.fx.iter().map(|fx| (fx - 2.0).abs()).fold(0.0, f64::max);
        assert!(worst > 1e-3, "expected a visible error, got {worst}");
    }

    #[test]
    fn static_gspm_derivative_equals_cspm_on_uniform_layouts() {
        let (x, vol) = layout(40, &[]);
        let f: Vec<f64> = x.iter().map(|x| (3.0 * x).sin()).collect();
        let c = run(Scheme::Cspm, &x, &vol, 0.06, &f);
        let g = run(Scheme::Gspm, &x, &vol, 0.06, &f);
        for i in 0..40 {
            assert!((c.fx[i] - g.fx[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn isolated_particle_is_a_vanishing_denominator() {
        let x = [0.0, 10.0];
        let vol = [1.0, 1.0];
        let h = [0.1, 0.1];
        let pairs = PairList::default();
        let err = estimate(Scheme::Cspm, &x, &vol, &h, &[1.0, 2.0], &pairs).unwrap_err();
        assert_eq!(err.particle, 0);
        assert_eq!(err.value, 0.0);
    }
}
