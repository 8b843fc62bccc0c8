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
//!
//! The pairs' kernel and interface states are computed a [`Tile`] of particles at a time and
//! summed by its blocks while they are in cache ([`super::tile`]); each particle's sums keep
//! the band's order, so the bits are those of band-wide passes at any thread count.

use super::cost::PairCost;
use super::evaluate::smoothing_length_block;
use super::pairs::PairKernel;
use super::pairs::{Run, Side};
use super::tile::{Tile, for_each_tile};
use super::viscosity::{ArtificialViscosity, PairTerms};
use super::{
    BLOCK, DensityForm, GspmForm, Method, Outputs4, Rates, Reconstruction, Workspace,
    check_denominators, cspm, for_each_block, per_particle, simd_fn,
};
use crate::failure::MIN_CSPM_DENOMINATOR;
use crate::failure::SimulationFailure;
use crate::lanes::{in_support, select};
use crate::neighbors::Neighbours;
use crate::particles::Particles;
use crate::riemann::acoustic::{InterfaceState, Side as Wave, interface, interface_select};
use std::cell::RefCell;

/// Counted work per pair (the paper's form): kernel dW only 15 + 3 (no division, as in
/// `sph.rs`); interface state and volume share 28 (2 div); gradient sums 2 x 18 (the p* v*
/// work is summed only in the interface-energy form).
pub(super) const PAIR_COST: PairCost = PairCost {
    flops: 82.0,
    divisions: 2.0,
};

/// One side of a pair as the interface solver sees it.
#[derive(Clone, Copy)]
struct Point {
    x: f64,
    v: f64,
    p: f64,
    z: f64,
    slope_v: f64,
    slope_p: f64,
}

/// The acoustic interface state of the pair (`i`, `j`), `i` the left particle.
///
/// With [`Reconstruction::Linear`] each side's velocity and pressure are first extrapolated
/// from the particle to the interface (at `x_i + share_i (x_j - x_i)`) with its slope, and
/// clamped between the two particles' values.
#[inline(always)]
fn pair_interface(i: Point, j: Point, share_i: f64, linear: bool) -> InterfaceState {
    let dx = j.x - i.x;
    let (mut vi, mut vj, mut pi, mut pj) = (i.v, j.v, i.p, j.p);
    if linear {
        let (to_i, to_j) = (dx * share_i, -dx * (1.0 - share_i));
        let clamp = |value: f64, a: f64, b: f64| value.clamp(a.min(b), a.max(b));
        vi = clamp(i.v + i.slope_v * to_i, i.v, j.v);
        vj = clamp(j.v + j.slope_v * to_j, i.v, j.v);
        pi = clamp(i.p + i.slope_p * to_i, i.p, j.p);
        pj = clamp(j.p + j.slope_p * to_j, i.p, j.p);
    }
    let side = |z: f64, velocity: f64, pressure: f64| Wave {
        impedance: z,
        velocity,
        pressure,
    };
    let direction = if dx >= 0.0 { 1.0 } else { -1.0 };
    interface(side(i.z, vi, pi), side(j.z, vj, pj), direction)
}

simd_fn! {
/// CSPM gradients (eq. 9) of `v` and `p` at every particle, into `work.slope_v/slope_p`.
///
/// A particle whose gradient denominator has (nearly) vanished — an isolated particle at a
/// free end — gets a zero slope: its states stay piecewise constant (first order).
fn particle_slopes(state: &Particles, band: &Neighbours, work: &mut Workspace) {
    let (volume, dw, near) = (&work.volume[..], &work.dw[..], &work.near[..]);
    for_each_block(
        state.len(),
        (work.slope_v.as_mut_slice(), work.slope_p.as_mut_slice()),
        &|start, end, (sv, sp): (&mut [f64], &mut [f64])| {
            let [d, grad_v, grad_p] = cspm::gradient_sums(state, band, volume, dw, near, start, end);
            for l in 0..end - start {
                let ok = d[l].abs() >= MIN_CSPM_DENOMINATOR;
                (sv[l], sp[l]) = (select(ok, grad_v[l] / d[l], 0.0), select(ok, grad_p[l] / d[l], 0.0));
            }
        },
    );
}
}

