//! The Godunov-type CSPM, eqs (15)-(23), and its conservative variant.
//!
//! Each pair forms an acoustic Riemann problem (eqs 15-16, [`crate::riemann::acoustic`]) with
//! `Z = rho c` from the material's sound speed (eq. 17 for a gas). The paper's form replaces
//! the neighbour's values in the CSPM equations by the interface values:
//!
//! ```text
//! x*_ij - x_i = (x_j - x_i) V_i / (V_i + V_j) + v*_ij dt                          eq. (18)
//! rho*_ij = (m_i + m_j) / (V_i + V_j),  m*_ij = (m_i + m_j) / 2,  so V*_ij = (V_i + V_j)/2   (19-20)
//! D_i = sum_j V*_ij (x*_ij - x_i) W_ij,x
//! drho_i/dt = -rho_i    sum_j V*_ij (v*_ij - v_i) W_ij,x / D_i                      eq. (21)
//! dv_i/dt   = -1/rho_i  sum_j V*_ij (p*_ij - p_i) W_ij,x / D_i                      eq. (22)
//! de_i/dt   = -p_i/rho_i sum_j V*_ij (v*_ij - v_i) W_ij,x / D_i                     eq. (23)
//! ```
//!
//! In 1D the `R` direction is `e_ij = sign(x_j - x_i)` and `p*^RR` of eq. 22 is the `p*` of
//! eq. 16. The `dt` of eq. 18 is the integrator's step. The paper's form is not pairwise
//! antisymmetric; [`GspmForm::Conservative`] exchanges momentum and energy through the same
//! `p*`, `v*` antisymmetrically (see its docs) and conserves both to round-off.

use super::{
    DensityForm, GspmForm, Rates, Reconstruction, SchemeOptions, Workspace, check_denominators,
};
use crate::failure::SimulationFailure;
use crate::neighbors::PairList;
use crate::operators::MIN_CSPM_DENOMINATOR;
use crate::particles::Particles;
use crate::riemann::acoustic::{InterfaceState, Side, interface};

/// The acoustic interface state of the pair (`i`, `j`).
///
/// With [`Reconstruction::Linear`] each side's velocity and pressure are first extrapolated
/// from the particle to the interface (at `x_i + share_i (x_j - x_i)`) with its slope, and
/// clamped between the two particles' values.
#[inline]
fn pair_interface(
    state: &Particles,
    i: usize,
    j: usize,
    share_i: f64,
    slopes: Option<(&[f64], &[f64])>,
) -> InterfaceState {
    let dx = state.x[j] - state.x[i];
    let (mut vi, mut vj, mut pi, mut pj) = (state.v[i], state.v[j], state.p[i], state.p[j]);
    if let Some((sv, sp)) = slopes {
        let (to_i, to_j) = (dx * share_i, -dx * (1.0 - share_i));
        let clamp = |value: f64, a: f64, b: f64| value.clamp(a.min(b), a.max(b));
        vi = clamp(state.v[i] + sv[i] * to_i, state.v[i], state.v[j]);
        vj = clamp(state.v[j] + sv[j] * to_j, state.v[i], state.v[j]);
        pi = clamp(state.p[i] + sp[i] * to_i, state.p[i], state.p[j]);
        pj = clamp(state.p[j] + sp[j] * to_j, state.p[i], state.p[j]);
    }
    let side = |k: usize, velocity: f64, pressure: f64| Side {
        impedance: state.rho[k] * state.c[k],
        velocity,
        pressure,
    };
    let direction = if dx >= 0.0 { 1.0 } else { -1.0 };
    interface(side(i, vi, pi), side(j, vj, pj), direction)
}

/// CSPM gradients (eq. 9) of `v` and `p` at every particle, into `work.slope_v/slope_p`.
///
/// A particle whose gradient denominator has (nearly) vanished — an isolated particle at a
/// free end — gets a zero slope: its states stay piecewise constant (first order).
fn particle_slopes(state: &Particles, pairs: &PairList, work: &mut Workspace) {
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let dw = work.dw[k];
        let (vol_i, vol_j) = (state.volume(i), state.volume(j));
        let dx = state.x[j] - state.x[i];
        work.normaliser[i] -= vol_j * dx * dw;
        work.normaliser[j] -= vol_i * dx * dw;
        work.slope_v[i] -= vol_j * (state.v[j] - state.v[i]) * dw;
        work.slope_v[j] -= vol_i * (state.v[j] - state.v[i]) * dw;
        work.slope_p[i] -= vol_j * (state.p[j] - state.p[i]) * dw;
        work.slope_p[j] -= vol_i * (state.p[j] - state.p[i]) * dw;
    }
    for i in 0..state.len() {
        let d = work.normaliser[i];
        let usable = d.abs() >= MIN_CSPM_DENOMINATOR;
        work.slope_v[i] = if usable { work.slope_v[i] / d } else { 0.0 };
        work.slope_p[i] = if usable { work.slope_p[i] / d } else { 0.0 };
        work.normaliser[i] = 0.0;
    }
}

