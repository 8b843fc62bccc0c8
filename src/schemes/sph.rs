//! Traditional SPH as in Liu & Liu's book and code (the paper's "traditional SPH").
//!
//! - density: summation `rho_i = sum_j m_j W_ij` including the self term `m_i W(0, h_i)`, or the
//!   continuity form `drho_i/dt = sum_j m_j (v_i - v_j) dW_ij/dx_i`;
//! - momentum: `dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) dW_ij/dx_i`;
//! - energy: `de_i/dt = (1/2) sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) (v_i - v_j) dW_ij/dx_i`.
//!
//! The pairwise terms are antisymmetric, so momentum and total energy are conserved to
//! round-off by the rates.

use super::{DensityForm, Rates, SchemeOptions, Workspace};
use crate::kernel;
use crate::neighbors::PairList;
use crate::particles::Particles;

/// Summation density with the self term.
pub(super) fn summation_density(state: &mut Particles, pairs: &PairList, work: &Workspace) {
    for i in 0..state.len() {
        state.rho[i] = state.m[i] * kernel::w(0.0, state.h[i]);
    }
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        state.rho[i] += state.m[j] * work.w[k];
        state.rho[j] += state.m[i] * work.w[k];
    }
}

/// Momentum, energy and (continuity) density rates.
pub(super) fn rates(
    options: &SchemeOptions,
    state: &Particles,
    pairs: &PairList,
    work: &Workspace,
    rates: &mut Rates,
) {
    let continuity = options.density == DensityForm::Continuity;
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let dw = work.dw[k];
        let stress =
            state.p[i] / (state.rho[i] * state.rho[i]) + state.p[j] / (state.rho[j] * state.rho[j]);
        rates.dv[i] -= state.m[j] * stress * dw;
        rates.dv[j] += state.m[i] * stress * dw;
        let dvw = (state.v[i] - state.v[j]) * dw;
        rates.de[i] += 0.5 * state.m[j] * stress * dvw;
        rates.de[j] += 0.5 * state.m[i] * stress * dvw;
        if continuity {
            rates.drho[i] += state.m[j] * dvw;
            rates.drho[j] += state.m[i] * dvw;
        }
    }
}
