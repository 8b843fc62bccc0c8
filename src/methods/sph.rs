//! Traditional SPH as in Liu & Liu's book and code (the paper's "traditional SPH").
//!
//! - density: summation `rho_i = sum_j m_j W_ij` including the self term `m_i W(0, h_i)`, or the
//!   continuity form `drho_i/dt = sum_j m_j (v_i - v_j) dW_ij/dx_i`;
//! - momentum: `dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) dW_ij/dx_i`;
//! - energy: `de_i/dt = (1/2) sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) (v_i - v_j) dW_ij/dx_i`.
//!
//! With Monaghan's viscosity ([`super::viscosity`]) `Pi_ij` joins the stress term
//! `p_i/rho_i^2 + p_j/rho_j^2` pair by pair, so each particle's momentum and energy are one sum
//! over its neighbours.
//!
//! The pairwise terms are antisymmetric, so momentum and total energy are conserved to
//! round-off by the rates.

use super::cost::PairCost;
use super::pairs::Run;
use super::viscosity::ArtificialViscosity;
use super::{
    BLOCK, DensityForm, Method, Rates, Workspace, for_each_block, in_support, per_particle, runs,
    simd_fn,
};
use crate::kernel;
use crate::neighbors::Neighbours;
use crate::particles::Particles;

/// Counted work per pair (the paper's form: summation density, fixed h, viscosity), which
/// runs on the pair-once sweep ([`super::pair_once`]): kernel with W 24 (no division:
/// `q = |dx| (1/h)` with `1/h` hoisted for one h, the outer piece times `1/6`) + support
/// rule 3 in the density sweep; density sum 2 x 2; the rates sweep forms `dx`, `|dx|`, `q`,
/// `2 - q` again (4) and the support rule again (3); viscosity Pi 23 (1 div); force terms 24
/// (shared by the pair's two particles: `v_i - v_j`, the stress sum, `dx`, the approach
/// test, `+ Pi`, `dvw`, 6; each particle's momentum and energy terms, masks and sums, 2 x 9).
/// The gathers (one length per particle, [`rates`]) count 86: the kernel and support once,
/// the force 2 x 16 (2 x 19 where the velocity divergence is summed too).
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 85.0,
    divisions: 1.0,
};

simd_fn! {
/// Summation density with the self term.
pub(super) fn summation_density(state: &mut Particles, band: &Neighbours, work: &Workspace) {
    let (m, h) = (&state.m[..], &state.h[..]);
    let (w, near) = (work.w.as_slice(), work.near.as_slice());
    for_each_block(state.rho.len(), state.rho.as_mut_slice(), &|start, end, rho: &mut [f64]| {
        let mut sum = [0.0; BLOCK];
        for (s, i) in sum.iter_mut().zip(start..end) {
            *s = m[i] * kernel::w(0.0, h[i]);
        }
        for run in runs(band, start, end) {
            let (nk, mj, wk) = (run.pair(near), run.theirs(m), run.pair(w));
            let acc = run.acc(&mut sum);
            for l in 0..run.len {
                acc[l] += in_support(nk[l] != 0, mj[l] * wk[l]);
            }
        }
        rho.copy_from_slice(&sum[..end - start]);
    });
}
}

/// A pair's stress term from `p_i/rho_i^2 + p_j/rho_j^2` (`stresses`): with `VISCOUS`,
/// Monaghan's `pi` joins it where the pair approaches (`(v_i - v_j)(x_i - x_j)` not `>= 0`, as
/// the book's `if approach < 0`; NaN is not skipped). Either particle of the pair gets the same
/// value (`dvel`, `dx` change sign together).
#[inline(always)]
pub(super) fn stress<const VISCOUS: bool>(stresses: f64, dvel: f64, dx: f64, pi: f64) -> f64 {
    if VISCOUS {
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let approaching = !(dvel * dx >= 0.0);
        stresses + in_support(approaching, pi)
    } else {
        stresses
    }
}

/// One particle's terms of a pair in eqs (1)-(2): `m_j S dW/dx_i` (subtracted from its
/// `dv/dt`) and `m_j S (v_i - v_j) dW/dx_i / 2` (added to its `de/dt`), from the neighbour's
/// mass `mj`, the pair's stress term `S` ([`stress`]), the particle's `dw = dW_ij/dx_i` and
/// `dvw = (v_i - v_j) dW_ij/dx_i`. The one implementation of SPH's pair terms, for the
/// gathers and the pair-once sweep ([`super::pair_once`]) alike.
#[inline(always)]
pub(super) fn momentum_energy(mj: f64, stress: f64, dw: f64, dvw: f64) -> (f64, f64) {
    (mj * stress * dw, 0.5 * mj * stress * dvw)
}

