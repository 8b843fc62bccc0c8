//! Inutsuka's Godunov SPH (GSPH; Inutsuka 2002, J. Comput. Phys. 179, 238-267), in 1D.
//!
//! Each pair `(i, j)` solves a Riemann problem at its interface, with the exact solver
//! ([`crate::riemann::exact`], Toro ch. 4) or HLLC ([`crate::riemann::hllc`], Toro ch. 10, as
//! Puri & Ramachandran 2014, J. Comput. Phys. 270 use it), and the particles exchange momentum
//! and energy through its `p*_ij` and `v*_ij` (Inutsuka eqs 52-60, written for 1D):
//!
//! ```text
//! rho_i     = sum_j m_j W(x_i - x_j, h_i)                (self term included)      eq. (52)
//! G_ij      = V2_ij(h_i) dW(x_i - x_j, h_i)/dx_i + V2_ij(h_j) dW(x_i - x_j, h_j)/dx_i
//! dv_i/dt   = -sum_j m_j p*_ij G_ij                                                eq. (59)
//! de_i/dt   = -sum_j m_j p*_ij (v*_ij - v_i) G_ij                                  eq. (60)
//! ```
//!
//! **The smoothing length.** Inutsuka's density kernel has width `h` and his force kernel
//! `sqrt(2) h` (the convolution of two Gaussians of width `h`). The pair band holds the pairs
//! within `h_i + h_j`, so a force kernel wider than the particle's `h` would reach pairs the
//! band does not hold; and summing the density with `h / sqrt 2` instead (the same ratio
//! inside the band) was measured to tangle particles at the contact of Toro's test 1 at its
//! base `h = 1.5 dx` and at the shock tube's step of `0.001`. So both kernels use the
//! particle's `h`, as PySPH's GSPH does: Inutsuka's equations with the force kernel's width
//! as the one `h`.
//!
//! **`V2_ij`** ([`GsphVolume`]): the point form `V2_ij(h_i) = 1/rho_i^2`, `V2_ij(h_j) =
//! 1/rho_j^2` (Inutsuka's delta interpolation, Puri & Ramachandran's "I01"), or Inutsuka's
//! linear interpolation of the specific volume `V(x) = 1/rho` between the pair, `V(x) = C_ij
//! (x - x_mid) + D_ij`, `C_ij = (V_i - V_j)/(x_i - x_j)`, `D_ij = (V_i + V_j)/2` (eqs 55-57):
//! `V2_ij(h) = D_ij^2 + C_ij^2 sigma^2(h)` with `sigma^2` the variance of the product of two
//! kernels of width `h_d`, which for the Gaussian is `h_d^2 / 4` (Inutsuka's `h^2/4`) and for
//! the cubic spline (itself of variance `h_d^2 / 3`) about `h_d^2 / 6`; with Inutsuka's
//! `h_d = h / sqrt 2` of the force kernel's width `h` that is `h^2 / 12`. The interface sits at the midpoint (`s*_ij = 0`, as in
//! PySPH's default and Puri & Ramachandran). Each particle's kernel uses its own `h`
//! (Inutsuka's variable-h form); with one `h` everywhere `G_ij` is
//! `(V2_ij + V2_ij) dW/dx_i`.
//!
//! **Interface states** ([`Reconstruction`]): the particles' own `rho, v, p` (first order), or
//! Inutsuka's second-order states (eqs 62-66): each side's value extrapolated towards the
//! midpoint by its gradient, over half the pair distance less the distance `c dt / 2` that
//! the characteristics cover in half a step, `q_L = q_i + dq_i (dx - c_i dt)^+ / 2`. The
//! gradient is CSPM's normalised one (eq. 9 of the paper) and is limited per pair by the
//! monotonicity constraint of Iwasaki & Inutsuka (2011, MNRAS 418): the change across the pair
//! `dq_i dx` is replaced by `minmod(2 Dq, dq_i dx, 2 (2 dq_i dx - Dq))` with `Dq = q_j - q_i`
//! (zero unless all three agree in sign), so an extrapolated state never leaves
//! `[q_i, q_j]` and no new extremum appears.
//!
//! **Adaptive smoothing length** (`+adaptive-h`, [`Method::adaptive_h`]): Inutsuka's variable
//! smoothing length, `h_i = eta m_i / rho_i` (1D) with `rho_i` of eq. (52) summed at that
//! `h_i`, solved as a pair by the Newton iteration SPH's grad-h form uses
//! ([`super::grad_h::AdaptiveSmoothing`], the same `eta`). The rates are the equations above
//! unchanged, `G_ij` with each particle's own `h`; unlike SPH's grad-h form no `Omega` factor
//! enters (Inutsuka's force is not derived from the density's dependence on `h`), so the rates
//! still conserve momentum and energy pairwise, and `dh/dt` of eq. (28) only predicts the next
//! solve's first guess. A kernel at `h_i` reaches `2 h_i`, so the pairs are those within
//! `2 max(h_i, h_j)` ([`crate::neighbors::SupportRule::Larger`]).
//!
//! **Conservation.** `G_ji = -G_ij` and `p*`, `v*` belong to the pair, so
//! `sum_i m_i dv_i/dt = 0` and `sum_i m_i (de_i/dt + v_i dv_i/dt) = -sum_ij m_i m_j p* v* G_ij
//! = 0` to round-off (property-tested in `evaluate.rs`). Mass is exact (fixed masses).
//!
//! **Gas.** The exact solver needs each side's ratio of specific heats: it is taken from the
//! material as `gamma_i = rho_i c_i^2 / p_i` (exactly `gamma` for an ideal gas, up to
//! rounding). A pair whose Riemann problem the solver refuses or cannot solve stops the run
//! with [`FailureCause::RiemannSolver`] at the pair's left particle.
//!
//! **Determinism.** Each pair is solved by a scalar computation once per pair into the
//! workspace (no SIMD lanes: the exact solver iterates a data-dependent number of times), in
//! pieces of slots that depend on nothing else; the sums then visit each particle's
//! neighbours in ascending rank as every scheme's do. Both SIMD paths and any thread count
//! give the same bits.

