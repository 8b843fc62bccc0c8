//! SPH's summation density and rates with each pair's arithmetic done once (issue 32): the
//! pair `(r, r + d)` is evaluated once and its two terms are added to both particles, in
//! exactly the order of the gathers of [`super::sph`], so the results are the same bits.
//!
//! **Why the order is the gathers' order.** A gather adds particle `k`'s terms in ascending
//! neighbour rank: its left neighbours `k - width .. k - 1`, then its right ones
//! `k + 1 .. k + width`. The sweep here walks chunks of [`CHUNK`] ranks left to right; in a
//! chunk `s .. e` it
//! 1. evaluates every pair `(r, r + d)`, `r` in the chunk, diagonal by diagonal from the
//!    farthest `d` to the nearest, adding the pair's term to `r + d` at once (for a fixed
//!    `r + d`, descending `d` is ascending `r`, and the chunks before added the smaller `r`)
//!    and keeping the term of `r` in a chunk buffer;
//! 2. then, every left neighbour of the chunk's ranks having been added, adds the kept terms
//!    to `r` from the nearest `d` to the farthest.
//!
//! Each term is formed with the gathers' expressions (the same operands in the same order),
//! so every sum is the gathers' sum bit for bit. A piece of ranks given to a thread starts
//! its sweep `width` ranks early (step 1 only), so the left terms of its first ranks are
//! added as they are in one piece: the same result at any thread count.
//!
//! Only the paper's SPH path is here: one smoothing length for all, summation density,
//! Monaghan's viscosity or none, without a switch, conductivity or continuity sum
//! ([`applies`]); every other method keeps the gathers.

use super::pairs::{in_support, simd_fn};
use super::viscosity::{ArtificialViscosity, Pair, monaghan_pi};
use super::{DensityForm, Method, Rates, Scheme, sph};
use crate::kernel;
use crate::neighbors::{Neighbours, uniform_length, within_reach};
use crate::parallel;
use crate::particles::Particles;
use std::cell::RefCell;

/// Ranks per chunk of the sweep (its buffers, `2 CHUNK width` values, stay in L1/L2).
const CHUNK: usize = 128;

/// The common length `h0` if `options` take the pair-once path for `state`.
pub(super) fn applies(options: &Method, state: &Particles) -> Option<f64> {
    let plain = options.scheme == Scheme::Sph
        && options.density == DensityForm::Summation
        && options.active_adaptive_h().is_none()
        && options.active_switch().is_none()
        && options.active_conductivity().is_none()
        && !options.evolve_smoothing_length;
    if plain {
        uniform_length(&state.h)
    } else {
        None
    }
}

thread_local! {
    /// Per thread: the accumulators of a piece and the chunk buffers.
    static SCRATCH: RefCell<[Vec<f64>; 4]> = const { RefCell::new([Vec::new(), Vec::new(), Vec::new(), Vec::new()]) };
}

/// The ranks a sweep for the piece `piece` visits: from `width` before it (the chunks whose
/// pairs reach into it) to its end, in chunks that do not straddle its start.
#[inline(always)]
fn chunks(piece: std::ops::Range<usize>, width: usize) -> impl Iterator<Item = (usize, usize)> {
    let mut s = piece.start.saturating_sub(width);
    std::iter::from_fn(move || {
        (s < piece.end).then(|| {
            let limit = if s < piece.start {
                piece.start
            } else {
                piece.end
            };
            let e = (s + CHUNK).min(limit);
            let chunk = (s, e);
            s = e;
            chunk
        })
    })
}

/// The diagonals `d` of chunk `s..e` whose right particles exist (`s + d < n`), farthest first,
/// each with the end `hi` of its left ranks: the order in which the sweep adds the pairs'
/// terms to the right particles.
fn right_diagonals(
    s: usize,
    e: usize,
    right: usize,
    n: usize,
) -> impl Iterator<Item = (usize, usize)> {
    (1..=right)
        .rev()
        .map(move |d| (d, e.min(n.saturating_sub(d))))
        .filter(move |&(_, hi)| hi > s)
}

