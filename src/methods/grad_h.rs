//! Adaptive smoothing length with the grad-h terms (Springel & Hernquist 2002, MNRAS 333;
//! Price 2012, J. Comput. Phys. 231, eqs 26-33), for SPH with summation density.
//!
//! Each particle's `h_i` and density solve together, in 1D,
//!
//! ```text
//! rho_i = sum_j m_j W(x_i - x_j, h_i)   (self term included),   rho_i h_i = eta m_i   (eq. 26)
//! ```
//!
//! by Newton-Raphson on `f(h) = eta m_i / h - rho_i(h)`, `f'(h) = -(rho_i / h) Omega_i`, with
//!
//! ```text
//! Omega_i = 1 - (dh_i/drho_i) sum_j m_j dW_ij(h_i)/dh_i,   dh/drho = -h / rho   (eq. 27).
//! ```
//!
//! The iteration stops when every particle's Newton step is below
//! [`AdaptiveSmoothing::tolerance`] of its `h`; one that has not stopped after
//! [`AdaptiveSmoothing::max_iterations`] is a classified failure
//! ([`FailureCause::SmoothingLength`]), as is an `h` grown past the reach of the pair search
//! or an `Omega <= 0`. The equations of motion then evaluate the kernel at each particle's own
//! length (eqs 32-33, `a_i = p_i / (Omega_i rho_i^2)`):
//!
//! ```text
//! dv_i/dt = -sum_j m_j (a_i dW_ij(h_i)/dx_i + a_j dW_ij(h_j)/dx_i),
//! de_i/dt = a_i sum_j m_j (v_i - v_j) dW_ij(h_i)/dx_i,
//! drho_i/dt = (1 / Omega_i) sum_j m_j (v_i - v_j) dW_ij(h_i)/dx_i,   dh_i/dt = -(h_i / rho_i) drho_i/dt,
//! ```
//!
//! which conserve momentum and total energy pairwise. `dh/dt` carries `h` through the leapfrog
//! (the predicted `h` is the iteration's first guess, so it usually stops after one or two
//! steps). The dissipation (viscosity, conductivity) uses the pair's mean gradient
//! `(dW_ij(h_i) + dW_ij(h_j)) / 2`, symmetric in the pair. Kernels at `h_i` and `h_j` reach
//! `2 max(h_i, h_j)`, so the method asks the search for [`SupportRule::Larger`], with a margin
//! [`AdaptiveSmoothing::search_margin`] for the lengths to grow within one evaluation.

use super::cost::PairCost;
use super::pairs::Outputs4;
use super::{
    BLOCK, Workspace, diagonal_pieces, for_each_block, in_support, per_particle, runs, simd_fn,
};
use crate::failure::{FailureCause, SimulationFailure};
use crate::kernel;
use crate::neighbors::{NeighborSearch, Neighbours, SearchMethod, SupportRule};
use crate::parallel;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Counted work per pair, beyond SPH's (whose kernel, density sum and viscosity it replaces
/// or shares): two density iterations, each a kernel with `W` and `dW/dh` from both sides
/// (2 x 2 x 27, 2 x 2 divisions), the gradient pass at both lengths with the mean
/// (2 x 22 + 3, 2 divisions), and the grad-h force and energy sums (2 x 14 against SPH's
/// 2 x 13), less SPH's own kernel and density sum (26, 2 divisions).
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 135.0,
    divisions: 8.0,
};

/// Adaptive smoothing-length parameters: one set for every N and every problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveSmoothing {
    /// `eta` of `rho h = eta m`, which makes `h / dx = eta` wherever the particles are locally
    /// even. Default 1: the cubic spline's lattice sums (the density's `dx sum W` and the
    /// pressure force's sum across a cut) are exact only at whole `h / dx`, and between whole
    /// values they leave an error of order 1e-3 that no refinement removes
    /// ([`crate::kernel::lattice_sum`]; docs/shock-tube-order-floor.md). At Price's (2012,
    /// section 3.2) and PySPH's 1.2 it sets an L1(rho) floor near 1e-3 on the paper's shock
    /// tube. 1 and 2 are exact; 1 needs half the neighbours (the shock-tube report's eta table
    /// gives L1(rho) at N = 400 for 1, 1.2, 1.5 and 2).
    pub eta: f64,
    /// Relative Newton step below which `h` has converged.
    pub tolerance: f64,
    /// Iterations before the solve is a classified failure.
    pub max_iterations: usize,
    /// Factor `k` of the search's support rule `2 k max(h_i, h_j)`: how far `h` may grow in
    /// one evaluation before the pairs found for it could be incomplete.
    pub search_margin: f64,
}

impl Default for AdaptiveSmoothing {
    fn default() -> Self {
        Self {
            eta: 1.0,
            tolerance: 1e-8,
            max_iterations: 30,
            search_margin: 1.1,
        }
    }
}

