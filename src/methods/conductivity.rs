//! Artificial conductivity (Price 2008, J. Comput. Phys. 227, eq. 28; the 1D form of Price
//! 2012, J. Comput. Phys. 231, eqs 103-104), against the pressure blip that SPH leaves at a
//! contact discontinuity.
//!
//! ```text
//! de_i/dt += sum_j m_j alpha_u v_sig,u (e_i - e_j) / rho_bar_ij F_ij,
//! v_sig,u = sqrt(|p_i - p_j| / rho_bar_ij),   rho_bar_ij = (rho_i + rho_j) / 2,
//! ```
//!
//! with `F_ij = x_hat_ij . nabla_i W_ij = W'(r_ij) <= 0` the scalar kernel gradient of the
//! pair's (symmetric) kernel. The signal velocity is Price 2008's choice for problems without
//! gravity: it vanishes where the pressure is continuous, so the term diffuses energy only
//! across a pressure jump (at a contact, where the jump is the blip itself, and at shocks) and
//! needs no switch. The term is antisymmetric in the pair (`m_i m_j k_ij (e_i - e_j) F_ij`
//! and its negative), so it conserves total energy pairwise; it leaves the momentum alone.
//!
//! The symmetric coefficient `k_ij = alpha_u sqrt(|p_i - p_j| / rho_bar) / rho_bar` is formed
//! once per pair (the division and the square root are most of its cost) and summed from
//! both sides.

use super::cost::PairCost;
use super::{BLOCK, diagonal_pieces, in_support, runs, simd_fn};
use crate::neighbors::Neighbours;
use crate::parallel;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Counted work per pair: the coefficient pass 6 (|dp|, the pair mean, its reciprocal,
/// `|dp| / rho_bar`, `alpha_u sqrt(.) / rho_bar`: 1 division, 1 square root); its sum
/// 2 x 5 (`e_i - e_j`, three products, the addition).
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 16.0,
    divisions: 2.0,
};

/// Artificial conductivity parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArtificialConductivity {
    /// The coefficient `alpha_u` (Price 2008 uses 1 with this signal velocity).
    pub alpha_u: f64,
}

impl Default for ArtificialConductivity {
    /// `alpha_u = 1`, the one value used at every N and in every problem.
    fn default() -> Self {
        Self { alpha_u: 1.0 }
    }
}

impl ArtificialConductivity {
    /// `k_ij` of every slot of the band into `k` (once per pair).
    pub(super) fn pair_pass(&self, state: &Particles, band: &Neighbours, k: &mut Vec<f64>) {
        k.resize(band.slots(), 0.0);
        coefficient_pass(state, band, self.alpha_u, k);
    }
}

simd_fn! {
/// The body of [`ArtificialConductivity::pair_pass`].
fn coefficient_pass(state: &Particles, band: &Neighbours, alpha_u: f64, k: &mut [f64]) {
    let (p, rho) = (&state.p[..], &state.rho[..]);
    parallel::for_each_piece_if(parallel::worth_splitting(band.particles()), 0..k.len(), k, &|r, k: &mut [f64]| {
        for (d, r0, at, len) in diagonal_pieces(band, r) {
            let (i, j) = (r0..r0 + len, r0 + d..r0 + d + len);
            let (pi, pj, rhoi, rhoj) = (&p[i.clone()], &p[j.clone()], &rho[i], &rho[j]);
            let k = &mut k[at..at + len];
            for l in 0..len {
                let inv_rho = 1.0 / (0.5 * (rhoi[l] + rhoj[l]));
                let jump = (pi[l] - pj[l]).abs() * inv_rho;
                k[l] = alpha_u * jump.sqrt() * inv_rho;
            }
        }
    });
}
}

/// The conductivity bound to a state: its `k_ij` per slot.
#[derive(Clone, Copy)]
pub(super) struct PairTerms<'a> {
    /// The state (its `m`, `e`).
    pub state: &'a Particles,
    /// `k_ij` per slot.
    pub k: &'a [f64],
    /// `dW_ij/dx_i` of the pair's left particle per slot (`F_ij = -dw`).
    pub dw: &'a [f64],
    /// The support rule per slot.
    pub near: &'a [u8],
}

impl PairTerms<'_> {
    /// Add the conduction terms of the particles `start .. end` to their energy
    /// accumulators `de` (one per particle of the block), pair by pair in ascending rank.
    #[inline(always)]
    pub(super) fn add(&self, band: &Neighbours, start: usize, end: usize, de: &mut [f64; BLOCK]) {
        let (m, e) = (&self.state.m[..], &self.state.e[..]);
        for run in runs(band, start, end) {
            let (ei, ej, mj) = (run.mine(e), run.theirs(e), run.theirs(m));
            let (kk, dwk, nk) = (run.pair(self.k), run.pair(self.dw), run.pair(self.near));
            let acc = run.acc(de);
            for l in 0..run.len {
                // F_ij = -dw of the pair's left particle, whichever side sums
                acc[l] += in_support(nk[l] != 0, mj[l] * kk[l] * (ej[l] - ei[l]) * dwk[l]);
            }
        }
    }
}