simd_fn! {
/// [`super::sph::summation_density`] for one smoothing length `h0`, pair once.
pub(super) fn summation_density(state: &mut Particles, band: &Neighbours, h0: f64) {
    let (x, m) = (&state.x[..], &state.m[..]);
    let n = x.len();
    let (inv_h, reach) = (1.0 / h0, h0 + h0);
    let width = band.width();
    parallel::for_each_piece(0..n, state.rho.as_mut_slice(), &|piece, rho: &mut [f64]| {
        SCRATCH.with_borrow_mut(|[acc, right_terms, _, _]| {
            let base = piece.start.saturating_sub(width);
            let top = (piece.end + width).min(n);
            acc.clear();
            acc.resize(top - base, 0.0);
            // the self term: every h_k is h0, so W(0, h_k) is one value
            let w0 = kernel::w(0.0, h0);
            for k in piece.start..top {
                acc[k - base] = m[k] * w0;
            }
            right_terms.resize(CHUNK * width.max(1), 0.0);
            for (s, e) in chunks(piece.clone(), width) {
                let (right, _) = band.widths(s, e);
                // 1. the pairs' terms of the right particle, farthest first; keep the left's
                for (d, hi) in right_diagonals(s, e, right, n) {
                    let len = hi - s;
                    let (xi, xj) = (&x[s..hi], &x[s + d..hi + d]);
                    let (mi, mj) = (&m[s..hi], &m[s + d..hi + d]);
                    let to = &mut acc[s + d - base..hi + d - base];
                    let kept = &mut right_terms[(d - 1) * CHUNK..(d - 1) * CHUNK + len];
                    for l in 0..len {
                        let w = kernel::w_and_dw_dx_select_inv(xi[l] - xj[l], inv_h).0;
                        let near = within_reach(xi[l], xj[l], reach);
                        to[l] += in_support(near, mi[l] * w);
                        kept[l] = in_support(near, mj[l] * w);
                    }
                }
                if s < piece.start {
                    continue;
                }
                // 2. the left particles' terms, nearest first
                let own = &mut acc[s - base..e - base];
                for d in 1..=right {
                    let len = e.min(n.saturating_sub(d)).saturating_sub(s);
                    let kept = &right_terms[(d - 1) * CHUNK..(d - 1) * CHUNK + len];
                    for l in 0..len {
                        own[l] += kept[l];
                    }
                }
                rho[s - piece.start..e - piece.start].copy_from_slice(own);
            }
        });
    });
}
}

/// What the pair-once rates read.
struct Inputs<'a> {
    x: &'a [f64],
    v: &'a [f64],
    m: &'a [f64],
    rho: &'a [f64],
    /// the viscosity's sound speeds
    c: &'a [f64],
    /// `p_j / rho_j^2` of every particle
    stress_term: &'a [f64],
    inv_h: f64,
    reach: f64,
    h0: f64,
    /// `[alpha, beta, eta_factor^2]`
    visc: [f64; 3],
}

impl Inputs<'_> {
    /// Step 1 of the rates for the pairs `(r, r + d)`, `r` in `s .. hi`: the right particles'
    /// terms into `to_v`, `to_e`, the left particles' into `kept_v`, `kept_e`. With `VISCOUS`
    /// `Pi_ij` joins the stress term (computed only with `PI`, where some pair approaches).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn pairs<const VISCOUS: bool, const PI: bool>(
        &self,
        s: usize,
        hi: usize,
        d: usize,
        to_v: &mut [f64],
        to_e: &mut [f64],
        kept_v: &mut [f64],
        kept_e: &mut [f64],
    ) {
        let (i, j) = (s..hi, s + d..hi + d);
        let (xi, xj) = (&self.x[i.clone()], &self.x[j.clone()]);
        let (vi, vj) = (&self.v[i.clone()], &self.v[j.clone()]);
        let (mi, mj) = (&self.m[i.clone()], &self.m[j.clone()]);
        let (si, sj) = (&self.stress_term[i.clone()], &self.stress_term[j.clone()]);
        let (ci, cj) = (&self.c[i.clone()], &self.c[j.clone()]);
        let (rhoi, rhoj) = (&self.rho[i], &self.rho[j]);
        let (inv_h, reach, hij) = (self.inv_h, self.reach, self.h0);
        for l in 0..hi - s {
            let dx = xi[l] - xj[l];
            let dwk = kernel::w_and_dw_dx_select_inv(dx, inv_h).1;
            let near = within_reach(xi[l], xj[l], reach);
            let dvel = vi[l] - vj[l];
            // Pi_ij and the left particle's terms as the gathers form them (`pi_pass`, and
            // `sph::ForceTerms::add` with sign 1)
            let pi = if PI {
                let pair = Pair {
                    dx,
                    dvel,
                    hij,
                    c: [ci[l], cj[l]],
                    rho: [rhoi[l], rhoj[l]],
                };
                monaghan_pi(&pair, self.visc)
            } else {
                0.0
            };
            let stress = sph::stress::<VISCOUS>(si[l] + sj[l], dvel, dx, pi);
            let dvw = dvel * dwk;
            let (momentum, energy) = sph::momentum_energy(mj[l], stress, dwk, dvw);
            kept_v[l] = in_support(near, momentum);
            kept_e[l] = in_support(near, energy);
            // the right particle's: its gather forms `v_j - v_i`, `x_j - x_i`, `s_j + s_i`
            // and `-dW`, which give the same stress, the same approach test and the same
            // `dvw` (up to the sign of a zero, which a sum from +0 does not see), and the
            // negated momentum term: `a - in(-t) = a + in(t)`
            let (momentum, energy) = sph::momentum_energy(mi[l], stress, dwk, dvw);
            to_v[l] += in_support(near, momentum);
            to_e[l] += in_support(near, energy);
        }
    }
}

