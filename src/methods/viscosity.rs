//! Monaghan's artificial viscosity as in Liu & Liu's code (approaching pairs only).
//!
//! For `v_ij . x_ij < 0`: `mu_ij = h_ij v_ij x_ij / (x_ij^2 + eta^2)` with
//! `eta^2 = eta_factor^2 h_ij^2`, and
//! `Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij` with pair means `c_ij`, `rho_ij`.
//! It adds `-sum_j m_j Pi_ij dW_ij/dx_i` to `dv_i/dt` and
//! `(1/2) sum_j m_j Pi_ij v_ij dW_ij/dx_i` to `de_i/dt`, so it conserves momentum and energy.
//!
//! `Pi_ij` is symmetric in the pair and formed once per pair ([`ArtificialViscosity::pair_pass`],
//! one division: `mu_ij`'s and the mean density's denominators are taken together). SPH adds it
//! to its stress term pair by pair (`sph.rs`); the corrected schemes add the viscous terms after
//! all of their own terms of a particle, pair by pair in ascending neighbour rank
//! ([`PairTerms::add`]).

use super::{BLOCK, diagonal_pieces, in_support, per_particle, runs, simd_fn};
use crate::material::Material;
use crate::neighbors::{Neighbours, uniform_length};
use crate::parallel;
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
    /// The sound speed of every particle as the viscosity sees it: the state's own `c`, or
    /// the book's, computed into `out`.
    pub(super) fn sound_speeds<'a>(
        &self,
        state: &'a Particles,
        material: &dyn Material,
        out: &'a mut Vec<f64>,
    ) -> &'a [f64] {
        let (c, e) = (state.c.as_slice(), state.e.as_slice());
        match self.sound_speed {
            ViscositySoundSpeed::Physical => c,
            ViscositySoundSpeed::Book => {
                per_particle!(state.len(), (out), |i| {
                    material.book_sound_speed(e[i]).unwrap_or(c[i])
                });
                out
            }
        }
    }

    /// `Pi_ij` of every slot of the band into `pi`, once per pair (the pair's left particle
    /// as `i`; `Pi` does not depend on the orientation). Slots of pairs that are not
    /// approaching get a value too; the sums skip them. With `switched`, each `Pi_ij` is
    /// scaled by `(alpha_i + alpha_j) / (2 alpha)` from the particles' own `alpha` (a
    /// viscosity switch, [`super::switch`]).
    pub(super) fn pair_pass(
        &self,
        state: &Particles,
        band: &Neighbours,
        c: &[f64],
        switched: bool,
        pi: &mut Vec<f64>,
    ) {
        pi.resize(band.slots(), 0.0);
        let (alpha, beta, eta2) = (self.alpha, self.beta, self.eta_factor * self.eta_factor);
        let scale = switched.then(|| (state.alpha.as_slice(), 0.5 / alpha));
        pi_pass(state, band, c, [alpha, beta, eta2], scale, pi);
    }

    /// What the pair terms read.
    /// `pi`, `dw`, `near`: the workspace's per-slot `Pi`, `dW/dx` and support rule.
    pub(super) fn pair_terms<'a>(
        &self,
        state: &'a Particles,
        pi: &'a [f64],
        dw: &'a [f64],
        near: &'a [u8],
    ) -> PairTerms<'a> {
        PairTerms {
            state,
            pi,
            dw,
            near,
        }
    }
}

/// What Monaghan's `Pi_ij` reads of one pair, its left particle as `i`.
pub(super) struct Pair {
    /// `x_i - x_j`
    pub dx: f64,
    /// `v_i - v_j`
    pub dvel: f64,
    /// the pair's smoothing length `h_ij`
    pub hij: f64,
    /// `[c_i, c_j]`, the sound speeds the viscosity uses
    pub c: [f64; 2],
    /// `[rho_i, rho_j]`
    pub rho: [f64; 2],
}

/// Monaghan's `Pi_ij` of one pair (the module's formula, whether or not the pair approaches)
/// with `[alpha, beta, eta_factor^2]`, in one division: with `mu = num / den`,
/// `Pi = (-alpha c mu + beta mu^2) / rho = num (-alpha c den + beta num) / (den^2 rho)`.
/// The one implementation of `Pi_ij`, for the gathers' per-slot pass and SPH's pair-once
/// sweep alike.
#[inline(always)]
pub(super) fn monaghan_pi(pair: &Pair, [alpha, beta, eta2]: [f64; 3]) -> f64 {
    let (dx, hij) = (pair.dx, pair.hij);
    let approach = pair.dvel * dx;
    let mu_num = hij * approach;
    let mu_den = dx * dx + eta2 * hij * hij;
    let c = 0.5 * (pair.c[0] + pair.c[1]);
    let rho = 0.5 * (pair.rho[0] + pair.rho[1]);
    mu_num * (-alpha * c * mu_den + beta * mu_num) / (mu_den * mu_den * rho)
}