/// What the momentum, energy and continuity sums of eqs (1)-(2) read.
struct ForceTerms<'a> {
    /// `p_j / rho_j^2` of every particle.
    stress_term: &'a [f64],
    x: &'a [f64],
    v: &'a [f64],
    m: &'a [f64],
    dw: &'a [f64],
    near: &'a [u8],
    /// Monaghan's `Pi_ij` of every pair (empty without the viscosity).
    pi: &'a [f64],
}

impl ForceTerms<'_> {
    /// Add one run's terms to the block's `(dv, de, drho)` sums: with `VISCOUS` the pair's
    /// `Pi_ij` joins its stress term, `p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij` (approaching pairs
    /// only, as the book's `if approach < 0`; NaN is not skipped), so one sum carries both;
    /// `drho` only `DIVERGENCE`.
    #[inline(always)]
    fn add<const VISCOUS: bool, const DIVERGENCE: bool>(
        &self,
        run: &Run,
        (sum_dv, sum_de, sum_drho): (&mut [f64; BLOCK], &mut [f64; BLOCK], &mut [f64; BLOCK]),
    ) {
        let nk = run.pair(self.near);
        let (si, sj) = (run.mine(self.stress_term), run.theirs(self.stress_term));
        let (xi, xj) = (run.mine(self.x), run.theirs(self.x));
        let (vi, vj, mj) = (run.mine(self.v), run.theirs(self.v), run.theirs(self.m));
        let (dwk, pik) = (
            run.pair(self.dw),
            if VISCOUS { run.pair(self.pi) } else { &[] },
        );
        let sign = run.sign();
        let (acc_v, acc_e, acc_rho) = (run.acc(sum_dv), run.acc(sum_de), run.acc(sum_drho));
        for l in 0..run.len {
            let dw = sign * dwk[l];
            let dvel = vi[l] - vj[l];
            let pi = if VISCOUS { pik[l] } else { 0.0 };
            let stress = stress::<VISCOUS>(si[l] + sj[l], dvel, xi[l] - xj[l], pi);
            let dvw = dvel * dw;
            let near = nk[l] != 0;
            let (momentum, energy) = momentum_energy(mj[l], stress, dw, dvw);
            acc_v[l] -= in_support(near, momentum);
            acc_e[l] += in_support(near, energy);
            if DIVERGENCE {
                acc_rho[l] += in_support(near, mj[l] * dvw);
            }
        }
    }
}

simd_fn! {
/// Momentum, energy and (continuity) density rates with the viscosity's terms, then the
/// conductivity's.
pub(super) fn rates(
    options: &Method,
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    work: &mut Workspace,
    rates: &mut Rates,
) {
    let (x, m, v, p, rho) = (
        &state.x[..],
        &state.m[..],
        &state.v[..],
        &state.p[..],
        &state.rho[..],
    );
    {
        let stress_term = &mut work.aux;
        per_particle!(state.len(), (stress_term), |i| { p[i] / (rho[i] * rho[i]) });
    }
    let (stress_term, dw, near) = (work.aux.as_slice(), work.dw.as_slice(), work.near.as_slice());
    let viscous = viscosity.is_some();
    let cond = super::conduction::conduction(options, state, work);
    // sum_j m_j (v_i - v_j) dW_ij/dx_i: the continuity rate, and what a viscosity switch and
    // eq. (28) read; otherwise it is not summed and its rate is left at zero
    let divergence = options.density == DensityForm::Continuity
        || options.active_switch().is_some()
        || options.evolve_smoothing_length;
    let outputs = (
        rates.drho.as_mut_slice(),
        rates.dv.as_mut_slice(),
        rates.de.as_mut_slice(),
    );
    for_each_block(
        state.len(),
        outputs,
        &|start, end, (drho, dv, de): (&mut [f64], &mut [f64], &mut [f64])| {
            let (mut sum_drho, mut sum_dv, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
            let pi = work.visc_pi.as_slice();
            let terms = ForceTerms { stress_term, x, v, m, dw, near, pi };
            for run in runs(band, start, end) {
                // the choices outside the lane loop (a flag inside one compiles to masked
                // loads and stores)
                let sums = (&mut sum_dv, &mut sum_de, &mut sum_drho);
                match (viscous, divergence) {
                    (true, true) => terms.add::<true, true>(&run, sums),
                    (true, false) => terms.add::<true, false>(&run, sums),
                    (false, true) => terms.add::<false, true>(&run, sums),
                    (false, false) => terms.add::<false, false>(&run, sums),
                }
            }
            if let Some(cond) = &cond {
                cond.add(band, start, end, &mut sum_de);
            }
            let len = end - start;
            // -rho div v: the continuity rate, and what a viscosity switch reads
            drho.copy_from_slice(&sum_drho[..len]);
            dv.copy_from_slice(&sum_dv[..len]);
            de.copy_from_slice(&sum_de[..len]);
        },
    );
}
}