/// Whether some pair `(r, r + d)` of the ranks of `x`, `v` approaches (`(v_r - v_{r+d})
/// (x_r - x_{r+d})` not `>= 0`, [`sph::stress`]'s test), over slices so that the lanes need
/// no bounds checks.
#[inline(always)]
fn any_approaches(x: &[f64], v: &[f64], d: usize) -> bool {
    let (xi, xj) = (&x[..x.len() - d], &x[d..]);
    let (vi, vj) = (&v[..v.len() - d], &v[d..]);
    let len = xi.len().min(vi.len());
    let (xi, xj, vi, vj) = (&xi[..len], &xj[..len], &vi[..len], &vj[..len]);
    (0..len).fold(false, |any, l| {
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let a = !((vi[l] - vj[l]) * (xi[l] - xj[l]) >= 0.0);
        any | a
    })
}

simd_fn! {
/// [`super::sph::rates`] for one smoothing length `h0` without the continuity sum, pair
/// once: momentum and energy rates with Monaghan's viscosity (if any).
pub(super) fn rates(
    viscosity: Option<&ArtificialViscosity>,
    state: &Particles,
    band: &Neighbours,
    h0: f64,
    c: &[f64],
    stress_term: &[f64],
    rates: &mut Rates,
) {
    let n = state.len();
    let width = band.width();
    let visc = viscosity.map_or([0.0; 3], |a| [a.alpha, a.beta, a.eta_factor * a.eta_factor]);
    let inputs = Inputs {
        x: &state.x,
        v: &state.v,
        m: &state.m,
        rho: &state.rho,
        c,
        stress_term,
        inv_h: 1.0 / h0,
        reach: h0 + h0,
        h0,
        visc,
    };
    let viscous = viscosity.is_some();
    let (x, v) = (&state.x[..], &state.v[..]);
    let outputs = (rates.dv.as_mut_slice(), rates.de.as_mut_slice());
    parallel::for_each_piece(0..n, outputs, &|piece, (dv, de): (&mut [f64], &mut [f64])| {
        SCRATCH.with_borrow_mut(|[acc_v, acc_e, kept_v, kept_e]| {
            let base = piece.start.saturating_sub(width);
            let top = (piece.end + width).min(n);
            for acc in [&mut *acc_v, &mut *acc_e] {
                acc.clear();
                acc.resize(top - base, 0.0);
            }
            for kept in [&mut *kept_v, &mut *kept_e] {
                kept.resize(CHUNK * width.max(1), 0.0);
            }
            for (s, e) in chunks(piece.clone(), width) {
                let (right, _) = band.widths(s, e);
                for (d, hi) in right_diagonals(s, e, right, n) {
                    let len = hi - s;
                    let (to_v, to_e) = (
                        &mut acc_v[s + d - base..hi + d - base],
                        &mut acc_e[s + d - base..hi + d - base],
                    );
                    let at = (d - 1) * CHUNK..(d - 1) * CHUNK + len;
                    let (kv, ke) = (&mut kept_v[at.clone()], &mut kept_e[at]);
                    // Pi only where some pair approaches (its division is most of its cost)
                    let approaching = viscous && any_approaches(&x[s..hi + d], &v[s..hi + d], d);
                    match (viscous, approaching) {
                        (true, true) => inputs.pairs::<true, true>(s, hi, d, to_v, to_e, kv, ke),
                        (true, false) => inputs.pairs::<true, false>(s, hi, d, to_v, to_e, kv, ke),
                        _ => inputs.pairs::<false, false>(s, hi, d, to_v, to_e, kv, ke),
                    }
                }
                if s < piece.start {
                    continue;
                }
                let (own_v, own_e) = (&mut acc_v[s - base..e - base], &mut acc_e[s - base..e - base]);
                for d in 1..=right {
                    let len = e.min(n.saturating_sub(d)).saturating_sub(s);
                    let at = (d - 1) * CHUNK..(d - 1) * CHUNK + len;
                    let (kv, ke) = (&kept_v[at.clone()], &kept_e[at]);
                    for l in 0..len {
                        own_v[l] -= kv[l];
                        own_e[l] += ke[l];
                    }
                }
                let out = s - piece.start..e - piece.start;
                dv[out.clone()].copy_from_slice(own_v);
                de[out].copy_from_slice(own_e);
            }
        });
    });
}
}