simd_fn! {
/// The body of [`ArtificialViscosity::pair_pass`].
fn pi_pass(
    state: &Particles,
    band: &Neighbours,
    c: &[f64],
    coefficients: [f64; 3],
    scale: Option<(&[f64], f64)>,
    pi: &mut [f64],
) {
    let (x, v, h, rho) = (&state.x[..], &state.v[..], &state.h[..], &state.rho[..]);
    let uniform = uniform_length(h);
    parallel::for_each_piece_if(parallel::worth_splitting(band.particles()), 0..pi.len(), pi, &|r, pi: &mut [f64]| {
        for (d, r0, at, len) in diagonal_pieces(band, r) {
            let (i, j) = (r0..r0 + len, r0 + d..r0 + d + len);
            let (xi, xj, vi, vj) = (&x[i.clone()], &x[j.clone()], &v[i.clone()], &v[j.clone()]);
            let (hi, hj, ci, cj) = (&h[i.clone()], &h[j.clone()], &c[i.clone()], &c[j.clone()]);
            let (rhoi, rhoj) = (&rho[i], &rho[j]);
            let pi = &mut pi[at..at + len];
            // the sums read Pi only where a pair is approaching: skip runs without one (a
            // fluid at rest), the divisions being most of the cost
            let approaching = (0..len).fold(false, |any, l| {
                any | ((vi[l] - vj[l]) * (xi[l] - xj[l]) < 0.0)
                    | ((vi[l] - vj[l]) * (xi[l] - xj[l])).is_nan()
            });
            if !approaching {
                continue;
            }
            // the pair's h_ij: one value for all (the lengths not loaded) or each pair's mean
            macro_rules! pi_of_pairs {
                ($hij:expr) => {
                    for l in 0..len {
                        let pair = Pair {
                            dx: xi[l] - xj[l],
                            dvel: vi[l] - vj[l],
                            hij: $hij(l),
                            c: [ci[l], cj[l]],
                            rho: [rhoi[l], rhoj[l]],
                        };
                        pi[l] = monaghan_pi(&pair, coefficients);
                    }
                };
            }
            match uniform {
                Some(h0) => pi_of_pairs!(|_| h0),
                None => pi_of_pairs!(|l: usize| 0.5 * (hi[l] + hj[l])),
            }
            if let Some((a, half_inv_max)) = scale {
                let (ai, aj) = (&a[r0..r0 + len], &a[r0 + d..r0 + d + len]);
                for l in 0..len {
                    pi[l] *= (ai[l] + aj[l]) * half_inv_max;
                }
            }
        }
    });
}
}

/// The viscosity bound to a state: its `Pi_ij` per slot.
#[derive(Clone, Copy)]
pub(super) struct PairTerms<'a> {
    state: &'a Particles,
    pi: &'a [f64],
    dw: &'a [f64],
    near: &'a [u8],
}

impl PairTerms<'_> {
    /// Add the viscous momentum and energy terms of the particles `start .. end` to their
    /// accumulators `dv`, `de` (one per particle of the block).
    #[inline(always)]
    pub(super) fn add(
        &self,
        band: &Neighbours,
        start: usize,
        end: usize,
        dv: &mut [f64; BLOCK],
        de: &mut [f64; BLOCK],
    ) {
        let s = self.state;
        let (x, v, m) = (&s.x[..], &s.v[..], &s.m[..]);
        let (dw, near) = (self.dw, self.near);
        for run in runs(band, start, end) {
            let (xi, xj, nk) = (run.mine(x), run.theirs(x), run.pair(near));
            let (vi, vj, mj) = (run.mine(v), run.theirs(v), run.theirs(m));
            let (pik, dwk, sign) = (run.pair(self.pi), run.pair(dw), run.sign());
            let (acc_v, acc_e) = (run.acc(dv), run.acc(de));
            for l in 0..run.len {
                // dx, dv change sign with the orientation of the pair; approach, Pi do not
                let dvel = vi[l] - vj[l];
                let approach = dvel * (xi[l] - xj[l]);
                let pi = pik[l];
                let dw = sign * dwk[l];
                let heat = 0.5 * pi * dvel * dw;
                // approaching pairs only (as the book's `if approach < 0`: NaN is not skipped)
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                let active = (nk[l] != 0) & !(approach >= 0.0);
                acc_v[l] -= in_support(active, mj[l] * pi * dw);
                acc_e[l] += in_support(active, mj[l] * heat);
            }
        }
    }
}
