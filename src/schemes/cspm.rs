//! The corrective smoothed particle method, eqs (10)-(13).
//!
//! With `V_j = m_j / rho_j`, `W_ij,x = dW_ij/dx_j` and the gradient denominator
//! `D_i = sum_j V_j (x_j - x_i) W_ij,x`:
//!
//! ```text
//! rho_i      = sum_j m_j W_ij / sum_j V_j W_ij                      eq. (10)  (summation form)
//! drho_i/dt  = -rho_i   sum_j V_j (v_j - v_i) W_ij,x / D_i           eq. (11)  (default)
//! dv_i/dt    = -1/rho_i sum_j V_j (p_j - p_i) W_ij,x / D_i           eq. (12)
//! de_i/dt    = -p_i/rho_i sum_j V_j (v_j - v_i) W_ij,x / D_i         eq. (13)
//! ```
//!
//! The sums are not pairwise antisymmetric: CSPM does not conserve momentum or energy exactly.

use super::{Rates, SchemeOptions, Workspace, check_denominators};
use crate::failure::SimulationFailure;
use crate::kernel;
use crate::neighbors::PairList;
use crate::particles::Particles;

/// Eq. (10): the Shepard-normalised summation density (self term included).
pub(super) fn normalised_summation_density(
    state: &mut Particles,
    pairs: &PairList,
    work: &mut Workspace,
) {
    let n = state.len();
    // numerator in `denominator` scratch, normaliser in `normaliser`, from the old volumes
    for i in 0..n {
        let w0 = kernel::w(0.0, state.h[i]);
        work.denominator[i] = state.m[i] * w0;
        work.normaliser[i] = state.m[i] / state.rho[i] * w0;
    }
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let w = work.w[k];
        work.denominator[i] += state.m[j] * w;
        work.denominator[j] += state.m[i] * w;
        work.normaliser[i] += state.m[j] / state.rho[j] * w;
        work.normaliser[j] += state.m[i] / state.rho[i] * w;
    }
    for i in 0..n {
        state.rho[i] = work.denominator[i] / work.normaliser[i];
        work.denominator[i] = 0.0;
        work.normaliser[i] = 0.0;
    }
}

/// Eqs (11)-(13).
pub(super) fn rates(
    _options: &SchemeOptions,
    state: &Particles,
    pairs: &PairList,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        // W_ij,x = -dw for particle i's sum, W_ji,x = +dw for particle j's.
        let dw = work.dw[k];
        let (vol_i, vol_j) = (state.volume(i), state.volume(j));
        let dx = state.x[j] - state.x[i];
        let dv = state.v[j] - state.v[i];
        let dp = state.p[j] - state.p[i];
        work.denominator[i] -= vol_j * dx * dw;
        work.denominator[j] -= vol_i * dx * dw;
        work.velocity_gradient[i] -= vol_j * dv * dw;
        work.velocity_gradient[j] -= vol_i * dv * dw;
        work.pressure_gradient[i] -= vol_j * dp * dw;
        work.pressure_gradient[j] -= vol_i * dp * dw;
    }
    check_denominators(state, &work.denominator)?;
    for i in 0..state.len() {
        let dvdx = work.velocity_gradient[i] / work.denominator[i];
        let dpdx = work.pressure_gradient[i] / work.denominator[i];
        rates.drho[i] = -state.rho[i] * dvdx;
        rates.dv[i] = -dpdx / state.rho[i];
        rates.de[i] = -state.p[i] / state.rho[i] * dvdx;
    }
    Ok(())
}