/// A pair search of the method's own, for lengths that outgrew the integrator's band.
#[derive(Debug, Clone)]
pub(crate) struct OwnBand {
    search: NeighborSearch,
    /// The pairs it found last.
    pub band: Neighbours,
}

impl Default for OwnBand {
    fn default() -> Self {
        Self {
            search: NeighborSearch::new(SearchMethod::Sorted),
            band: Neighbours::default(),
        }
    }
}

/// Why the solve stopped without an answer.
enum Stop {
    /// A length outgrew the search (with the particle and its growth ratio).
    OutsideSearch(usize, f64),
    /// Any other failure.
    Failed(SimulationFailure),
}

impl AdaptiveSmoothing {
    /// The support rule the search must use.
    pub fn support(&self) -> SupportRule {
        SupportRule::Larger(self.search_margin)
    }

    /// Set `h_i = eta m_i / rho_i` from the scene's densities, then solve eq. (26) with the
    /// summation density (a state that does not settle is left for the first evaluation to
    /// classify).
    pub(super) fn initialise(&self, state: &mut Particles) {
        for i in 0..state.len() {
            state.h[i] = self.eta * state.m[i] / state.rho[i];
        }
        let mut own = OwnBand::default();
        let mut work = Workspace::default();
        work.particles(state.len());
        own.search
            .band_with(&state.x, &state.h, self.support(), &mut own.band);
        let band = own.band.clone();
        let _ = self.density(state, &band, &mut work, &mut own);
    }

    /// Solve eq. (26) from the current `h`: `state.h`, `state.rho` and `Omega` of the
    /// solution, then the per-pair gradients the rates read. When a length outgrows the
    /// reach of `band`, the pairs are found again into `own` and the solve goes on from there
    /// (true: the rates must use `own.band`).
    pub(super) fn density(
        &self,
        state: &mut Particles,
        band: &Neighbours,
        work: &mut Workspace,
        own: &mut OwnBand,
    ) -> Result<bool, SimulationFailure> {
        let mut replaced = false;
        let mut last = (0, f64::NAN);
        for _ in 0..self.max_iterations {
            let b = if replaced { &own.band } else { band };
            match self.solve(state, b, work) {
                Ok(()) => {
                    gradient_pass(state, b, work);
                    // the first sum, on the integrator's pairs, is the evaluation's own visit
                    work.extra_pair_visits =
                        work.extra_pair_visits.saturating_sub(band.pair_count());
                    return Ok(replaced);
                }
                Err(Stop::Failed(f)) => return Err(f),
                Err(Stop::OutsideSearch(i, ratio)) => last = (i, ratio),
            }
            own.search
                .band_with(&state.x, &state.h, self.support(), &mut own.band);
            replaced = true;
        }
        Err(failure(state, last.0, last.1))
    }

    fn solve(
        &self,
        state: &mut Particles,
        band: &Neighbours,
        work: &mut Workspace,
    ) -> Result<(), Stop> {
        let n = state.len();
        work.search_h.clear();
        work.search_h.extend_from_slice(&state.h);
        for _ in 0..self.max_iterations {
            density_sums(state, band, &mut work.new_rho, &mut work.dwdh);
            // every sum visits every pair ([`Self::density`] takes the evaluation's own visit off)
            work.extra_pair_visits += band.pair_count();
            newton_steps(self.eta, state, work);
            let worst = largest_relative_step(&work.slope_v, &state.h);
            if !worst.is_finite() {
                let i = (0..n).find(|&i| !work.slope_v[i].is_finite()).unwrap_or(0);
                return Err(Stop::Failed(failure(state, i, work.slope_v[i])));
            }
            if worst <= self.tolerance {
                if let Some(i) = work.omega.iter().position(|&o| o.is_nan() || o <= 0.0) {
                    return Err(Stop::Failed(failure(state, i, work.omega[i])));
                }
                state.rho.copy_from_slice(&work.new_rho);
                return Ok(());
            }
            let margin = self.search_margin;
            if take_steps(&mut state.h, &work.slope_v, &work.search_h, margin) {
                let grown = (0..n).find(|&i| state.h[i] > margin * work.search_h[i]);
                let i = grown.expect("a length that grew past the search's reach");
                return Err(Stop::OutsideSearch(i, state.h[i] / work.search_h[i]));
            }
        }
        let i = (0..n)
            .max_by(|&a, &b| {
                let r = |k: usize| (work.slope_v[k] / state.h[k]).abs();
                r(a).total_cmp(&r(b))
            })
            .unwrap_or(0);
        Err(Stop::Failed(failure(state, i, work.slope_v[i])))
    }
}