/// What the interface states of the pairs read: per-particle values.
struct StateInputs<'a> {
    x: &'a [f64],
    v: &'a [f64],
    p: &'a [f64],
    rho: &'a [f64],
    /// The impedance `rho c`.
    z: &'a [f64],
    volume: &'a [f64],
    slope_v: &'a [f64],
    slope_p: &'a [f64],
    linear: bool,
    conservative: bool,
}

impl StateInputs<'_> {
    /// The interface states of the pairs `(r0 + l, r0 + l + d)`, `l < sv.len()`, whose
    /// `dW/dx_i` are `dwk`: `v*` into `sv` and either `p*` into `sp` with the share
    /// `V_i / (V_i + V_j)` into `sh` (paper forms) or, for the conservative form, the pair's
    /// momentum flux `2 p*_ij / (rho_i rho_j) dW_ij/dx_i` into `sp`.
    #[inline(always)]
    fn lanes(
        &self,
        d: usize,
        r0: usize,
        dwk: &[f64],
        sv: &mut [f64],
        sp: &mut [f64],
        sh: &mut [f64],
    ) {
        let len = sv.len();
        let (i, j) = (r0..r0 + len, r0 + d..r0 + d + len);
        let (x, v, p, z) = (self.x, self.v, self.p, self.z);
        let (xi, xj, vi, vj) = (&x[i.clone()], &x[j.clone()], &v[i.clone()], &v[j.clone()]);
        let (pi, pj, zi, zj) = (&p[i.clone()], &p[j.clone()], &z[i.clone()], &z[j.clone()]);
        let (voli, volj) = (&self.volume[i.clone()], &self.volume[j.clone()]);
        let (svi, svj) = (&self.slope_v[i.clone()], &self.slope_v[j.clone()]);
        let (spi, spj) = (&self.slope_p[i.clone()], &self.slope_p[j.clone()]);
        let (rhoi, rhoj) = (&self.rho[i], &self.rho[j]);
        let (dwk, sp, sh) = (&dwk[..len], &mut sp[..len], &mut sh[..len]);
        // the variants as separate loops: the constant reconstruction's is branch-free
        // (SIMD lanes); the clamps of the linear one are not
        if self.linear {
            for l in 0..len {
                let point = |x, v, p, z, slope_v, slope_p| Point {
                    x,
                    v,
                    p,
                    z,
                    slope_v,
                    slope_p,
                };
                let share_i = voli[l] / (voli[l] + volj[l]);
                let star = pair_interface(
                    point(xi[l], vi[l], pi[l], zi[l], svi[l], spi[l]),
                    point(xj[l], vj[l], pj[l], zj[l], svj[l], spj[l]),
                    share_i,
                    true,
                );
                sv[l] = star.velocity;
                sp[l] = star.pressure;
                sh[l] = share_i;
            }
        } else {
            let wave = |z: f64, velocity: f64, pressure: f64| Wave {
                impedance: z,
                velocity,
                pressure,
            };
            for l in 0..len {
                let direction = if xj[l] - xi[l] >= 0.0 { 1.0 } else { -1.0 };
                let star = interface_select(
                    wave(zi[l], vi[l], pi[l]),
                    wave(zj[l], vj[l], pj[l]),
                    direction,
                );
                sv[l] = star.velocity;
                sp[l] = star.pressure;
            }
            if !self.conservative {
                for l in 0..len {
                    sh[l] = voli[l] / (voli[l] + volj[l]);
                }
            }
        }
        // the form's branch outside the lane loops (a flag inside one compiles to
        // masked loads and stores)
        if self.conservative {
            for l in 0..len {
                sp[l] = 2.0 * sp[l] / (rhoi[l] * rhoj[l]) * dwk[l];
            }
        }
    }
}

/// The per-pair values of one [`Tile`]: `dW/dx_i`, the support rule and the interface state
/// (`v*`, `p*` or the conservative flux, the volume share) of each of its pairs.
#[derive(Default)]
struct TilePairs {
    dw: Vec<f64>,
    near: Vec<u8>,
    star_v: Vec<f64>,
    star_p: Vec<f64>,
    share: Vec<f64>,
}

thread_local! {
    /// Each thread's [`TilePairs`], kept from tile to tile and from one evaluation to the
    /// next (so not allocated again): every slot a sum reads is written by the tile's
    /// [`TilePairs::fill`] first.
    static TILE_PAIRS: RefCell<TilePairs> = RefCell::default();
}

