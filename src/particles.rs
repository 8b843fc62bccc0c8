//! Particle state as a structure of arrays.

/// The state of `n` particles in one dimension, one array per field (SI units).
///
/// `p` and `c` are derived from `rho` and `e` by the scene's equation of state; the integrator
/// keeps them current.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Position (m).
    pub x: Vec<f64>,
    /// Velocity (m/s).
    pub v: Vec<f64>,
    /// Mass (kg; per unit area in 1D).
    pub m: Vec<f64>,
    /// Density (kg/m^3).
    pub rho: Vec<f64>,
    /// Specific internal energy (J/kg).
    pub e: Vec<f64>,
    /// Pressure (Pa).
    pub p: Vec<f64>,
    /// Sound speed (m/s).
    pub c: Vec<f64>,
    /// Smoothing length (m).
    pub h: Vec<f64>,
    /// Per-particle viscosity coefficient `alpha_i` of a viscosity switch (Morris & Monaghan
    /// 1997); zero and unused unless the method has a switch.
    pub alpha: Vec<f64>,
}

impl Particles {
    /// `n` particles with every field zero.
    pub fn zeros(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            x: z.clone(),
            v: z.clone(),
            m: z.clone(),
            rho: z.clone(),
            e: z.clone(),
            p: z.clone(),
            c: z.clone(),
            h: z.clone(),
            alpha: z,
        }
    }

    /// Every field, in the order `x, v, m, rho, e, p, c, h, alpha`.
    pub fn fields(&self) -> [&Vec<f64>; 9] {
        [
            &self.x,
            &self.v,
            &self.m,
            &self.rho,
            &self.e,
            &self.p,
            &self.c,
            &self.h,
            &self.alpha,
        ]
    }

    /// Copy every field of `other` into `self`, reusing `self`'s buffers (no allocation when
    /// the lengths already match).
    pub fn copy_from(&mut self, other: &Particles) {
        for (to, from) in self.fields_mut().into_iter().zip(other.fields()) {
            to.resize(from.len(), 0.0);
            crate::parallel::copy(to, from);
        }
    }

    /// Every field, mutably, in the order of [`Self::fields`].
    pub fn fields_mut(&mut self) -> [&mut Vec<f64>; 9] {
        [
            &mut self.x,
            &mut self.v,
            &mut self.m,
            &mut self.rho,
            &mut self.e,
            &mut self.p,
            &mut self.c,
            &mut self.h,
            &mut self.alpha,
        ]
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Volume `m_i / rho_i` of particle `i`.
    #[inline]
    pub fn volume(&self, i: usize) -> f64 {
        self.m[i] / self.rho[i]
    }

    /// Total mass.
    pub fn total_mass(&self) -> f64 {
        self.m.iter().sum()
    }

    /// Total momentum `sum m v`.
    pub fn total_momentum(&self) -> f64 {
        self.m.iter().zip(&self.v).map(|(m, v)| m * v).sum()
    }

    /// Total internal energy `sum m e`.
    pub fn internal_energy(&self) -> f64 {
        self.m.iter().zip(&self.e).map(|(m, e)| m * e).sum()
    }

    /// Total kinetic energy `sum m v^2 / 2`.
    pub fn kinetic_energy(&self) -> f64 {
        self.m
            .iter()
            .zip(&self.v)
            .map(|(m, v)| 0.5 * m * v * v)
            .sum()
    }

    /// Total energy, internal plus kinetic.
    pub fn total_energy(&self) -> f64 {
        self.internal_energy() + self.kinetic_energy()
    }
}