simd_fn! {
/// One Newton iteration's per-particle part at the current `h`, from the sums of
/// [`density_sums`] in `work.new_rho` and `work.dwdh`: the steps `f / f'` into
/// `work.slope_v` and the grad-h factor `Omega` (eq. 27) into `work.omega`.
fn newton_steps(eta: f64, state: &Particles, work: &mut Workspace) {
    let n = state.len();
    let (m, h, rho_sum, dwdh) = (&state.m[..], &state.h[..], &work.new_rho[..], &work.dwdh[..]);
    let (step, omega) = (&mut work.slope_v, &mut work.omega);
    omega.resize(n, 0.0);
    per_particle!(n, (step, omega), |i| {
        let rho_h = eta * m[i] / h[i];
        let omega = 1.0 + h[i] / rho_sum[i] * dwdh[i];
        let slope = -(rho_h / h[i]) - dwdh[i];
        ((rho_h - rho_sum[i]) / slope, omega)
    });
}
}

/// Lanes of [`largest_relative_step`]'s maximum.
const MAX_LANES: usize = 4;

simd_fn! {
/// The largest `|step_i / h_i|`, 0 for none; a NaN ratio is passed over as [`f64::max`]
/// passes it over. Maxima in lanes, then across them: a maximum is exact and the same in any
/// order, so this is the particle-order fold bit for bit.
fn largest_relative_step(step: &[f64], h: &[f64]) -> f64 {
    let mut lanes = [0.0f64; MAX_LANES];
    let (whole, rest) = step.split_at(step.len() / MAX_LANES * MAX_LANES);
    for (s, h) in whole.chunks_exact(MAX_LANES).zip(h.chunks_exact(MAX_LANES)) {
        for l in 0..MAX_LANES {
            lanes[l] = lanes[l].max((s[l] / h[l]).abs());
        }
    }
    let tail = rest.iter().zip(&h[whole.len()..]);
    let worst = tail.fold(0.0f64, |w, (s, h)| w.max((s / h).abs()));
    lanes.into_iter().fold(worst, f64::max)
}
}

simd_fn! {
/// `h_i - step_i`, never below `h_i / 2` (a Newton step from far off does not more than
/// halve `h`); whether a new `h_i` exceeds `margin` times its `searched` length.
fn take_steps(h: &mut [f64], step: &[f64], searched: &[f64], margin: f64) -> bool {
    let mut grown = false;
    for ((h, s), searched) in h.iter_mut().zip(step).zip(searched) {
        *h = (*h - s).max(0.5 * *h);
        grown |= *h > margin * searched;
    }
    grown
}
}

/// The classified failure at particle `i` (the time is filled in by the integrator).
fn failure(state: &Particles, i: usize, value: f64) -> SimulationFailure {
    SimulationFailure {
        cause: FailureCause::SmoothingLength,
        time: f64::NAN,
        particle: i,
        x: state.x[i],
        value,
    }
}

simd_fn! {
/// `sum_j m_j W(x_i - x_j, h_i)` and `sum_j m_j dW(x_i - x_j, h_i)/dh_i` of every particle,
/// self terms included, each kernel at the summing particle's own length.
fn density_sums(state: &Particles, band: &Neighbours, rho: &mut Vec<f64>, dwdh: &mut Vec<f64>) {
    let (x, m, h) = (&state.x[..], &state.m[..], &state.h[..]);
    let n = state.len();
    rho.resize(n, 0.0);
    dwdh.resize(n, 0.0);
    for_each_block(n, (rho.as_mut_slice(), dwdh.as_mut_slice()), &|start, end, (rho, dwdh): (&mut [f64], &mut [f64])| {
        let (mut sum_w, mut sum_dh) = ([0.0; BLOCK], [0.0; BLOCK]);
        for (l, i) in (start..end).enumerate() {
            let (w, _, dh) = kernel::w_dw_dh_select(0.0, h[i]);
            (sum_w[l], sum_dh[l]) = (m[i] * w, m[i] * dh);
        }
        for run in runs(band, start, end) {
            let (xi, xj, hi, mj) = (run.mine(x), run.theirs(x), run.mine(h), run.theirs(m));
            let (acc_w, acc_dh) = (run.acc(&mut sum_w), run.acc(&mut sum_dh));
            for l in 0..run.len {
                // zero outside 2 h_i: the band's wider pairs add nothing
                let (w, _, dh) = kernel::w_dw_dh_select(xi[l] - xj[l], hi[l]);
                acc_w[l] += mj[l] * w;
                acc_dh[l] += mj[l] * dh;
            }
        }
        let len = end - start;
        rho.copy_from_slice(&sum_w[..len]);
        dwdh.copy_from_slice(&sum_dh[..len]);
    });
}
}

/// The per-slot outputs of [`gradient_pass`]: the mean gradient, those at the left and right
/// lengths, and the support rule.
type GradientSlots<'a> = (
    (&'a mut [f64], &'a mut [f64]),
    (&'a mut [f64], &'a mut [u8]),
);