use super::cost::PairCost;
use super::viscosity::ArtificialViscosity;
use super::{
    BLOCK, GsphVolume, Method, Rates, Reconstruction, RiemannSolver, Workspace, diagonal_pieces,
    for_each_block, per_particle, runs, simd_fn,
};
use crate::failure::{FailureCause, MIN_CSPM_DENOMINATOR, SimulationFailure};
use crate::kernel;
use crate::lanes::{in_support, select};
use crate::neighbors::Neighbours;
use crate::parallel;
use crate::particles::Particles;
use crate::riemann::exact::{self, GasState, RiemannError};
use crate::riemann::hllc;

/// Counted work per pair, for the exact solver at the three pressure-function evaluations it
/// typically needs on a developed shock tube (each about 40 flops and 3 divisions or roots):
/// two kernel gradients 2 x 17 (2 div); `V2_ij` 12 (1 div); states 12 (4 div: sound speeds and
/// `gamma`); solver 3 x 40 + 20 (9 div); flux 6; sums 2 x 8. HLLC replaces the solver's part
/// by about 45 flops and 4 divisions or roots.
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 220.0,
    divisions: 16.0,
};

/// Counted work per pair that the adaptive length adds to fixed-h GSPH (whose density sum and
/// kernel pass are not counted in [`PAIR_COST`]): two density iterations, each a kernel with
/// `W` and `dW/dh` (2 x 2 x 27, 2 x 2 divisions), the gradient pass at both lengths with the
/// mean (2 x 22 + 3, 2 divisions) and eq. (28)'s predictor (5).
pub(super) const ADAPTIVE_PAIR_COST: PairCost = PairCost {
    flops: 160.0,
    divisions: 6.0,
};

simd_fn! {
/// Eq. (52): `rho_i = sum_j m_j W(x_i - x_j, h_i)` with the self term (each particle's own
/// `h`, Inutsuka's variable-h form).
pub(super) fn summation_density(state: &mut Particles, band: &Neighbours, work: &Workspace) {
    let (m, h, x) = (&state.m[..], &state.h[..], &state.x[..]);
    let near = work.near.as_slice();
    for_each_block(state.rho.len(), state.rho.as_mut_slice(), &|start, end, rho: &mut [f64]| {
        let mut sum = [0.0; BLOCK];
        for (s, i) in sum.iter_mut().zip(start..end) {
            *s = m[i] * kernel::w(0.0, h[i]);
        }
        for run in runs(band, start, end) {
            let (nk, mj, hi) = (run.pair(near), run.theirs(m), run.mine(h));
            let (xi, xj) = (run.mine(x), run.theirs(x));
            let acc = run.acc(&mut sum);
            for l in 0..run.len {
                let w = kernel::w_and_dw_dx_select(xi[l] - xj[l], hi[l]).0;
                acc[l] += in_support(nk[l] != 0, mj[l] * w);
            }
        }
        rho.copy_from_slice(&sum[..end - start]);
    });
}
}