#[cfg(test)]
mod tests {
    use super::super::{RateInputs, Workspace, evaluate};
    use super::*;
    use crate::eos::IdealGas;
    use crate::material::{GasMaterial, Material};
    use crate::neighbors::{NeighborSearch, SearchMethod};
    use proptest::prelude::*;

    /// A sorted state with the given gaps and fields, one length `h` for all.
    fn state(gaps: &[f64], v: &[f64], e: &[f64], h: f64) -> Particles {
        let n = gaps.len();
        let mut s = Particles::zeros(n);
        let mut x = 0.0;
        for i in 0..n {
            x += gaps[i];
            s.x[i] = x;
            s.v[i] = v[i % v.len()];
            s.e[i] = e[i % e.len()];
            s.m[i] = gaps[i];
            s.h[i] = h;
        }
        s
    }

    /// `(rho, p, c, dv, de)` by the gathers (`sph.rs`, called directly) and by `evaluate`
    /// (the pair-once sweep where [`applies`]).
    fn both(s: &Particles, options: &Method) -> [[Vec<f64>; 5]; 2] {
        let material = GasMaterial(IdealGas::new(1.4).unwrap());
        let mut band = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&s.x, &s.h, &mut band);
        let visc = options.viscosity;
        // the gathers
        let (mut a, mut work, mut ra) = (s.clone(), Workspace::default(), Rates::default());
        ra.reset(a.len());
        work.particles(a.len());
        work.prepare(&a, &band, true);
        sph::summation_density(&mut a, &band, &work);
        material.update(0.0, &mut a);
        if let Some(visc) = &visc {
            let c = a.c.clone();
            visc.pair_pass(&a, &band, &c, false, &mut work.visc_pi);
        }
        sph::rates(options, visc.as_ref(), &a, &band, &mut work, &mut ra);
        // `evaluate`
        let (mut b, mut rb) = (s.clone(), Rates::default());
        let inputs = RateInputs {
            neighbours: &band,
            material: &material,
            t: 0.0,
            dt: 1e-3,
        };
        evaluate(options, &mut b, inputs, &mut Workspace::default(), &mut rb).unwrap();
        [
            [a.rho, a.p, a.c, ra.dv, ra.de],
            [b.rho, b.p, b.c, rb.dv, rb.de],
        ]
    }

    /// The paper's SPH, with or without its viscosity.
    fn paper(viscous: bool) -> Method {
        let mut options = Method::paper(Scheme::Sph);
        if !viscous {
            options.viscosity = None;
        }
        options
    }

    /// The gathers and `evaluate` give the same bits for `s` under `options`.
    fn assert_same_bits(s: &Particles, options: &Method) {
        let [gathers, once] = both(s, options);
        for (k, name) in ["rho", "p", "c", "dv", "de"].iter().enumerate() {
            for (i, (a, b)) in gathers[k].iter().zip(&once[k]).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "{name}[{i}]: {a:e} against {b:e}");
            }
        }
    }

    proptest! {
        /// On any sorted state with one length (uneven gaps, moving particles, so pairs both
        /// approach and recede), the pair-once sweep gives the gathers' bits.
        #[test]
        fn pair_once_is_the_gathers_bit_for_bit(
            gaps in prop::collection::vec(0.002f64..0.02, 300..700),
            v in prop::collection::vec(-1.0f64..1.0, 50),
            e in prop::collection::vec(0.5f64..3.0, 50),
            h in 0.01f64..0.08,
            viscous in any::<bool>(),
        ) {
            let s = state(&gaps, &v, &e, h);
            prop_assert_eq!(applies(&paper(viscous), &s), Some(h), "the pair-once path is taken");
            assert_same_bits(&s, &paper(viscous));
        }
    }

    /// The sweep is taken exactly when the paper's SPH has one smoothing length for all:
    /// one length one ulp off, or any option that adds a per-particle length or another
    /// sum (adaptive h, eq. 28, a switch, the conductivity, continuity density, another
    /// scheme), leaves the state to the gathers.
    #[test]
    fn other_lengths_and_options_fall_back_to_the_gathers() {
        let gaps = vec![0.01; 64];
        let mut s = state(&gaps, &[0.1, -0.2], &[2.5], 0.02);
        let paper = Method::paper(Scheme::Sph);
        assert_eq!(applies(&paper, &s), Some(0.02));
        s.h[17] = f64::from_bits(0.02f64.to_bits() + 1);
        assert_eq!(applies(&paper, &s), None, "one length one ulp off");
        s.h[17] = 0.02;
        let mut variants: Vec<Method> = Vec::new();
        for scheme in [Scheme::Cspm, Scheme::Gspm, Scheme::Gsph] {
            variants.push(Method { scheme, ..paper });
        }
        variants.push(Method {
            density: DensityForm::Continuity,
            ..paper
        });
        variants.push(Method {
            evolve_smoothing_length: true,
            ..paper
        });
        variants.push(Method {
            switch: Some(crate::methods::ViscositySwitch::default()),
            ..paper
        });
        variants.push(Method {
            conductivity: Some(crate::methods::ArtificialConductivity::default()),
            ..paper
        });
        variants.push(Method {
            adaptive_h: Some(crate::methods::AdaptiveSmoothing::default()),
            ..paper
        });
        for options in &variants {
            assert_eq!(applies(options, &s), None, "{options:?}");
        }
    }

    /// With lengths that differ, `evaluate` gives the gathers' bits (of `sph.rs`): the
    /// fallback.
    #[test]
    fn varying_lengths_take_the_gathers_path() {
        let n = 200;
        let gaps: Vec<f64> = (0..n).map(|i| 0.005 + 0.001 * ((i % 7) as f64)).collect();
        let mut s = state(&gaps, &[0.3, -0.1, 0.2], &[2.5, 1.5], 0.02);
        for (i, h) in s.h.iter_mut().enumerate() {
            *h = 0.015 + 0.0001 * (i % 11) as f64;
        }
        let options = paper(true);
        assert_eq!(applies(&options, &s), None);
        assert_same_bits(&s, &options);
    }

    /// So it is when the state is split across threads (the sweep of each piece starting
    /// `width` ranks early), for one and two threads alike, and on the portable path.
    #[test]
    fn pair_once_is_the_gathers_bit_for_bit_in_pieces() {
        let n = 3 * crate::parallel::PARALLEL_MIN_ITEMS / 2;
        let gaps: Vec<f64> = (0..n)
            .map(|i| 1e-5 * (1.0 + 0.5 * ((i * 7919 % 13) as f64 / 13.0)))
            .collect();
        let v: Vec<f64> = (0..97).map(|i| (i as f64 * 0.37).sin()).collect();
        let e: Vec<f64> = (0..89).map(|i| 2.0 + (i as f64 * 0.21).cos()).collect();
        let s = state(&gaps, &v, &e, 1.3e-4);
        let before = crate::parallel::wide_simd_enabled();
        for (threads, wide) in [(1, true), (2, true), (2, false)] {
            // either SIMD path (results do not depend on it, so other tests do not see it)
            crate::parallel::set_wide_simd(wide);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| assert_same_bits(&s, &paper(true)));
        }
        crate::parallel::set_wide_simd(before);
    }
}
