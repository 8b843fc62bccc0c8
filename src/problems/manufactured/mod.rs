//! The manufactured-solution scene: the smooth forced flow of
//! [`crate::problems::manufactured::reference`] on `[0, 1]`, with layers of ghost particles beyond each
//! end that carry the exact solution (re-imposed before every rate evaluation), so the
//! boundaries are treated exactly and only the interior is measured.

pub mod reference;

use crate::eos::IdealGas;
use crate::integrator::Forcing;
use crate::methods::Rates;
use crate::particles::Particles;
use reference::Manufactured;

/// The labels `[a, b)` of the interior particles (ghosts lie outside).
pub const DOMAIN: (f64, f64) = (0.0, 1.0);

/// The scene at one resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct ManufacturedScene {
    /// The manufactured solution.
    pub solution: Manufactured,
    /// Interior particles on `[0, 1]`.
    pub n: usize,
    /// Smoothing length.
    pub h: f64,
    /// Time step.
    pub dt: f64,
    /// End time.
    pub t_end: f64,
}

/// Prescribed ghost particles and the manufactured sources.
#[derive(Debug, Clone)]
pub struct ManufacturedForcing {
    solution: Manufactured,
    /// Lagrangian label of every particle.
    pub labels: Vec<f64>,
    /// True for ghost particles.
    pub ghost: Vec<bool>,
}

impl ManufacturedScene {
    /// `n` interior particles, `h = h_ratio dx`, `dt = cfl dx / c_max`.
    pub fn new(n: usize, h: f64, cfl: f64, t_end: f64) -> Self {
        let solution = Manufactured::default();
        let c_max = (solution.gamma * (solution.gamma - 1.0) * solution.e0 * (1.0 + solution.b))
            .sqrt()
            * 1.2
            + 0.1;
        let dx = (DOMAIN.1 - DOMAIN.0) / n as f64;
        let steps = (t_end / (cfl * dx / c_max)).ceil();
        Self {
            solution,
            n,
            h,
            dt: t_end / steps,
            t_end,
        }
    }

    /// Particle spacing of the labels.
    pub fn dx(&self) -> f64 {
        (DOMAIN.1 - DOMAIN.0) / self.n as f64
    }

    /// Initial particles (interior and ghosts) and the forcing that drives them.
    pub fn setup(&self) -> (Particles, ManufacturedForcing) {
        let dx = self.dx();
        // ghosts must give every interior particle, and every ghost it sees, a full support
        let ghosts = ((4.0 * self.h + 4.0 * self.solution.a) / dx).ceil() as i64 + 1;
        let labels: Vec<f64> = (-ghosts..self.n as i64 + ghosts)
            .map(|k| DOMAIN.0 + (k as f64 + 0.5) * dx)
            .collect();
        let ghost: Vec<bool> = labels
            .iter()
            .map(|&l| !(DOMAIN.0..DOMAIN.1).contains(&l))
            .collect();
        let mut s = Particles::zeros(labels.len());
        for (i, &label) in labels.iter().enumerate() {
            let exact = self.solution.state(label, 0.0);
            s.x[i] = exact.x;
            s.v[i] = exact.v;
            s.rho[i] = exact.rho;
            s.e[i] = exact.e;
            s.m[i] = self.solution.rho0 * dx;
            s.h[i] = self.h;
        }
        (
            s,
            ManufacturedForcing {
                solution: self.solution,
                labels,
                ghost,
            },
        )
    }

    /// The gas.
    pub fn gas(&self) -> IdealGas {
        IdealGas::new(self.solution.gamma).expect("the manufactured gamma is valid")
    }
}

impl Forcing for ManufacturedForcing {
    fn impose(&self, t: f64, state: &mut Particles) {
        for (i, (&label, &ghost)) in self.labels.iter().zip(&self.ghost).enumerate() {
            if ghost {
                let exact = self.solution.state(label, t);
                state.x[i] = exact.x;
                state.v[i] = exact.v;
                state.rho[i] = exact.rho;
                state.e[i] = exact.e;
            }
        }
    }

    fn add_sources(&self, t: f64, _state: &Particles, rates: &mut Rates) {
        for (i, (&label, &ghost)) in self.labels.iter().zip(&self.ghost).enumerate() {
            if ghost {
                // ghosts only drift with their exact velocity until the next imposition
                rates.dv[i] = 0.0;
                rates.de[i] = 0.0;
                rates.drho[i] = 0.0;
                rates.dh[i] = 0.0;
            } else {
                let (sv, se) = self.solution.sources(label, t);
                rates.dv[i] += sv;
                rates.de[i] += se;
            }
        }
    }
}
