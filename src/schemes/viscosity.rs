//! Monaghan's artificial viscosity as in Liu & Liu's code (approaching pairs only).
//!
//! For `v_ij . x_ij < 0`: `mu_ij = h_ij v_ij x_ij / (x_ij^2 + eta^2)` with
//! `eta^2 = eta_factor^2 h_ij^2`, and
//! `Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij` with pair means `c_ij`, `rho_ij`.
//! It adds `-sum_j m_j Pi_ij dW_ij/dx_i` to `dv_i/dt` and
//! `(1/2) sum_j m_j Pi_ij v_ij dW_ij/dx_i` to `de_i/dt`, so it conserves momentum and energy.

use super::{Rates, Workspace};
use crate::material::Material;
use crate::neighbors::PairList;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Which sound speed the viscosity uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ViscositySoundSpeed {
    /// The material's adiabatic sound speed (`sqrt(gamma p / rho)` for a gas).
    Physical,
    /// Liu & Liu's code: `sqrt((gamma - 1) e)` (gases only), to reproduce the book's run.
    Book,
}

/// Monaghan artificial viscosity parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArtificialViscosity {
    /// Linear (bulk) coefficient.
    pub alpha: f64,
    /// Quadratic (von Neumann-Richtmyer) coefficient.
    pub beta: f64,
    /// `eta / h`, the singularity guard (`eta^2 = 0.01 h^2` in the book).
    pub eta_factor: f64,
    /// Sound speed used in `Pi_ij`.
    pub sound_speed: ViscositySoundSpeed,
}

impl Default for ArtificialViscosity {
    /// The book's values: `alpha = beta = 1`, `eta = 0.1 h`, physical sound speed.
    fn default() -> Self {
        Self {
            alpha: 1.0,
            beta: 1.0,
            eta_factor: 0.1,
            sound_speed: ViscositySoundSpeed::Physical,
        }
    }
}

impl ArtificialViscosity {
    fn sound_speed_of(&self, state: &Particles, material: &dyn Material, i: usize) -> f64 {
        match self.sound_speed {
            ViscositySoundSpeed::Physical => state.c[i],
            ViscositySoundSpeed::Book => {
                material.book_sound_speed(state.e[i]).unwrap_or(state.c[i])
            }
        }
    }

    /// Add the viscous momentum and energy rates.
    pub(super) fn add_to(
        &self,
        state: &Particles,
        pairs: &PairList,
        material: &dyn Material,
        work: &Workspace,
        rates: &mut Rates,
    ) {
        for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
            let (i, j) = (a as usize, b as usize);
            let dx = state.x[i] - state.x[j];
            let dv = state.v[i] - state.v[j];
            let approach = dv * dx;
            if approach >= 0.0 {
                continue;
            }
            let h = 0.5 * (state.h[i] + state.h[j]);
            let mu = h * approach / (dx * dx + self.eta_factor * self.eta_factor * h * h);
            let c = 0.5
                * (self.sound_speed_of(state, material, i)
                    + self.sound_speed_of(state, material, j));
            let rho = 0.5 * (state.rho[i] + state.rho[j]);
            let pi = (-self.alpha * c * mu + self.beta * mu * mu) / rho;
            let dw = work.dw[k];
            rates.dv[i] -= state.m[j] * pi * dw;
            rates.dv[j] += state.m[i] * pi * dw;
            let heat = 0.5 * pi * dv * dw;
            rates.de[i] += state.m[j] * heat;
            rates.de[j] += state.m[i] * heat;
        }
    }
}
