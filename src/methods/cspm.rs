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

use super::Outputs4;
use super::cost::PairCost;
use super::pairs::in_support;
use super::viscosity::ArtificialViscosity;
use super::{BLOCK, Rates, Workspace, check_denominators, for_each_block, runs, simd_fn};
use crate::failure::SimulationFailure;
use crate::kernel;
use crate::neighbors::Neighbours;
use crate::particles::Particles;

/// Counted work per pair: kernel dW only 15 + 3 (no division, as in `sph.rs`); gradient sums
/// 2 x 13.
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 44.0,
    divisions: 0.0,
};

simd_fn! {
/// Eq. (10): the Shepard-normalised summation density (self term included), with the old
/// volumes in the normaliser.
pub(super) fn normalised_summation_density(
    state: &mut Particles,
    band: &Neighbours,
    work: &mut Workspace,
) {
    let (x, h, m, rho) = (&state.x[..], &state.h[..], &state.m[..], &state.rho[..]);
    let (w, near) = (&work.w[..], &work.near[..]);
    let new_rho = &mut work.new_rho;
    new_rho.resize(x.len(), 0.0);
    for_each_block(x.len(), new_rho.as_mut_slice(), &|start, end, out: &mut [f64]| {
        let (mut numerator, mut normaliser) = ([0.0; BLOCK], [0.0; BLOCK]);
        for (l, i) in (start..end).enumerate() {
            let w0 = kernel::w(0.0, h[i]);
            numerator[l] = m[i] * w0;
            normaliser[l] = m[i] / rho[i] * w0;
        }
        for run in runs(band, start, end) {
            let nk = run.pair(near);
            let (mj, rhoj, wk) = (run.theirs(m), run.theirs(rho), run.pair(w));
            let (num, norm) = (run.acc(&mut numerator), run.acc(&mut normaliser));
            for l in 0..run.len {
                let near = nk[l] != 0;
                num[l] += in_support(near, mj[l] * wk[l]);
                norm[l] += in_support(near, mj[l] / rhoj[l] * wk[l]);
            }
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = numerator[l] / normaliser[l];
        }
    });
    state.rho.copy_from_slice(&work.new_rho);
}
}

/// CSPM sums of particles `start .. end`: the gradient denominator
/// `sum_j V_j (x_j - x_i) W_ij,x` and the numerators of `v` and `p`, with
/// `W_ij,x = dW_ij/dx_j = -dW/dx_i`.
#[inline(always)]
pub(super) fn gradient_sums(
    state: &Particles,
    band: &Neighbours,
    volume: &[f64],
    dw: &[f64],
    near: &[u8],
    start: usize,
    end: usize,
) -> [[f64; BLOCK]; 3] {
    let (x, v, p) = (&state.x[..], &state.v[..], &state.p[..]);
    let mut sums = [[0.0; BLOCK]; 3];
    let [d, grad_v, grad_p] = &mut sums;
    for run in runs(band, start, end) {
        let (xi, xj, nk) = (run.mine(x), run.theirs(x), run.pair(near));
        let (vi, vj, pi, pj) = (run.mine(v), run.theirs(v), run.mine(p), run.theirs(p));
        let (volj, dwk, sign) = (run.theirs(volume), run.pair(dw), run.sign());
        let (d, gv, gp) = (run.acc(d), run.acc(grad_v), run.acc(grad_p));
        for l in 0..run.len {
            let dw = sign * dwk[l];
            let near = nk[l] != 0;
            d[l] -= in_support(near, volj[l] * (xj[l] - xi[l]) * dw);
            gv[l] -= in_support(near, volj[l] * (vj[l] - vi[l]) * dw);
            gp[l] -= in_support(near, volj[l] * (pj[l] - pi[l]) * dw);
        }
    }
    sums
}

simd_fn! {
/// Eqs (11)-(13), then the viscosity's terms if any.
pub(super) fn rates(
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let (p, rho) = (&state.p[..], &state.rho[..]);
    let (volume, dw, near) = (&work.volume[..], &work.dw[..], &work.near[..]);
    let visc = viscosity.map(|a| a.pair_terms(state, &work.visc_pi, &work.dw, &work.near));
    let outputs = (
        (rates.drho.as_mut_slice(), rates.dv.as_mut_slice()),
        (rates.de.as_mut_slice(), work.denominator.as_mut_slice()),
    );
    for_each_block(
        state.len(),
        outputs,
        &|start, end, ((drho, dv), (de, den)): Outputs4| {
            let [d, grad_v, grad_p] = gradient_sums(state, band, volume, dw, near, start, end);
            let (mut sum_dv, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK]);
            for (l, i) in (start..end).enumerate() {
                let dvdx = grad_v[l] / d[l];
                let dpdx = grad_p[l] / d[l];
                drho[l] = -rho[i] * dvdx;
                sum_dv[l] = -dpdx / rho[i];
                sum_de[l] = -p[i] / rho[i] * dvdx;
                den[l] = d[l];
            }
            if let Some(visc) = &visc {
                visc.add(band, start, end, &mut sum_dv, &mut sum_de);
            }
            dv.copy_from_slice(&sum_dv[..end - start]);
            de.copy_from_slice(&sum_de[..end - start]);
        },
    );
    check_denominators(state, &work.denominator)
}
}