/// GSPH rates: per-particle slopes (second order), one Riemann problem per pair, the sums.
pub(super) fn rates(
    options: &Method,
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    dt: f64,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    {
        let (rho, c, p) = (&state.rho[..], &state.c[..], &state.p[..]);
        let gamma = &mut work.aux;
        per_particle!(state.len(), (gamma), |i| { rho[i] * c[i] * c[i] / p[i] });
    }
    let linear = options.reconstruction == Reconstruction::Linear;
    if linear {
        particle_slopes(state, band, work);
    }
    let setup = PairSetup {
        solver: options.riemann,
        volume: options.volume,
        linear,
        dt,
    };
    pair_fluxes(state, band, setup, work);
    if let Some(slot) = work.failed.iter().position(|&f| f != 0) {
        let (n, i) = (band.particles(), slot % band.particles());
        let j = i + slot / n + 1;
        return Err(SimulationFailure {
            cause: FailureCause::RiemannSolver,
            time: f64::NAN,
            particle: i,
            x: state.x[i],
            value: state.x[j] - state.x[i],
        });
    }
    exchange(viscosity, state, band, work, rates);
    Ok(())
}

/// What every pair's Riemann problem is set up with.
#[derive(Clone, Copy)]
struct PairSetup {
    solver: RiemannSolver,
    volume: GsphVolume,
    linear: bool,
    dt: f64,
}

simd_fn! {
/// CSPM gradients (eq. 9) of `rho`, `v`, `p` at every particle into `work.slope_rho`,
/// `slope_v`, `slope_p`; zero where the denominator has (nearly) vanished (first order there).
fn particle_slopes(state: &Particles, band: &Neighbours, work: &mut Workspace) {
    let (x, rho, v, p) = (&state.x[..], &state.rho[..], &state.v[..], &state.p[..]);
    let (volume, dw, near) = (&work.volume[..], &work.dw[..], &work.near[..]);
    let outputs = (
        work.slope_rho.as_mut_slice(),
        (work.slope_v.as_mut_slice(), work.slope_p.as_mut_slice()),
    );
    for_each_block(
        state.len(),
        outputs,
        &|start, end, (sr, (sv, sp)): (&mut [f64], (&mut [f64], &mut [f64]))| {
            // W_ij,x = dW/dx_j = -dW/dx_i: every term is `-= V_j (q_j - q_i) dw`
            let mut sums = [[0.0; BLOCK]; 4];
            for run in runs(band, start, end) {
                let (nk, volj, dwk, sign) = (run.pair(near), run.theirs(volume), run.pair(dw), run.sign());
                for (k, q) in [x, rho, v, p].into_iter().enumerate() {
                    let (qi, qj) = (run.mine(q), run.theirs(q));
                    let acc = run.acc(&mut sums[k]);
                    for l in 0..run.len {
                        acc[l] -= in_support(nk[l] != 0, volj[l] * (qj[l] - qi[l]) * sign * dwk[l]);
                    }
                }
            }
            let [d, g_rho, g_v, g_p] = &sums;
            for l in 0..end - start {
                let ok = d[l].abs() >= MIN_CSPM_DENOMINATOR;
                let slope = |g: f64| select(ok, g / d[l], 0.0);
                (sr[l], sv[l], sp[l]) = (slope(g_rho[l]), slope(g_v[l]), slope(g_p[l]));
            }
        },
    );
}
}

/// One side of a pair as its Riemann problem sees it.
#[derive(Clone, Copy)]
struct Side {
    rho: f64,
    v: f64,
    p: f64,
    c: f64,
    gamma: f64,
    h: f64,
    slopes: [f64; 3],
}

impl Side {
    /// The state at the interface: the particle's own (first order) or extrapolated towards
    /// the particle `other`, `dx` away (signed), by the fraction `reach` of the pair distance
    /// (`(|dx| - c dt)^+ / (2 |dx|)`), with slopes limited against `other` (module docs).
    fn state(&self, other: &Side, dx: f64, reach: f64, linear: bool) -> GasState {
        let mut q = [self.rho, self.v, self.p];
        if linear {
            let across = [other.rho - q[0], other.v - q[1], other.p - q[2]];
            for k in 0..3 {
                q[k] += limited(across[k], self.slopes[k] * dx) * reach;
            }
        }
        GasState::new(q[0], q[1], q[2], self.gamma)
    }
}

