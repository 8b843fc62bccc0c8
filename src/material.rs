//! How a scene turns density and energy into pressure and sound speed.
//!
//! A plain gas is its equation of state; the TNT slab adds a programmed burn that depends on
//! position and time. The integrator calls [`Material::update`] whenever `rho` or `e` change.

use crate::eos::{Eos, IdealGas};
use crate::particles::Particles;

/// Fills `p` and `c` of every particle from its `rho`, `e` (and, for a burn, `x` and `t`).
pub trait Material: Sync {
    /// Update `state.p` and `state.c` at time `t`.
    fn update(&self, t: f64, state: &mut Particles);

    /// The book's viscosity sound speed `sqrt((gamma - 1) e)` if this material has one.
    fn book_sound_speed(&self, _e: f64) -> Option<f64> {
        None
    }
}

/// A single ideal gas everywhere.
#[derive(Debug, Clone, Copy)]
pub struct GasMaterial(pub IdealGas);

impl Material for GasMaterial {
    fn update(&self, _t: f64, state: &mut Particles) {
        for i in 0..state.len() {
            state.p[i] = self.0.pressure(state.rho[i], state.e[i]);
            state.c[i] = self.0.sound_speed(state.rho[i], state.e[i]);
        }
    }

    /// Liu & Liu's code uses `c = sqrt((gamma - 1) e)` in its viscosity.
    fn book_sound_speed(&self, e: f64) -> Option<f64> {
        Some(((self.0.gamma() - 1.0) * e.max(0.0)).sqrt())
    }
}
