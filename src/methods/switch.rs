//! A viscosity switch (Morris & Monaghan 1997, J. Comput. Phys. 136, eqs 9-10, with the
//! source limited as in Rosswog et al. 2000, A&A 360): each particle carries its own
//! `alpha_i`, integrated by the leapfrog with the other fields,
//!
//! ```text
//! d alpha_i/dt = -(alpha_i - alpha_min) / tau_i + S_i,
//! tau_i = h_i / (sigma c_i),   S_i = max(-div v_i, 0) (alpha_max - alpha_i),
//! ```
//!
//! so the viscosity grows where the flow converges (a shock) and decays over a few smoothing
//! lengths' sound crossings behind it. `alpha_max` is the viscosity's `alpha`; the pair's
//! viscosity is Monaghan's `Pi_ij` with `alpha` and `beta` both scaled by
//! `alpha_ij / alpha_max`, `alpha_ij = (alpha_i + alpha_j) / 2` (Morris & Monaghan's
//! `beta = 2 alpha` keeps the ratio fixed in the same way). Every particle starts at
//! `alpha_max` (the initial discontinuity is a shock in the making).
//!
//! `div v_i = -(1/rho_i) sum_j m_j (v_i - v_j) dW_ij/dx_i` is the sum SPH forms for its
//! continuity equation anyway (divided by `Omega_i` as well with grad-h terms), so the
//! switch costs no pair arithmetic beyond scaling `Pi_ij`.

use super::cost::PairCost;
use super::{Rates, per_particle};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Counted work per pair: `Pi_ij` scaled by `(alpha_i + alpha_j) / 2 / alpha_max`, 3.
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 3.0,
    divisions: 0.0,
};

/// Viscosity switch parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ViscositySwitch {
    /// The floor `alpha_min` that `alpha` decays to away from shocks.
    pub alpha_min: f64,
    /// `sigma` of the decay time `tau = h / (sigma c)`.
    pub sigma: f64,
}

impl Default for ViscositySwitch {
    /// `alpha_min = 0.1`, `sigma = 0.1` (Rosswog et al. 2000; PySPH's defaults), the one set
    /// used at every N and in every problem.
    fn default() -> Self {
        Self {
            alpha_min: 0.1,
            sigma: 0.1,
        }
    }
}

impl ViscositySwitch {
    /// `d alpha/dt` of a particle with `alpha`, smoothing length `h`, sound speed `c` and
    /// velocity divergence `div_v`, with the viscosity's `alpha_max`.
    #[inline(always)]
    pub(super) fn rate(&self, alpha_max: f64, alpha: f64, h: f64, c: f64, div_v: f64) -> f64 {
        let source = (-div_v).max(0.0) * (alpha_max - alpha);
        -(alpha - self.alpha_min) * self.sigma * c / h + source
    }
}

impl ViscositySwitch {
    /// `d alpha_i/dt` of every particle into `rates.dalpha`, with `div v_i = -drho_i/dt / rho_i`
    /// from the scheme's continuity sum in `rates.drho`.
    pub(super) fn rates(&self, alpha_max: f64, state: &Particles, rates: &mut Rates) {
        let (alpha, h, c, rho) = (&state.alpha[..], &state.h[..], &state.c[..], &state.rho[..]);
        let Rates { drho, dalpha, .. } = rates;
        let drho = drho.as_slice();
        per_particle!(state.len(), (dalpha), |i| {
            self.rate(alpha_max, alpha[i], h[i], c[i], -drho[i] / rho[i])
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_decays_at_rest_and_grows_in_compression() {
        let s = ViscositySwitch::default();
        // at rest: -(alpha - alpha_min) sigma c / h, by hand (0.5 - 0.1) 0.1 2 / 0.01 = 8
        assert!((s.rate(1.0, 0.5, 0.01, 2.0, 0.0) + 8.0).abs() < 1e-12);
        // expansion adds nothing
        assert_eq!(
            s.rate(1.0, 0.5, 0.01, 2.0, 3.0),
            s.rate(1.0, 0.5, 0.01, 2.0, 0.0)
        );
        // compression div v = -100: + 100 (1 - 0.5) = 50
        assert!((s.rate(1.0, 0.5, 0.01, 2.0, -100.0) - 42.0).abs() < 1e-12);
        // at the floor and at rest it stays
        assert_eq!(s.rate(1.0, 0.1, 0.01, 2.0, 0.0), 0.0);
    }
}
