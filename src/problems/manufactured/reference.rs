//! A smooth manufactured solution of the 1D Lagrangian Euler equations with an ideal gas.
//!
//! In Lagrangian coordinates (particle label `X`, time `t`) the motion is
//! `x(X, t) = X + a sin(2 pi X) phi(t)` with `phi(t) = sin(pi t)`, so
//! `v = a sin(2 pi X) phi'(t)`, the Jacobian `J = dx/dX = 1 + 2 pi a cos(2 pi X) phi(t)` and
//! `rho = rho0 / J`: the continuity equation holds exactly, with no source, and fixed particle
//! masses `rho0 dX` carry it. The energy is `e = e0 (1 + b sin(2 pi X) cos(pi t))`,
//! `p = (gamma - 1) rho e`. The momentum and energy equations then need the sources
//!
//! ```text
//! S_v = Dv/Dt + (1/rho) dp/dx,        dp/dx = (dp/dX) / J
//! S_e = De/Dt + (p/rho) dv/dx,        dv/dx = (dv/dX) / J
//! ```
//!
//! evaluated per particle at its label. Everything is periodic in `X` with period 1.

use std::f64::consts::PI;

/// Exact state of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MmsState {
    /// Position.
    pub x: f64,
    /// Velocity.
    pub v: f64,
    /// Density.
    pub rho: f64,
    /// Specific internal energy.
    pub e: f64,
}

/// The manufactured solution's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manufactured {
    /// Reference density.
    pub rho0: f64,
    /// Reference specific energy.
    pub e0: f64,
    /// Ratio of specific heats.
    pub gamma: f64,
    /// Displacement amplitude `a` (the strain amplitude is `2 pi a`).
    pub a: f64,
    /// Relative energy amplitude `b`.
    pub b: f64,
}

impl Default for Manufactured {
    /// `rho0 = 1`, `e0 = 2.5` (`p = 1`), `gamma = 1.4`, 10 % strain, 10 % energy variation.
    fn default() -> Self {
        Self {
            rho0: 1.0,
            e0: 2.5,
            gamma: 1.4,
            a: 0.1 / (2.0 * PI),
            b: 0.1,
        }
    }
}

impl Manufactured {
    fn phi(t: f64) -> (f64, f64, f64) {
        (
            (PI * t).sin(),
            PI * (PI * t).cos(),
            -PI * PI * (PI * t).sin(),
        )
    }

    /// Exact state of the particle labelled `label` at time `t`.
    pub fn state(&self, label: f64, t: f64) -> MmsState {
        let (phi, dphi, _) = Self::phi(t);
        let s = (2.0 * PI * label).sin();
        let jac = 1.0 + self.a * 2.0 * PI * (2.0 * PI * label).cos() * phi;
        MmsState {
            x: label + self.a * s * phi,
            v: self.a * s * dphi,
            rho: self.rho0 / jac,
            e: self.e0 * (1.0 + self.b * s * (PI * t).cos()),
        }
    }

    /// Momentum and energy sources `(S_v, S_e)` for the particle `label` at time `t`.
    pub fn sources(&self, label: f64, t: f64) -> (f64, f64) {
        let (phi, dphi, ddphi) = Self::phi(t);
        let k = 2.0 * PI;
        let (s, c) = ((k * label).sin(), (k * label).cos());
        let jac = 1.0 + self.a * k * c * phi;
        let jac_x = -self.a * k * k * s * phi;
        let rho = self.rho0 / jac;
        let rho_x = -self.rho0 * jac_x / (jac * jac);
        let cos_t = (PI * t).cos();
        let e = self.e0 * (1.0 + self.b * s * cos_t);
        let e_x = self.e0 * self.b * k * c * cos_t;
        let de_dt = -self.e0 * self.b * s * PI * (PI * t).sin();
        let g1 = self.gamma - 1.0;
        let p = g1 * rho * e;
        let dp_dx = g1 * (rho_x * e + rho * e_x) / jac;
        let dv_dx = self.a * k * c * dphi / jac;
        let dv_dt = self.a * s * ddphi;
        (dv_dt + dp_dx / rho, de_dt + p / rho * dv_dx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact fields satisfy the forced equations: check by finite differences in X and t.
    #[test]
    fn sources_balance_the_equations() {
        let m = Manufactured::default();
        let (eps_t, eps_x) = (1e-6, 1e-6);
        for &(label, t) in &[(0.13, 0.05), (0.61, 0.3), (0.9, 0.77)] {
            let s = m.state(label, t);
            let dvdt = (m.state(label, t + eps_t).v - m.state(label, t - eps_t).v) / (2.0 * eps_t);
            let dedt = (m.state(label, t + eps_t).e - m.state(label, t - eps_t).e) / (2.0 * eps_t);
            let drhodt =
                (m.state(label, t + eps_t).rho - m.state(label, t - eps_t).rho) / (2.0 * eps_t);
            let (lo, hi) = (m.state(label - eps_x, t), m.state(label + eps_x, t));
            let dxd = hi.x - lo.x;
            let p = |q: MmsState| (m.gamma - 1.0) * q.rho * q.e;
            let dpdx = (p(hi) - p(lo)) / dxd;
            let dvdx = (hi.v - lo.v) / dxd;
            let (sv, se) = m.sources(label, t);
            assert!((drhodt + s.rho * dvdx).abs() < 1e-6, "continuity residual");
            assert!((dvdt + dpdx / s.rho - sv).abs() < 1e-6, "momentum residual");
            assert!(
                (dedt + p(s) / s.rho * dvdx - se).abs() < 1e-6,
                "energy residual"
            );
        }
    }
}