/// GSPM rates in the chosen form.
pub(super) fn rates(
    options: &SchemeOptions,
    state: &Particles,
    pairs: &PairList,
    dt: f64,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let linear = options.reconstruction == Reconstruction::Linear;
    if linear {
        particle_slopes(state, pairs, work);
    }
    match options.gspm_form {
        GspmForm::Paper | GspmForm::InterfaceEnergy => {
            let shift_dt = if options.interface_motion { dt } else { 0.0 };
            let interface_energy = options.gspm_form == GspmForm::InterfaceEnergy;
            paper_rates(
                state,
                pairs,
                shift_dt,
                linear,
                interface_energy,
                work,
                rates,
            )
        }
        GspmForm::Conservative => {
            conservative_rates(options, state, pairs, linear, work, rates);
            Ok(())
        }
    }
}

/// Eqs (18)-(23).
fn paper_rates(
    state: &Particles,
    pairs: &PairList,
    dt: f64,
    linear: bool,
    interface_energy: bool,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let dw = work.dw[k]; // W_ij,x = -dw for i, W_ji,x = +dw for j
        let (vol_i, vol_j) = (state.volume(i), state.volume(j));
        let share_i = vol_i / (vol_i + vol_j);
        let slopes = linear.then_some((work.slope_v.as_slice(), work.slope_p.as_slice()));
        let star = pair_interface(state, i, j, share_i, slopes);
        let vol_star = 0.5 * (vol_i + vol_j);
        let dx = state.x[j] - state.x[i];
        let shift = star.velocity * dt;
        // eq. (18) seen from i and from j
        let offset_i = dx * share_i + shift;
        let offset_j = -dx * (1.0 - share_i) + shift;
        work.denominator[i] -= vol_star * offset_i * dw;
        work.denominator[j] += vol_star * offset_j * dw;
        work.velocity_gradient[i] -= vol_star * (star.velocity - state.v[i]) * dw;
        work.velocity_gradient[j] += vol_star * (star.velocity - state.v[j]) * dw;
        work.pressure_gradient[i] -= vol_star * (star.pressure - state.p[i]) * dw;
        work.pressure_gradient[j] += vol_star * (star.pressure - state.p[j]) * dw;
        if interface_energy {
            work.normaliser[i] -= vol_star * star.pressure * (star.velocity - state.v[i]) * dw;
            work.normaliser[j] += vol_star * star.pressure * (star.velocity - state.v[j]) * dw;
        }
    }
    check_denominators(state, &work.denominator)?;
    for i in 0..state.len() {
        let dvdx = work.velocity_gradient[i] / work.denominator[i];
        let dpdx = work.pressure_gradient[i] / work.denominator[i];
        rates.drho[i] = -state.rho[i] * dvdx;
        rates.dv[i] = -dpdx / state.rho[i];
        rates.de[i] = if interface_energy {
            -work.normaliser[i] / work.denominator[i] / state.rho[i]
        } else {
            -state.p[i] / state.rho[i] * dvdx
        };
    }
    Ok(())
}

/// The pairwise antisymmetric exchange of [`GspmForm::Conservative`].
fn conservative_rates(
    options: &SchemeOptions,
    state: &Particles,
    pairs: &PairList,
    linear: bool,
    work: &Workspace,
    rates: &mut Rates,
) {
    let continuity = options.density == DensityForm::Continuity;
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let dw = work.dw[k];
        let share_i = state.volume(i) / (state.volume(i) + state.volume(j));
        let slopes = linear.then_some((work.slope_v.as_slice(), work.slope_p.as_slice()));
        let star = pair_interface(state, i, j, share_i, slopes);
        let flux = 2.0 * star.pressure / (state.rho[i] * state.rho[j]) * dw;
        rates.dv[i] -= state.m[j] * flux;
        rates.dv[j] += state.m[i] * flux;
        rates.de[i] += state.m[j] * flux * (state.v[i] - star.velocity);
        rates.de[j] -= state.m[i] * flux * (state.v[j] - star.velocity);
        if continuity {
            rates.drho[i] +=
                2.0 * state.rho[i] * state.volume(j) * (state.v[i] - star.velocity) * dw;
            rates.drho[j] -=
                2.0 * state.rho[j] * state.volume(i) * (state.v[j] - star.velocity) * dw;
        }
    }
}