impl TilePairs {
    /// The kernel and interface state of every pair of `tile`, diagonal by diagonal (each
    /// pair by the arithmetic of the band-wide [`super::pairs::kernel_pass`], so the same bits).
    #[inline(always)]
    fn fill(&mut self, tile: &Tile, kernel: PairKernel, h: &[f64], states: &StateInputs) {
        let slots = tile.slots();
        if self.dw.len() < slots {
            for values in [
                &mut self.dw,
                &mut self.star_v,
                &mut self.star_p,
                &mut self.share,
            ] {
                values.resize(slots, 0.0);
            }
            self.near.resize(slots, 0);
        }
        for (d, r0, at, len) in tile.pieces() {
            let (dw, near) = (&mut self.dw[at..at + len], &mut self.near[at..at + len]);
            kernel.lanes(states.x, h, (d, r0), None, dw, near);
            states.lanes(
                d,
                r0,
                dw,
                &mut self.star_v[at..at + len],
                &mut self.star_p[at..at + len],
                &mut self.share[at..at + len],
            );
        }
    }
}

/// Whether GSPM's rates with `options` read the band-wide per-pair kernel values of
/// [`Workspace::prepare`] (its own pairs' values it computes tile by tile): for a summed
/// density, the viscosity or the linear reconstruction's slopes. Eq. (28) it forms in its
/// tiles ([`rates`]).
pub(super) fn reads_band_kernel(options: &Method) -> bool {
    options.density != DensityForm::Continuity
        || options.viscosity.is_some()
        || options.reconstruction == Reconstruction::Linear
}

simd_fn! {
/// GSPM rates in the chosen form, then the viscosity's terms if any: one [`Tile`] at a time,
/// its pairs' kernel and interface states, then its blocks' sums.
pub(super) fn rates(
    options: &Method,
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    dt: f64,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let form = options.gspm_form;
    let linear = options.reconstruction == Reconstruction::Linear;
    {
        let (rho, c) = (&state.rho[..], &state.c[..]);
        let impedance = &mut work.aux;
        per_particle!(state.len(), (impedance), |i| { rho[i] * c[i] });
    }
    if linear {
        particle_slopes(state, band, work);
    }
    let (x, v, p, m, rho) = (&state.x[..], &state.v[..], &state.p[..], &state.m[..], &state.rho[..]);
    let (z, volume, slope_v, slope_p) = (&work.aux[..], &work.volume[..], &work.slope_v[..], &work.slope_p[..]);
    let conservative = form == GspmForm::Conservative;
    let states = StateInputs { x, v, p, rho, z, volume, slope_v, slope_p, linear, conservative };
    let kernel = PairKernel::of(&state.h);
    let visc = viscosity.map(|a| a.pair_terms(state, &work.visc_pi, &work.dw, &work.near));
    let continuity = options.density == DensityForm::Continuity;
    // eq. (18)'s interface motion
    let shift_dt = if options.interface_motion { dt } else { 0.0 };
    // eq. (28), summed from the tile's kernel values beside the scheme's sums
    let evolve_h = options.evolve_smoothing_length;
    let outputs = (
        (
            (rates.drho.as_mut_slice(), rates.dv.as_mut_slice()),
            (rates.de.as_mut_slice(), work.denominator.as_mut_slice()),
        ),
        rates.dh.as_mut_slice(),
    );
    for_each_tile(band, outputs, &|tile, out: (Outputs4, &mut [f64])| TILE_PAIRS.with_borrow_mut(|pairs| {
        pairs.fill(tile, kernel, &state.h, &states);
        let (dw, near, star_v, star_p) = (&pairs.dw[..], &pairs.near[..], &pairs.star_v[..], &pairs.star_p[..]);
        let paper = PaperTerms { x, v, p, rho, volume, dw, near, star_v, star_p, share: &pairs.share, dt: shift_dt };
        let exchange = ExchangeTerms { m, v, rho, volume, dw, near, star_v, pair_flux: star_p };
        let (out, dh) = out;
        if evolve_h {
            tile.blocks(dh, |start, end, dh: &mut [f64]| {
                smoothing_length_block(tile.runs(band, start, end), state, (dw, near), start..end, dh);
            });
        }
        tile.blocks(out, |start, end, block: Outputs4| {
            let (runs, visc) = (tile.runs(band, start, end), visc.as_ref());
            match form {
                GspmForm::Paper => paper.block::<false>(runs, visc, band, start, end, block),
                GspmForm::InterfaceEnergy => paper.block::<true>(runs, visc, band, start, end, block),
                GspmForm::Conservative if continuity => exchange.block::<true>(runs, visc, band, start, end, block),
                GspmForm::Conservative => exchange.block::<false>(runs, visc, band, start, end, block),
            }
        });
    }));
    match form {
        GspmForm::Paper | GspmForm::InterfaceEnergy => check_denominators(state, &work.denominator),
        GspmForm::Conservative => Ok(()),
    }
}
}