/// Iwasaki & Inutsuka's monotonicity constraint on the change `delta` a slope predicts across
/// a pair whose values differ by `jump`: `minmod(2 jump, delta, 2 (2 delta - jump))`.
fn limited(jump: f64, delta: f64) -> f64 {
    let candidates = [2.0 * jump, delta, 2.0 * (2.0 * delta - jump)];
    let all_positive = candidates.iter().all(|&c| c > 0.0);
    let all_negative = candidates.iter().all(|&c| c < 0.0);
    let smallest = candidates
        .iter()
        .map(|c| c.abs())
        .fold(f64::INFINITY, f64::min);
    if all_positive {
        smallest
    } else if all_negative {
        -smallest
    } else {
        0.0
    }
}

/// `p*` and `v*` of the pair `(i, j)`, `i` the left particle.
fn interface(i: &Side, j: &Side, dx: f64, setup: PairSetup) -> Result<(f64, f64), RiemannError> {
    let reach = |s: &Side| 0.5 * (dx - s.c * setup.dt).max(0.0) / dx;
    let left = i.state(j, dx, reach(i), setup.linear);
    let right = j.state(i, -dx, reach(j), setup.linear);
    match setup.solver {
        RiemannSolver::Exact => exact::solve(left, right).map(|s| (s.p_star(), s.u_star())),
        RiemannSolver::Hllc => hllc::solve(left, right).map(|s| (s.p_star, s.u_star)),
    }
}

/// `G_ij` of the module docs, seen from the left particle `i` (`dx = x_j - x_i > 0`).
fn pair_gradient(i: &Side, j: &Side, dx: f64, volume: GsphVolume) -> f64 {
    let (vi, vj) = (1.0 / i.rho, 1.0 / j.rho);
    let (v2i, v2j) = match volume {
        GsphVolume::Point => (vi * vi, vj * vj),
        GsphVolume::Linear => {
            let c = (vi - vj) / -dx;
            let d = 0.5 * (vi + vj);
            let v2 = |h: f64| d * d + c * c * h * h / 12.0;
            (v2(i.h), v2(j.h))
        }
    };
    let dw = |h: f64| kernel::w_and_dw_dx_select(-dx, h).1;
    v2i * dw(i.h) + v2j * dw(j.h)
}

/// Every pair's Riemann problem, once per pair: `v*` into `work.star_v`, the momentum flux
/// `p* G_ij` into `work.star_p`, and a nonzero `work.failed` where the solver failed.
fn pair_fluxes(state: &Particles, band: &Neighbours, setup: PairSetup, work: &mut Workspace) {
    let slots = band.slots();
    work.star_v.resize(slots, 0.0);
    work.star_p.resize(slots, 0.0);
    work.failed.clear();
    work.failed.resize(slots, 0);
    let (near, gamma) = (&work.near[..], &work.aux[..]);
    let (slope_rho, slope_v, slope_p) = (&work.slope_rho[..], &work.slope_v[..], &work.slope_p[..]);
    let side = |k: usize| Side {
        rho: state.rho[k],
        v: state.v[k],
        p: state.p[k],
        c: state.c[k],
        gamma: gamma[k],
        h: state.h[k],
        slopes: [slope_rho[k], slope_v[k], slope_p[k]],
    };
    parallel::for_each_piece_if(
        parallel::worth_splitting(band.particles()),
        0..slots,
        (
            work.star_v.as_mut_slice(),
            (work.star_p.as_mut_slice(), work.failed.as_mut_slice()),
        ),
        &|r, (sv, (sp, failed)): (&mut [f64], (&mut [f64], &mut [u8]))| {
            let slot0 = r.start;
            for (d, r0, at, len) in diagonal_pieces(band, r) {
                for l in 0..len {
                    let (i, j) = (r0 + l, r0 + d + l);
                    if near[slot0 + at + l] == 0 {
                        continue;
                    }
                    let (a, b) = (side(i), side(j));
                    let dx = state.x[j] - state.x[i];
                    match interface(&a, &b, dx, setup) {
                        Ok((p_star, v_star)) => {
                            sv[at + l] = v_star;
                            sp[at + l] = p_star * pair_gradient(&a, &b, dx, setup.volume);
                        }
                        Err(_) => failed[at + l] = 1,
                    }
                }
            }
        },
    );
}

