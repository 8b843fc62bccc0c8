//! Measurements of a Riemann-problem run against its exact solution, inside the window the
//! free-end waves have not reached.
//!
//! - **L1, L∞** of `rho, v, p, e` ([`crate::measure::norms`]).
//! - **Shock position error**: the numerical shock is where `p` crosses the mean of the
//!   pre- and post-shock pressures (linear interpolation between particles, searched from the
//!   undisturbed side); the error is that position minus `x0 + S t`.
//! - **Contact smearing width**: the extent of the particles whose density lies between 10 %
//!   and 90 % of the jump across the contact, searched between the neighbouring waves.
//! - **Overshoot / undershoot** of `q`: the largest excursion of `q_i` above (below) the
//!   exact solution's maximum (minimum) over `[x_i - 2 h0, x_i + 2 h0]`, `h0` the scene's
//!   nominal smoothing length (never the run's own `h`), relative to the range of
//!   the exact `q` in the window. An excursion within that envelope is smearing, not overshoot.
//! - **Total-variation excess** of `rho`: `TV(rho_i) / TV(rho_exact(x_i)) - 1` over the
//!   window's particles in position order: the number for "non-physical fluctuations".

use crate::eos::IdealGas;
use crate::measure::norms::{ErrorNorms, error_norms};
use crate::particles::Particles;
use crate::riemann::exact::{Primitive, RiemannSolution, Wave};
use serde::Serialize;
use std::collections::BTreeMap;

/// Everything measured on one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShockMetrics {
    /// The comparison window `[lo, hi]`.
    pub window: (f64, f64),
    /// Particles inside it.
    pub window_particles: usize,
    /// L1/L∞ of `rho`, `v`, `p`, `e`.
    pub errors: BTreeMap<String, ErrorNorms>,
    /// Numerical minus exact position of the right-going shock (if the problem has one).
    pub shock_position_error: Option<f64>,
    /// Contact smearing width (10 %-90 % of the density jump).
    pub contact_width: Option<f64>,
    /// Relative overshoot of `rho`, `v`, `p`, `e`.
    pub overshoot: BTreeMap<String, f64>,
    /// Relative undershoot of `rho`, `v`, `p`, `e`.
    pub undershoot: BTreeMap<String, f64>,
    /// `TV(rho) / TV(rho_exact) - 1` in the window.
    pub tv_excess_rho: f64,
}

/// Exact values at the particles.
pub(super) fn exact_field(sol: &RiemannSolution, x0: f64, t: f64, x: &[f64]) -> Vec<Primitive> {
    x.iter().map(|&x| sol.sample_at(x, x0, t)).collect()
}

/// The exact value of field `name` (`rho`, `v`, `p`, or `e`, the gas's energy; 0 in vacuum)
/// of the primitive state `p`.
pub fn quantity(p: &Primitive, gas: &IdealGas, name: &str) -> f64 {
    match name {
        "rho" => p.rho,
        "v" => p.u,
        "p" => p.p,
        _ => {
            if p.rho > 0.0 {
                gas.energy(p.rho, p.p)
            } else {
                0.0
            }
        }
    }
}

pub(super) fn particle_quantity(s: &Particles, i: usize, name: &str) -> f64 {
    match name {
        "rho" => s.rho[i],
        "v" => s.v[i],
        "p" => s.p[i],
        _ => s.e[i],
    }
}

/// The quantities measured, in report order.
pub const QUANTITIES: [&str; 4] = ["rho", "v", "p", "e"];

/// The total-variation excess of rho, [`ShockMetrics::tv_excess_rho`], as the reports write it.
pub const TV_EXCESS_RHO: &str = "TV(rho)/TV(rho_exact) - 1";

/// The fractions of the contact's density jump between which the contact smearing width is
/// measured (10 % and 90 %).
pub const CONTACT_LEVELS: (f64, f64) = (0.1, 0.9);

/// Measure `state` at time `t` against `sol` inside `window`, with the over- and undershoot
/// envelopes `2 h0` wide each side (`h0` the scene's nominal smoothing length: the state's
/// own `h` enters no measurement).
pub fn measure(
    state: &Particles,
    sol: &RiemannSolution,
    gas: &IdealGas,
    x0: f64,
    t: f64,
    (window, h0): ((f64, f64), f64),
) -> ShockMetrics {
    let inside = |i: usize| state.x[i] >= window.0 && state.x[i] <= window.1;
    let exact = exact_field(sol, x0, t, &state.x);
    let volume: Vec<f64> = (0..state.len()).map(|i| state.volume(i).abs()).collect();
    let mut errors = BTreeMap::new();
    let mut overshoot = BTreeMap::new();
    let mut undershoot = BTreeMap::new();
    let order = position_order(state, &inside);
    for q in QUANTITIES {
        let num: Vec<f64> = (0..state.len())
            .map(|i| particle_quantity(state, i, q))
            .collect();
        let ex: Vec<f64> = exact.iter().map(|p| quantity(p, gas, q)).collect();
        if let Ok(n) = error_norms(&num, &ex, &volume, inside) {
            errors.insert(q.to_string(), n);
        }
        let (over, under) = excursions(state, sol, gas, (x0, t, h0), &order, &num, q);
        overshoot.insert(q.to_string(), over);
        undershoot.insert(q.to_string(), under);
    }
    let rho: Vec<f64> = order.iter().map(|&i| state.rho[i]).collect();
    let rho_exact: Vec<f64> = order.iter().map(|&i| exact[i].rho).collect();
    let tv_exact = total_variation(&rho_exact);
    ShockMetrics {
        window,
        window_particles: order.len(),
        errors,
        shock_position_error: shock_position_error(state, sol, x0, t, &order),
        contact_width: contact_width(state, sol, x0, t, &order),
        overshoot,
        undershoot,
        tv_excess_rho: if tv_exact > 0.0 {
            total_variation(&rho) / tv_exact - 1.0
        } else {
            f64::NAN
        },
    }
}