/// What the sums of eqs (18)-(23) read.
struct PaperTerms<'a> {
    x: &'a [f64],
    v: &'a [f64],
    p: &'a [f64],
    rho: &'a [f64],
    volume: &'a [f64],
    dw: &'a [f64],
    near: &'a [u8],
    star_v: &'a [f64],
    star_p: &'a [f64],
    share: &'a [f64],
    /// The step of eq. (18)'s interface motion (0 for a fixed interface).
    dt: f64,
}

impl PaperTerms<'_> {
    /// Add one run's terms to the block's `[D, grad v, grad p, p* v* work]` sums; the last
    /// only `WORK` (the interface-energy form reads it). `FIRST`: the run's summing particles
    /// are their pairs' left ones (the run's [`Side`]), so eq. (18) is formed for that side
    /// only.
    #[inline(always)]
    fn add<const WORK: bool, const FIRST: bool>(
        &self,
        run: &Run,
        [d, grad_v, grad_p, work_p]: [&mut [f64; BLOCK]; 4],
    ) {
        debug_assert_eq!(FIRST, run.side == Side::First);
        let (xi, xj, nk) = (run.mine(self.x), run.theirs(self.x), run.pair(self.near));
        let (vi, pi) = (run.mine(self.v), run.mine(self.p));
        let (voli, volj) = (run.mine(self.volume), run.theirs(self.volume));
        let (vs, ps) = (run.pair(self.star_v), run.pair(self.star_p));
        let (sh, dwk) = (run.pair(self.share), run.pair(self.dw));
        let sign = run.sign();
        let (d, gv, gp, wp) = (
            run.acc(d),
            run.acc(grad_v),
            run.acc(grad_p),
            run.acc(work_p),
        );
        for l in 0..run.len {
            let dw = sign * dwk[l];
            let vol_star = 0.5 * (voli[l] + volj[l]);
            let shift = vs[l] * self.dt;
            // eq. (18) seen from i; the pair's dx and share belong to its left particle
            let offset = if FIRST {
                (xj[l] - xi[l]) * sh[l] + shift
            } else {
                -(xi[l] - xj[l]) * (1.0 - sh[l]) + shift
            };
            let near = nk[l] != 0;
            d[l] -= in_support(near, vol_star * offset * dw);
            gv[l] -= in_support(near, vol_star * (vs[l] - vi[l]) * dw);
            gp[l] -= in_support(near, vol_star * (ps[l] - pi[l]) * dw);
            if WORK {
                wp[l] -= in_support(near, vol_star * ps[l] * (vs[l] - vi[l]) * dw);
            }
        }
    }

    /// Eqs (18)-(23) for the block `start .. end` from its `runs` (the viscosity's terms
    /// added, if any): `drho`, `dv`, `de` and the denominators `D` into `out`.
    #[inline(always)]
    fn block<const WORK: bool>(
        &self,
        runs: impl Iterator<Item = Run>,
        visc: Option<&PairTerms>,
        band: &Neighbours,
        start: usize,
        end: usize,
        ((drho, dv), (de, den)): Outputs4,
    ) {
        // W_ij,x = -dw for the pair's first particle and +dw for its second: with `dw`
        // seen from i (dW/dx_i) every term below is `-= ... dw`.
        let mut sums = [[0.0; BLOCK]; 4];
        let [d, grad_v, grad_p, work_p] = &mut sums;
        for run in runs {
            // the side's choice outside the lane loop (a flag inside one compiles to masked
            // loads and stores)
            let sums = [&mut *d, &mut *grad_v, &mut *grad_p, &mut *work_p];
            match run.side {
                Side::First => self.add::<WORK, true>(&run, sums),
                Side::Second => self.add::<WORK, false>(&run, sums),
            }
        }
        let (mut sum_dv, mut sum_de) = ([0.0; BLOCK], [0.0; BLOCK]);
        let rho = self.rho;
        for (l, i) in (start..end).enumerate() {
            let dvdx = grad_v[l] / d[l];
            let dpdx = grad_p[l] / d[l];
            drho[l] = -rho[i] * dvdx;
            sum_dv[l] = -dpdx / rho[i];
            sum_de[l] = if WORK {
                -work_p[l] / d[l] / rho[i]
            } else {
                -self.p[i] / rho[i] * dvdx
            };
            den[l] = d[l];
        }
        if let Some(visc) = visc {
            visc.add(band, start, end, &mut sum_dv, &mut sum_de);
        }
        dv.copy_from_slice(&sum_dv[..end - start]);
        de.copy_from_slice(&sum_de[..end - start]);
    }
}