simd_fn! {
/// Eqs (59)-(60), then the viscosity's terms if any.
fn exchange(
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    work: &Workspace,
    rates: &mut Rates,
) {
    let (m, v) = (&state.m[..], &state.v[..]);
    let (star_v, pair_flux, near) = (&work.star_v[..], &work.star_p[..], &work.near[..]);
    let visc = viscosity.map(|a| a.pair_terms(state, &work.visc_pi, &work.dw, &work.near));
    let outputs = (rates.dv.as_mut_slice(), rates.de.as_mut_slice());
    for_each_block(
        state.len(),
        outputs,
        &|start, end, (dv, de): (&mut [f64], &mut [f64])| {
            let (mut sum_dv, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK]);
            for run in runs(band, start, end) {
                let (nk, vi, mj) = (run.pair(near), run.mine(v), run.theirs(m));
                let (vs, fluxk, sign) = (run.pair(star_v), run.pair(pair_flux), run.sign());
                let (a_v, a_e) = (run.acc(&mut sum_dv), run.acc(&mut sum_de));
                for l in 0..run.len {
                    // p* G_ij seen from the summing particle (odd in the pair, like dW)
                    let flux = sign * fluxk[l];
                    let near = nk[l] != 0;
                    a_v[l] -= in_support(near, mj[l] * flux);
                    a_e[l] += in_support(near, mj[l] * flux * (vi[l] - vs[l]));
                }
            }
            if let Some(visc) = &visc {
                visc.add(band, start, end, &mut sum_dv, &mut sum_de);
            }
            let len = end - start;
            dv.copy_from_slice(&sum_dv[..len]);
            de.copy_from_slice(&sum_de[..len]);
        },
    );
}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_monotonicity_constraint_keeps_the_change_within_the_jump() {
        // a linear profile (the slope predicts the jump) is kept, and so is a steeper
        // slope up to the bounds: delta = 0.8 against 2 and 2 (1.6 - 1) = 1.2
        assert_eq!(limited(1.0, 1.0), 1.0);
        assert_eq!(limited(1.0, 0.8), 0.8);
        // one that predicts more than twice the jump is cut to twice the jump
        assert_eq!(limited(1.0, 3.0), 2.0);
        // 2 (2 delta - jump) is the smallest: delta = 0.6 gives 0.4 (by hand), and a slope
        // of half the jump or less implies an extremum beyond the pair: first order
        assert!((limited(1.0, 0.6) - 0.4).abs() < 1e-15);
        assert_eq!(limited(1.0, 0.5), 0.0);
        // disagreeing signs: first order
        assert_eq!(limited(1.0, -0.5), 0.0);
        assert_eq!(limited(-1.0, 0.5), 0.0);
        assert_eq!(limited(0.0, 0.5), 0.0);
        // mirror image
        assert_eq!(limited(-1.0, -3.0), -2.0);
    }

    #[test]
    fn linear_volume_is_exact_for_a_linear_specific_volume_and_reduces_to_the_point_form() {
        let side = |rho: f64, h: f64| Side {
            rho,
            v: 0.0,
            p: 1.0,
            c: 1.0,
            gamma: 1.4,
            h,
            slopes: [0.0; 3],
        };
        let (a, b) = (side(1.0, 0.1), side(1.0, 0.1));
        let point = pair_gradient(&a, &b, 0.05, GsphVolume::Point);
        let linear = pair_gradient(&a, &b, 0.05, GsphVolume::Linear);
        assert_eq!(point, linear, "equal densities: C_ij = 0 and D_ij = V");
        // by hand: V_i = 1, V_j = 0.5, dx = 0.05: C = 10, D = 0.75,
        // V2 = 0.5625 + 100 h^2 / 12 with h = 0.1: 0.5625 + 1/12
        let (a, b) = (side(1.0, 0.1), side(2.0, 0.1));
        let dw = kernel::dw_dx(-0.05, 0.1);
        let expected = 2.0 * (0.5625 + 1.0 / 12.0) * dw;
        let got = pair_gradient(&a, &b, 0.05, GsphVolume::Linear);
        assert!(
            (got - expected).abs() <= 1e-14 * expected.abs(),
            "{got} vs {expected}"
        );
    }
}
