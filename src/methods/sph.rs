//! Traditional SPH as in Liu & Liu's book and code (the paper's "traditional SPH").
//!
//! - density: summation `rho_i = sum_j m_j W_ij` including the self term `m_i W(0, h_i)`, or the
//!   continuity form `drho_i/dt = sum_j m_j (v_i - v_j) dW_ij/dx_i`;
//! - momentum: `dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) dW_ij/dx_i`;
//! - energy: `de_i/dt = (1/2) sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) (v_i - v_j) dW_ij/dx_i`.
//!
//! The pairwise terms are antisymmetric, so momentum and total energy are conserved to
//! round-off by the rates.

use super::cost::PairCost;
use super::pairs::Run;
use super::viscosity::ArtificialViscosity;
use super::{
    BLOCK, DensityForm, Method, Rates, Workspace, for_each_block, in_support, per_particle, runs,
    simd_fn,
};
use crate::kernel;
use crate::neighbors::Neighbours;
use crate::particles::Particles;

/// Counted work per pair: kernel with W 22 + support rule 3 (2 div: q and the outer piece's
/// /6; 1/h is hoisted for one h); density sum 2 x 2; force sum 2 x 13; viscosity Pi 19
/// (2 div); its sum 2 x 13.
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 100.0,
    divisions: 4.0,
};

simd_fn! {
/// Summation density with the self term.
pub(super) fn summation_density(state: &mut Particles, band: &Neighbours, work: &Workspace) {
    let (m, h) = (&state.m[..], &state.h[..]);
    let (w, near) = (work.w.as_slice(), work.near.as_slice());
    for_each_block(state.rho.len(), state.rho.as_mut_slice(), &|start, end, rho: &mut [f64]| {
        let mut sum = [0.0; BLOCK];
        for (s, i) in sum.iter_mut().zip(start..end) {
            *s = m[i] * kernel::w(0.0, h[i]);
        }
        for run in runs(band, start, end) {
            let (nk, mj, wk) = (run.pair(near), run.theirs(m), run.pair(w));
            let acc = run.acc(&mut sum);
            for l in 0..run.len {
                acc[l] += in_support(nk[l] != 0, mj[l] * wk[l]);
            }
        }
        rho.copy_from_slice(&sum[..end - start]);
    });
}
}

/// What the momentum, energy and continuity sums of eqs (1)-(2) read.
struct ForceTerms<'a> {
    /// `p_j / rho_j^2` of every particle.
    stress_term: &'a [f64],
    v: &'a [f64],
    m: &'a [f64],
    dw: &'a [f64],
    near: &'a [u8],
}

impl ForceTerms<'_> {
    /// Add one run's terms to the block's `(dv, de, drho)` sums; `drho` only `DIVERGENCE`.
    #[inline(always)]
    fn add<const DIVERGENCE: bool>(
        &self,
        run: &Run,
        (sum_dv, sum_de, sum_drho): (&mut [f64; BLOCK], &mut [f64; BLOCK], &mut [f64; BLOCK]),
    ) {
        let nk = run.pair(self.near);
        let (si, sj) = (run.mine(self.stress_term), run.theirs(self.stress_term));
        let (vi, vj, mj, dwk) = (
            run.mine(self.v),
            run.theirs(self.v),
            run.theirs(self.m),
            run.pair(self.dw),
        );
        let sign = run.sign();
        let (acc_v, acc_e, acc_rho) = (run.acc(sum_dv), run.acc(sum_de), run.acc(sum_drho));
        for l in 0..run.len {
            let dw = sign * dwk[l];
            let stress = si[l] + sj[l];
            let dvw = (vi[l] - vj[l]) * dw;
            let near = nk[l] != 0;
            acc_v[l] -= in_support(near, mj[l] * stress * dw);
            acc_e[l] += in_support(near, 0.5 * mj[l] * stress * dvw);
            if DIVERGENCE {
                acc_rho[l] += in_support(near, mj[l] * dvw);
            }
        }
    }
}

simd_fn! {
/// Momentum, energy and (continuity) density rates, then the viscosity's terms.
pub(super) fn rates(
    options: &Method,
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    work: &mut Workspace,
    rates: &mut Rates,
) {
    let (m, v, p, rho) = (
        &state.m[..],
        &state.v[..],
        &state.p[..],
        &state.rho[..],
    );
    {
        let stress_term = &mut work.aux;
        per_particle!(state.len(), (stress_term), |i| { p[i] / (rho[i] * rho[i]) });
    }
    let (stress_term, dw, near) = (work.aux.as_slice(), work.dw.as_slice(), work.near.as_slice());
    let visc = viscosity.map(|a| a.pair_terms(state, &work.visc_pi, &work.dw, &work.near));
    let cond = super::evaluate::conduction(options, state, work);
    // sum_j m_j (v_i - v_j) dW_ij/dx_i: the continuity rate, and what a viscosity switch and
    // eq. (28) read; otherwise it is not summed and its rate is left at zero
    let divergence = options.density == DensityForm::Continuity
        || options.active_switch().is_some()
        || options.evolve_smoothing_length;
    let outputs = (
        rates.drho.as_mut_slice(),
        rates.dv.as_mut_slice(),
        rates.de.as_mut_slice(),
    );
    for_each_block(
        state.len(),
        outputs,
        &|start, end, (drho, dv, de): (&mut [f64], &mut [f64], &mut [f64])| {
            let (mut sum_drho, mut sum_dv, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
            let terms = ForceTerms { stress_term, v, m, dw, near };
            for run in runs(band, start, end) {
                // the choice outside the lane loop (a flag inside one compiles to masked
                // loads and stores)
                let sums = (&mut sum_dv, &mut sum_de, &mut sum_drho);
                if divergence {
                    terms.add::<true>(&run, sums);
                } else {
                    terms.add::<false>(&run, sums);
                }
            }
            if let Some(visc) = &visc {
                visc.add(band, start, end, &mut sum_dv, &mut sum_de);
            }
            if let Some(cond) = &cond {
                cond.add(band, start, end, &mut sum_de);
            }
            let len = end - start;
            // -rho div v: the continuity rate, and what a viscosity switch reads
            drho.copy_from_slice(&sum_drho[..len]);
            dv.copy_from_slice(&sum_dv[..len]);
            de.copy_from_slice(&sum_de[..len]);
        },
    );
}
}