/// What the sums of the conservative exchange read.
struct ExchangeTerms<'a> {
    m: &'a [f64],
    v: &'a [f64],
    rho: &'a [f64],
    volume: &'a [f64],
    dw: &'a [f64],
    near: &'a [u8],
    star_v: &'a [f64],
    /// `2 p*_ij / (rho_i rho_j) dW_ij/dx_i` of every pair.
    pair_flux: &'a [f64],
}

impl ExchangeTerms<'_> {
    /// Add one run's terms to the block's `[drho, dv, de]` sums; `drho` only `CONTINUITY`.
    #[inline(always)]
    fn add<const CONTINUITY: bool>(
        &self,
        run: &Run,
        [sum_drho, sum_dv, sum_de]: [&mut [f64; BLOCK]; 3],
    ) {
        let nk = run.pair(self.near);
        let (vi, rhoi) = (run.mine(self.v), run.mine(self.rho));
        let (mj, volj) = (run.theirs(self.m), run.theirs(self.volume));
        let (vs, fluxk, dwk) = (
            run.pair(self.star_v),
            run.pair(self.pair_flux),
            run.pair(self.dw),
        );
        let sign = run.sign();
        let (a_rho, a_v, a_e) = (run.acc(sum_drho), run.acc(sum_dv), run.acc(sum_de));
        for l in 0..run.len {
            let dw = sign * dwk[l];
            // the flux 2 p* / (rho_i rho_j) dW/dx, seen from i (odd in the pair, like dW)
            let flux = sign * fluxk[l];
            let near = nk[l] != 0;
            a_v[l] -= in_support(near, mj[l] * flux);
            a_e[l] += in_support(near, mj[l] * flux * (vi[l] - vs[l]));
            if CONTINUITY {
                a_rho[l] += in_support(near, 2.0 * rhoi[l] * volj[l] * (vi[l] - vs[l]) * dw);
            }
        }
    }

    /// The exchange of [`GspmForm::Conservative`] for the block `start .. end` from its
    /// `runs` (the viscosity's terms added, if any): `dv`, `de` and, with `CONTINUITY`,
    /// `drho` into `out`.
    #[inline(always)]
    fn block<const CONTINUITY: bool>(
        &self,
        runs: impl Iterator<Item = Run>,
        visc: Option<&PairTerms>,
        band: &Neighbours,
        start: usize,
        end: usize,
        ((drho, dv), (de, _)): Outputs4,
    ) {
        let mut sums = [[0.0; BLOCK]; 3];
        let [sum_drho, sum_dv, sum_de] = &mut sums;
        for run in runs {
            self.add::<CONTINUITY>(&run, [&mut *sum_drho, &mut *sum_dv, &mut *sum_de]);
        }
        if let Some(visc) = visc {
            visc.add(band, start, end, sum_dv, sum_de);
        }
        let len = end - start;
        if CONTINUITY {
            drho.copy_from_slice(&sum_drho[..len]);
        }
        dv.copy_from_slice(&sum_dv[..len]);
        de.copy_from_slice(&sum_de[..len]);
    }
}
