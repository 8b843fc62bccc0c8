//! The HLLC approximate Riemann solver's star state (Toro, *Riemann Solvers and Numerical
//! Methods for Fluid Dynamics*, 3rd ed., chapter 10), as Puri & Ramachandran (2014,
//! J. Comput. Phys. 270) use it inside Godunov SPH: only the interface pressure `p*` and
//! velocity `u*` are needed, not the fluxes.
//!
//! Wave speeds are Toro's pressure-based estimates (section 10.5.2, eqs 10.59-10.60): the
//! primitive-variable (PVRS) star pressure
//!
//! ```text
//! p_pvrs = (p_L + p_R)/2 - (u_R - u_L) (rho_L + rho_R)(c_L + c_R)/8,   p_0 = max(0, p_pvrs)
//! q_K = 1                                          if p_0 <= p_K   (rarefaction)
//! q_K = sqrt(1 + (gamma_K + 1)/(2 gamma_K) (p_0/p_K - 1))   otherwise (shock)
//! S_L = u_L - c_L q_L,  S_R = u_R + c_R q_R
//! ```
//!
//! and the contact speed and star pressure follow from the Rankine-Hugoniot conditions across
//! the two outer waves (Toro eqs 10.37 and 10.36):
//!
//! ```text
//! S* = (p_R - p_L + rho_L u_L (S_L - u_L) - rho_R u_R (S_R - u_R))
//!      / (rho_L (S_L - u_L) - rho_R (S_R - u_R))
//! p* = p_L + rho_L (S_L - u_L)(S* - u_L)
//! ```
//!
//! `u* = S*`. Each side carries its own `gamma` (only `q_K` and `c_K` use it). An isolated
//! contact (`u_L = u_R`, `p_L = p_R`) is resolved exactly (`S* = u`, `p* = p`), as is a state
//! at rest with equal pressures. Inputs are validated like [`super::exact::solve`]'s (finite,
//! positive `rho`, `p`, `gamma > 1`); vacuum sides are refused.

use super::exact::{GasState, RiemannError};

/// The interface (star) state of an approximate solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StarState {
    /// Star pressure `p*`.
    pub p_star: f64,
    /// Contact velocity `u*`.
    pub u_star: f64,
}

/// The HLLC star state of the Riemann problem `left | right`.
pub fn solve(left: GasState, right: GasState) -> Result<StarState, RiemannError> {
    let cl = checked(left, "left")?;
    let cr = checked(right, "right")?;
    // Toro eq. (10.67): PVRS estimate with arithmetic means of density and sound speed
    let p_pvrs =
        0.5 * (left.p + right.p) - 0.125 * (right.u - left.u) * (left.rho + right.rho) * (cl + cr);
    let p0 = p_pvrs.max(0.0);
    let s_l = left.u - cl * shock_factor(p0, left);
    let s_r = right.u + cr * shock_factor(p0, right);
    let (ml, mr) = (left.rho * (s_l - left.u), right.rho * (s_r - right.u));
    let s_star = (right.p - left.p + ml * left.u - mr * right.u) / (ml - mr);
    let p_star = left.p + ml * (s_star - left.u);
    if !(p_star.is_finite() && s_star.is_finite()) {
        return Err(RiemannError::Unrepresentable {
            quantity: "HLLC star state",
            value: if p_star.is_finite() { s_star } else { p_star },
        });
    }
    Ok(StarState {
        // the two-sided estimate can fall below zero for strong rarefactions: no tension
        p_star: p_star.max(0.0),
        u_star: s_star,
    })
}

/// Toro eq. (10.61)'s `q_K`.
fn shock_factor(p0: f64, side: GasState) -> f64 {
    if p0 <= side.p {
        1.0
    } else {
        (1.0 + (side.gamma + 1.0) / (2.0 * side.gamma) * (p0 / side.p - 1.0)).sqrt()
    }
}

/// The side's sound speed after checking its values.
fn checked(state: GasState, side: &'static str) -> Result<f64, RiemannError> {
    let bad = |quantity, value, requirement| RiemannError::InvalidState {
        side,
        quantity,
        value,
        requirement,
    };
    if !(state.rho.is_finite() && state.rho > 0.0) {
        return Err(bad("rho", state.rho, "finite and > 0 (HLLC has no vacuum)"));
    }
    if !state.u.is_finite() {
        return Err(bad("u", state.u, "finite"));
    }
    if !(state.p.is_finite() && state.p > 0.0) {
        return Err(bad("p", state.p, "finite and > 0 (HLLC has no vacuum)"));
    }
    if !(state.gamma.is_finite() && state.gamma > 1.0) {
        return Err(bad("gamma", state.gamma, "finite and > 1"));
    }
    let c = state.sound_speed();
    if c.is_finite() && c > 0.0 {
        Ok(c)
    } else {
        Err(bad("sound speed", c, "finite and > 0"))
    }
}

#[cfg(test)]
#[path = "hllc_tests.rs"]
mod tests;