simd_fn! {
/// Per pair (the left particle as `i`): `dW_ij/dx_i` at `h_i` and at `h_j`, their mean
/// (the dissipation's), and the support rule `|x_i - x_j| < 2 max(h_i, h_j)`.
fn gradient_pass(state: &Particles, band: &Neighbours, work: &mut Workspace) {
    let (x, h) = (&state.x[..], &state.h[..]);
    let slots = band.slots();
    for v in [&mut work.dw, &mut work.dw_left_h, &mut work.dw_right_h] {
        v.resize(slots, 0.0);
    }
    work.near.resize(slots, 0);
    work.w.clear();
    let outputs = ((work.dw.as_mut_slice(), work.dw_left_h.as_mut_slice()), (work.dw_right_h.as_mut_slice(), work.near.as_mut_slice()));
    parallel::for_each_piece_if(
        parallel::worth_splitting(band.particles()),
        0..slots,
        outputs,
        &|r, ((dw, dwl), (dwr, near)): GradientSlots<'_>| {
            for (d, p0, at, len) in diagonal_pieces(band, r) {
                let (xi, xj) = (&x[p0..p0 + len], &x[p0 + d..p0 + d + len]);
                let (hi, hj) = (&h[p0..p0 + len], &h[p0 + d..p0 + d + len]);
                for l in 0..len {
                    let dx = xi[l] - xj[l];
                    let (a, b) = (kernel::w_and_dw_dx_select(dx, hi[l]).1, kernel::w_and_dw_dx_select(dx, hj[l]).1);
                    (dwl[at + l], dwr[at + l], dw[at + l]) = (a, b, 0.5 * (a + b));
                    near[at + l] = SupportRule::Larger(1.0).holds(xi[l], xj[l], hi[l], hj[l]) as u8;
                }
            }
        },
    );
}
}

simd_fn! {
/// Eqs (32)-(33): momentum, energy, `drho/dt` and `dh/dt`, then the dissipation's terms.
pub(super) fn rates(
    options: &super::Method,
    viscosity: Option<&super::ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    work: &mut Workspace,
    rates: &mut super::Rates,
) {
    let (m, v, p, rho, h) = (&state.m[..], &state.v[..], &state.p[..], &state.rho[..], &state.h[..]);
    let omega = &work.omega[..];
    {
        let a = &mut work.aux;
        per_particle!(state.len(), (a), |i| { p[i] / (omega[i] * rho[i] * rho[i]) });
    }
    let visc = viscosity.map(|v| v.pair_terms(state, &work.visc_pi, &work.dw, &work.near));
    let cond = super::conduction::conduction(options, state, work);
    let (a, near) = (work.aux.as_slice(), work.near.as_slice());
    let (dwl, dwr) = (work.dw_left_h.as_slice(), work.dw_right_h.as_slice());
    let outputs: Outputs4 = (
        (rates.drho.as_mut_slice(), rates.dv.as_mut_slice()),
        (rates.de.as_mut_slice(), rates.dh.as_mut_slice()),
    );
    for_each_block(state.len(), outputs, &|start, end, ((drho, dv), (de, dh)): Outputs4| {
        let (mut sum_v, mut sum_div, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        for run in runs(band, start, end) {
            // the summing particle's own length: the pair's left one's for the first side
            let (own, other) = match run.side {
                super::pairs::Side::First => (run.pair(dwl), run.pair(dwr)),
                super::pairs::Side::Second => (run.pair(dwr), run.pair(dwl)),
            };
            let (ai, aj, vi, vj, mj) = (run.mine(a), run.theirs(a), run.mine(v), run.theirs(v), run.theirs(m));
            let (nk, sign) = (run.pair(near), run.sign());
            let (acc_v, acc_div) = (run.acc(&mut sum_v), run.acc(&mut sum_div));
            for l in 0..run.len {
                let (dw_own, dw_other) = (sign * own[l], sign * other[l]);
                let near = nk[l] != 0;
                acc_v[l] -= in_support(near, mj[l] * (ai[l] * dw_own + aj[l] * dw_other));
                acc_div[l] += in_support(near, mj[l] * (vi[l] - vj[l]) * dw_own);
            }
        }
        if let Some(visc) = &visc {
            visc.add(band, start, end, &mut sum_v, &mut sum_de);
        }
        if let Some(cond) = &cond {
            cond.add(band, start, end, &mut sum_de);
        }
        for (l, i) in (start..end).enumerate() {
            let rate_rho = sum_div[l] / omega[i];
            (drho[l], dv[l]) = (rate_rho, sum_v[l]);
            (de[l], dh[l]) = (a[i] * sum_div[l] + sum_de[l], -h[i] / rho[i] * rate_rho);
        }
    });
}
}