/// Indices of the selected particles sorted by position.
fn position_order(state: &Particles, inside: &dyn Fn(usize) -> bool) -> Vec<usize> {
    let mut order: Vec<usize> = (0..state.len()).filter(|&i| inside(i)).collect();
    order.sort_by(|&a, &b| state.x[a].total_cmp(&state.x[b]));
    order
}

/// Sum of `|q_{k+1} - q_k|`.
pub fn total_variation(q: &[f64]) -> f64 {
    q.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

fn excursions(
    state: &Particles,
    sol: &RiemannSolution,
    gas: &IdealGas,
    (x0, t, h0): (f64, f64, f64),
    order: &[usize],
    num: &[f64],
    q: &str,
) -> (f64, f64) {
    let mut range_lo = f64::INFINITY;
    let mut range_hi = f64::NEG_INFINITY;
    let mut over: f64 = 0.0;
    let mut under: f64 = 0.0;
    for &i in order {
        let reach = 2.0 * h0;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..=20 {
            let x = state.x[i] - reach + reach * k as f64 / 10.0;
            let value = quantity(&sol.sample_at(x, x0, t), gas, q);
            lo = lo.min(value);
            hi = hi.max(value);
        }
        range_lo = range_lo.min(lo);
        range_hi = range_hi.max(hi);
        over = over.max(num[i] - hi);
        under = under.max(lo - num[i]);
    }
    let range = range_hi - range_lo;
    if range > 0.0 {
        (over / range, under / range)
    } else {
        (f64::NAN, f64::NAN)
    }
}

fn shock_position_error(
    state: &Particles,
    sol: &RiemannSolution,
    x0: f64,
    t: f64,
    order: &[usize],
) -> Option<f64> {
    let Wave::Shock { speed } = sol.right_wave() else {
        return None;
    };
    let ahead = sol.right_state().p;
    let level = 0.5 * (sol.p_star() + ahead);
    // from the undisturbed right side, the first particle whose pressure reaches `level`
    let k = (1..order.len())
        .rev()
        .find(|&k| state.p[order[k - 1]] >= level && state.p[order[k]] < level)?;
    let (a, b) = (order[k - 1], order[k]);
    let frac = (state.p[a] - level) / (state.p[a] - state.p[b]);
    let x = state.x[a] + frac * (state.x[b] - state.x[a]);
    Some(x - (x0 + speed * t))
}

fn contact_width(
    state: &Particles,
    sol: &RiemannSolution,
    x0: f64,
    t: f64,
    order: &[usize],
) -> Option<f64> {
    if sol.has_vacuum() {
        return None;
    }
    let (rl, rr) = (sol.rho_star_left(), sol.rho_star_right());
    let jump = rr - rl;
    if jump.abs() < 1e-12 * rl.abs().max(rr.abs()) {
        return None;
    }
    let x_contact = x0 + sol.u_star() * t;
    let left_edge = x0 + sol.left_wave().tail() * t;
    let right_edge = x0 + sol.right_wave().tail() * t;
    let (lo_level, hi_level) = (rl + CONTACT_LEVELS.0 * jump, rl + CONTACT_LEVELS.1 * jump);
    let between = |r: f64| (r - lo_level) * (r - hi_level) < 0.0;
    let xs: Vec<f64> = order
        .iter()
        .filter(|&&i| {
            state.x[i] > 0.5 * (left_edge + x_contact)
                && state.x[i] < 0.5 * (x_contact + right_edge)
        })
        .filter(|&&i| between(state.rho[i]))
        .map(|&i| state.x[i])
        .collect();
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(if xs.is_empty() { 0.0 } else { hi - lo })
}

/// Exact `e` for reporting: `p / ((gamma - 1) rho)` (0 in vacuum).
pub fn exact_energy(gas: &IdealGas, p: &Primitive) -> f64 {
    quantity(p, gas, "e")
}

#[cfg(test)]
#[path = "measure_tests.rs"]
mod tests;
