//! What a rate evaluation writes ([`Rates`]) and the scratch it reuses ([`Workspace`]).

use super::pairs::kernel_pass;
use crate::neighbors::Neighbours;
use crate::particles::Particles;

/// Time derivatives of the particle fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rates {
    /// `drho/dt` (zero with summation density).
    pub drho: Vec<f64>,
    /// `dv/dt`.
    pub dv: Vec<f64>,
    /// `de/dt`.
    pub de: Vec<f64>,
    /// `dh/dt` (zero unless the smoothing length evolves).
    pub dh: Vec<f64>,
    /// `d alpha/dt` of a viscosity switch (zero without one).
    pub dalpha: Vec<f64>,
}

impl Rates {
    pub(super) fn reset(&mut self, n: usize) {
        for v in [
            &mut self.drho,
            &mut self.dv,
            &mut self.de,
            &mut self.dh,
            &mut self.dalpha,
        ] {
            v.resize(n, 0.0);
            crate::parallel::fill(v, 0.0);
        }
    }
}

/// Scratch arrays reused between evaluations so the time loop does not allocate.
///
/// Per pair (a slot of the [`Neighbours`] band): `W_ij`, `dW_ij/dx_i` (each evaluated once
/// per pair) and, for GSPH, the interface state of the pair's Riemann problem (solved once
/// per pair; GSPM keeps its pairs' values a tile at a time, see `tile.rs`). Per particle: values the pair terms read (`V = m/rho`, `p/rho^2` or `rho c`,
/// the viscosity's sound speed) and the gradient denominators.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// `W_ij` of each pair (only filled when a summation density needs it).
    pub(super) w: Vec<f64>,
    /// `dW_ij/dx_i` of each pair.
    pub(super) dw: Vec<f64>,
    /// Whether each slot of the band is a pair (the support rule, tested once per pair).
    pub(super) near: Vec<u8>,
    /// Interface velocity `v*_ij` of each pair (GSPH; GSPM keeps its pairs' per tile).
    pub(super) star_v: Vec<f64>,
    /// GSPH: `p*_ij G_ij` of each pair.
    pub(super) star_p: Vec<f64>,
    /// `V_i = m_i / rho_i`.
    pub(super) volume: Vec<f64>,
    /// SPH: `p_i / rho_i^2`; GSPM: the impedance `rho_i c_i`; GSPH: `gamma_i = rho c^2 / p`.
    pub(super) aux: Vec<f64>,
    /// The sound speed the viscosity uses.
    pub(super) visc_c: Vec<f64>,
    /// The viscosity's `Pi_ij` of each pair.
    pub(super) visc_pi: Vec<f64>,
    /// CSPM-type gradient denominators (checked after the gather).
    pub(super) denominator: Vec<f64>,
    /// Densities of eq. (10) before they replace the old ones.
    pub(super) new_rho: Vec<f64>,
    /// Per-particle velocity slopes for GSPM's reconstruction.
    pub(super) slope_v: Vec<f64>,
    /// Per-particle pressure slopes for GSPM's reconstruction.
    pub(super) slope_p: Vec<f64>,
    /// Artificial conductivity's `k_ij` of each pair.
    pub(super) cond_k: Vec<f64>,
    /// Grad-h: `dW_ij/dx_i` at the pair's left particle's `h` and at its right one's.
    pub(super) dw_left_h: Vec<f64>,
    /// See [`Self::dw_left_h`].
    pub(super) dw_right_h: Vec<f64>,
    /// Grad-h: `sum_j m_j dW_ij/dh_i` of each particle.
    pub(super) dwdh: Vec<f64>,
    /// Grad-h: `Omega_i` of each particle.
    pub(super) omega: Vec<f64>,
    /// Grad-h: the lengths the pair search used.
    pub(super) search_h: Vec<f64>,
    /// Grad-h: the pairs found again when a length outgrew the integrator's search.
    pub(super) own_band: Option<Box<super::grad_h::OwnBand>>,
    /// Per-particle density slopes for GSPH's reconstruction.
    pub(super) slope_rho: Vec<f64>,
    /// GSPH: nonzero where a pair's Riemann solver failed.
    pub(super) failed: Vec<u8>,
    /// The state in rank order, for particles not indexed left to right.
    pub(super) sorted: Option<Box<(Particles, Rates)>>,
    /// Pair visits beyond the one per pair that every evaluation makes (grad-h: each density
    /// iteration after the first evaluates every pair's kernel again), since the last
    /// [`Self::take_extra_pair_visits`].
    pub(super) extra_pair_visits: u64,
}

impl Workspace {
    /// The pair visits counted beyond one per pair and evaluation since the last call (the
    /// integrator adds them to its `pair_interactions`), reset to zero.
    pub fn take_extra_pair_visits(&mut self) -> u64 {
        std::mem::take(&mut self.extra_pair_visits)
    }

    /// `W` (if `with_w`) and `dW/dx_i` of every pair, once per pair.
    pub(super) fn prepare(&mut self, state: &Particles, band: &Neighbours, with_w: bool) {
        let slots = band.slots();
        self.dw.resize(slots, 0.0);
        if with_w {
            self.w.resize(slots, 0.0);
        } else {
            self.w.clear();
        }
        self.near.resize(slots, 0);
        kernel_pass(state, band, &mut self.w, &mut self.dw, &mut self.near);
    }

    /// Size the per-particle arrays for `n` particles.
    pub(super) fn particles(&mut self, n: usize) {
        for v in [
            &mut self.volume,
            &mut self.aux,
            &mut self.visc_c,
            &mut self.denominator,
            &mut self.slope_v,
            &mut self.slope_p,
            &mut self.slope_rho,
        ] {
            v.resize(n, 0.0);
        }
    }
}
