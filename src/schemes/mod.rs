//! The three particle schemes of the paper. Each turns a state into rates `drho/dt`, `dv/dt`,
//! `de/dt` (and `dh/dt` when the smoothing length evolves, eq. 28).
//!
//! A scheme never knows about scenes or reports: it sees particles, their pairs, a
//! [`Material`] for pressure and sound speed, and its [`SchemeOptions`].

mod cspm;
mod gspm;
mod sph;
mod viscosity;

pub use viscosity::{ArtificialViscosity, ViscositySoundSpeed};

use crate::failure::{FailureCause, SimulationFailure};
use crate::kernel;
use crate::material::Material;
use crate::neighbors::{Neighbours, interacts_sorted};
use crate::operators::MIN_CSPM_DENOMINATOR;
use crate::parallel;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// A particle scheme: how field values and derivatives are estimated from neighbours.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Traditional SPH (eqs 1-2; Liu & Liu's shock-tube formulation).
    Sph,
    /// Corrective smoothed particle method (eqs 8-13).
    Cspm,
    /// Godunov-type CSPM (eqs 15-23).
    Gspm,
}

impl Scheme {
    /// All schemes, in the paper's order.
    pub const ALL: [Scheme; 3] = [Scheme::Sph, Scheme::Cspm, Scheme::Gspm];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Sph => "sph",
            Scheme::Cspm => "cspm",
            Scheme::Gspm => "gspm",
        }
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How density evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DensityForm {
    /// Recomputed from positions every evaluation: `sum_j m_j W_ij` (self term included).
    Summation,
    /// Recomputed every evaluation by CSPM's normalised eq. (10),
    /// `sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij`, with the previous densities in the
    /// normaliser (so it acts as a Shepard filter applied once per step).
    Normalised,
    /// Integrated from a continuity equation: SPH `sum_j m_j (v_i - v_j) dW_ij/dx_i`,
    /// CSPM eq. (11), GSPM eq. (21).
    Continuity,
}

/// Which GSPM momentum and energy equations to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum GspmForm {
    /// Eqs (18)-(23) as the paper states them (not pairwise antisymmetric).
    Paper,
    /// Eqs (18)-(22) as written, and eq. (23) with the interface pressure inside the sum,
    /// `de_i/dt = -1/rho_i sum_j V*_ij p*_ij (v*_ij - v_i) W_ij,x / D_i`: the internal-energy
    /// equation implied by a total-energy flux `p* v*` through the interface. The paper's
    /// `p_i` outside the sum drops the work done by the Riemann solver's dissipation, so the
    /// kinetic energy it removes at a shock never becomes heat.
    InterfaceEnergy,
    /// A pairwise antisymmetric exchange through the interface (Parshikov & Medin 2002):
    /// `dv_i/dt = -sum_j m_j 2 p*_ij / (rho_i rho_j) dW_ij/dx_i`,
    /// `de_i/dt = sum_j m_j 2 p*_ij / (rho_i rho_j) (v_i - v*_ij) dW_ij/dx_i`,
    /// `drho_i/dt = 2 rho_i sum_j V_j (v_i - v*_ij) dW_ij/dx_i`: conserves momentum and
    /// energy to round-off.
    Conservative,
}

/// How GSPM builds the two states of each pair's Riemann problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Reconstruction {
    /// The particles' own values (the paper: piecewise-constant states, eq. 14).
    #[default]
    Constant,
    /// Values extrapolated to the interface with each particle's CSPM gradient (eq. 9),
    /// limited to lie between the two particles' values (a MUSCL-type, monotone
    /// reconstruction): the acoustic dissipation then vanishes in smooth flow at second order
    /// instead of acting at full strength on every pair within `2h`.
    Linear,
}

/// Everything a scheme needs to know besides the state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SchemeOptions {
    /// The scheme.
    pub scheme: Scheme,
    /// Density form.
    pub density: DensityForm,
    /// Artificial viscosity, if any.
    pub viscosity: Option<ArtificialViscosity>,
    /// GSPM variant (ignored by SPH and CSPM).
    pub gspm_form: GspmForm,
    /// GSPM interface-state reconstruction (ignored by SPH and CSPM).
    #[serde(default)]
    pub reconstruction: Reconstruction,
    /// Keep the `v* dt` displacement of the interface in eq. (18) (the paper's form); without
    /// it the interface sits at the volume-weighted point between the particles.
    #[serde(default = "default_true")]
    pub interface_motion: bool,
    /// Evolve `h` by eq. (28).
    pub evolve_smoothing_length: bool,
}

impl SchemeOptions {
    /// The paper's form of each scheme: SPH as in Liu & Liu's book (summation density,
    /// Monaghan viscosity); CSPM eqs 11-13 without viscosity; GSPM eqs 18-23 (continuity
    /// density eq. 21, no viscosity: the acoustic Riemann solver provides the dissipation).
    pub fn paper(scheme: Scheme) -> Self {
        match scheme {
            Scheme::Sph => Self {
                scheme,
                density: DensityForm::Summation,
                viscosity: Some(ArtificialViscosity::default()),
                gspm_form: GspmForm::Paper,
                reconstruction: Reconstruction::Constant,
                interface_motion: true,
                evolve_smoothing_length: false,
            },
            Scheme::Cspm | Scheme::Gspm => Self {
                scheme,
                density: DensityForm::Continuity,
                viscosity: None,
                gspm_form: GspmForm::Paper,
                reconstruction: Reconstruction::Constant,
                interface_motion: true,
                evolve_smoothing_length: false,
            },
        }
    }
}

fn default_true() -> bool {
    true
}

/// Time derivatives of the particle fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rates {
    /// `drho/dt` (zero with summation density).
    pub drho: Vec<f64>,
    /// `dv/dt`.
    pub dv: Vec<f64>,
    /// `de/dt`.
    pub de: Vec<f64>,
    /// `dh/dt` (zero unless the smoothing length evolves).
    pub dh: Vec<f64>,
}

impl Rates {
    fn reset(&mut self, n: usize) {
        for v in [&mut self.drho, &mut self.dv, &mut self.de, &mut self.dh] {
            v.clear();
            v.resize(n, 0.0);
        }
    }
}

/// Scratch arrays reused between evaluations so the time loop does not allocate.
///
/// Per pair (a slot of the [`Neighbours`] band): `W_ij`, `dW_ij/dx_i` (each evaluated once
/// per pair) and, for GSPM, the interface state of the pair's Riemann problem (solved once
/// per pair). Per particle: values the pair terms read (`V = m/rho`, `p/rho^2` or `rho c`,
/// the viscosity's sound speed) and the gradient denominators.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// `W_ij` of each pair (only filled when a summation density needs it).
    w: Vec<f64>,
    /// `dW_ij/dx_i` of each pair.
    pub(super) dw: Vec<f64>,
    /// Whether each slot of the band is a pair (the support rule, tested once per pair).
    pub(super) near: Vec<u8>,
    /// Interface velocity `v*_ij` of each pair (GSPM).
    star_v: Vec<f64>,
    /// Interface pressure `p*_ij` (GSPM paper forms) or the pair's momentum flux
    /// `2 p*_ij / (rho_i rho_j) dW_ij/dx_i` (conservative form).
    star_p: Vec<f64>,
    /// Volume share `V_i / (V_i + V_j)` of each pair (GSPM paper forms).
    share: Vec<f64>,
    /// `V_i = m_i / rho_i`.
    volume: Vec<f64>,
    /// SPH: `p_i / rho_i^2`; GSPM: the impedance `rho_i c_i`.
    aux: Vec<f64>,
    /// The sound speed the viscosity uses.
    visc_c: Vec<f64>,
    /// The viscosity's `Pi_ij` of each pair.
    pub(super) visc_pi: Vec<f64>,
    /// CSPM-type gradient denominators (checked after the gather).
    denominator: Vec<f64>,
    /// Densities of eq. (10) before they replace the old ones.
    new_rho: Vec<f64>,
    /// Per-particle velocity slopes for GSPM's reconstruction.
    slope_v: Vec<f64>,
    /// Per-particle pressure slopes for GSPM's reconstruction.
    slope_p: Vec<f64>,
    /// The state in rank order, for particles not indexed left to right.
    sorted: Option<Box<(Particles, Rates)>>,
}

impl Workspace {
    /// `W` (if `with_w`) and `dW/dx_i` of every pair, once per pair.
    fn prepare(&mut self, state: &Particles, band: &Neighbours, with_w: bool) {
        let slots = band.slots();
        self.dw.resize(slots, 0.0);
        if with_w {
            self.w.resize(slots, 0.0);
        } else {
            self.w.clear();
        }
        self.near.resize(slots, 0);
        kernel_pass(state, band, &mut self.w, &mut self.dw, &mut self.near);
    }

    /// Size the per-particle arrays for `n` particles.
    fn particles(&mut self, n: usize) {
        for v in [
            &mut self.volume,
            &mut self.aux,
            &mut self.visc_c,
            &mut self.denominator,
            &mut self.slope_v,
            &mut self.slope_p,
        ] {
            v.resize(n, 0.0);
        }
    }
}

simd_fn! {
/// `W` (when `w` is not empty) and `dW/dx_i` of every slot of the band.
fn kernel_pass(state: &Particles, band: &Neighbours, w: &mut [f64], dw: &mut [f64], near: &mut [u8]) {
    let (x, h) = (state.x.as_slice(), state.h.as_slice());
    // with one smoothing length everywhere, h_ij = (h + h) / 2 = h exactly for every pair
    let uniform = h.first().copied().filter(|&h0| h.iter().all(|&hk| hk == h0));
    let parallel = parallel::worth_splitting(band.particles());
    macro_rules! pass {
        ($kernel:expr) => {
            if !w.is_empty() {
                parallel::for_each_piece_if(
                    parallel,
                    0..dw.len(),
                    ((w, dw), near),
                    &|r, ((w, dw), near): ((&mut [f64], &mut [f64]), &mut [u8])| {
                        for (d, p0, at, len) in diagonal_pieces(band, r) {
                            let (xi, xj) = (&x[p0..p0 + len], &x[p0 + d..p0 + d + len]);
                            let (hi, hj) = (&h[p0..p0 + len], &h[p0 + d..p0 + d + len]);
                            let (w, dw) = (&mut w[at..at + len], &mut dw[at..at + len]);
                            let near = &mut near[at..at + len];
                            for l in 0..len {
                                (w[l], dw[l]) = $kernel(xi[l] - xj[l], 0.5 * (hi[l] + hj[l]));
                                near[l] = interacts_sorted(xi[l], xj[l], hi[l], hj[l]) as u8;
                            }
                        }
                    },
                );
            } else {
                parallel::for_each_piece_if(
                    parallel,
                    0..dw.len(),
                    (dw, near),
                    &|r, (dw, near): (&mut [f64], &mut [u8])| {
                        for (d, p0, at, len) in diagonal_pieces(band, r) {
                            let (xi, xj) = (&x[p0..p0 + len], &x[p0 + d..p0 + d + len]);
                            let (hi, hj) = (&h[p0..p0 + len], &h[p0 + d..p0 + d + len]);
                            let (dw, near) = (&mut dw[at..at + len], &mut near[at..at + len]);
                            for l in 0..len {
                                dw[l] = $kernel(xi[l] - xj[l], 0.5 * (hi[l] + hj[l])).1;
                                near[l] = interacts_sorted(xi[l], xj[l], hi[l], hj[l]) as u8;
                            }
                        }
                    },
                );
            }
        };
    }
    match uniform {
        Some(h0) => {
            let inv_h = 1.0 / h0;
            pass!(|dx, hij| kernel::w_and_dw_dx_select_inv(dx, hij, inv_h))
        }
        None => pass!(kernel::w_and_dw_dx_select),
    }
}
}

/// The diagonals computed for the block of rank `r`: every slot a sum can read, that is the
/// block's own pairs to the right and the pairs `(r, r + d)` that the left-going sums of the
/// later blocks within reach visit (so no slot a sum reads is left from an earlier step).
#[inline(always)]
fn slot_width(band: &Neighbours, r: usize) -> usize {
    let start = r / BLOCK * BLOCK;
    let end = (start + BLOCK + band.width()).min(band.particles());
    let (right, left) = band.widths(start, end);
    right.max(left)
}

/// The slots `range` of the band, cut into runs along one diagonal and one block of ranks:
/// `(d, r0, at, len)` for the pairs `(r0 + l, r0 + l + d)`, `l < len`, stored at `at + l`
/// relative to `range.start`. Slots past the end of a diagonal, and those of blocks whose
/// pairs do not reach that far, are skipped.
#[inline(always)]
pub(crate) fn diagonal_pieces(
    band: &Neighbours,
    range: Range<usize>,
) -> impl Iterator<Item = (usize, usize, usize, usize)> + '_ {
    let n = band.particles();
    let mut slot = range.start;
    std::iter::from_fn(move || {
        while slot < range.end {
            let (d, r0) = (slot / n + 1, slot % n);
            // one block of ranks at a time, within this diagonal and range
            let block_end = ((r0 / BLOCK + 1) * BLOCK).min(n);
            let stop = range.end.min((d - 1) * n + block_end);
            let valid_end = (stop - (d - 1) * n).min(n.saturating_sub(d));
            let at = slot - range.start;
            slot = stop;
            if valid_end > r0 && slot_width(band, r0) >= d {
                return Some((d, r0, at, valid_end - r0));
            }
        }
        None
    })
}

pub(crate) use crate::neighbors::BLOCK;

/// Four per-particle outputs of a block, as [`for_each_block`] hands them out.
pub(crate) type Outputs4<'a> = (
    (&'a mut [f64], &'a mut [f64]),
    (&'a mut [f64], &'a mut [f64]),
);

/// Which particle of its pair the summing particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// The pair's left particle (the neighbour is to the right, rank `r + d`).
    First,
    /// The pair's right particle (the neighbour is to the left, rank `r - d`).
    Second,
}

/// One diagonal's run of a gather over the ranks `p0 .. p0 + len`: their neighbours are
/// `q0 .. q0 + len`, the pairs' values are at `slot0 ..` of the per-pair arrays, and the
/// accumulators of the run start at `acc0` in the block's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    /// Which side of its pair each summing particle is.
    pub side: Side,
    /// First summing rank.
    pub p0: usize,
    /// First neighbour rank.
    pub q0: usize,
    /// First slot of the pairs.
    pub slot0: usize,
    /// Offset of `p0` in the block.
    pub acc0: usize,
    /// Number of lanes.
    pub len: usize,
}

impl Run {
    /// `values[p0 .. p0 + len]`: the summing particles' values.
    #[inline(always)]
    pub fn mine<'a>(&self, values: &'a [f64]) -> &'a [f64] {
        &values[self.p0..self.p0 + self.len]
    }

    /// `values[q0 .. q0 + len]`: the neighbours' values.
    #[inline(always)]
    pub fn theirs<'a>(&self, values: &'a [f64]) -> &'a [f64] {
        &values[self.q0..self.q0 + self.len]
    }

    /// The pairs' values.
    #[inline(always)]
    pub fn pair<'a, T>(&self, values: &'a [T]) -> &'a [T] {
        &values[self.slot0..self.slot0 + self.len]
    }

    /// The run's accumulators in a block.
    #[inline(always)]
    pub fn acc<'a>(&self, block: &'a mut [f64; BLOCK]) -> &'a mut [f64] {
        &mut block[self.acc0..self.acc0 + self.len]
    }

    /// Sign that turns the pair's `dW_ij/dx_i` into `dW/dx` of the summing particle.
    #[inline(always)]
    pub fn sign(&self) -> f64 {
        match self.side {
            Side::First => 1.0,
            Side::Second => -1.0,
        }
    }
}

/// Every diagonal run of the block of ranks `start .. end` in the order of the particles'
/// sums: the neighbours to the left from the farthest (`d = width .. 1`), then those to the
/// right from the nearest (`d = 1 .. width`), so each lane adds its pair terms in ascending
/// neighbour rank, the order of the [`crate::neighbors::PairList`].
#[inline(always)]
pub(crate) fn runs(band: &Neighbours, start: usize, end: usize) -> impl Iterator<Item = Run> {
    let n = band.particles();
    let (right, left) = band.widths(start, end);
    let to_left = (1..=left).rev().filter_map(move |d| {
        let lo = start.max(d);
        (lo < end).then_some(Run {
            side: Side::Second,
            p0: lo,
            q0: lo - d,
            slot0: (d - 1) * n + lo - d,
            acc0: lo - start,
            len: end - lo,
        })
    });
    let to_right = (1..=right).filter_map(move |d| {
        let hi = end.min(n.saturating_sub(d));
        (start < hi).then_some(Run {
            side: Side::First,
            p0: start,
            q0: start + d,
            slot0: (d - 1) * n + start,
            acc0: 0,
            len: hi - start,
        })
    });
    to_left.chain(to_right)
}

pub(crate) use crate::parallel::simd_fn;
pub use crate::parallel::{set_wide_simd, wide_simd_enabled};

/// Run `body(start, end, outputs)` for blocks of at most [`BLOCK`] particles, in parallel
/// pieces for large `n`; `outputs` hold one value per particle, cut to the block.
pub(crate) fn for_each_block<S, F>(n: usize, outputs: S, body: &F)
where
    S: parallel::SplitMut,
    F: Fn(usize, usize, S) + Sync,
{
    parallel::for_each_piece(0..n, outputs, &|piece: Range<usize>, mut out: S| {
        let mut start = piece.start;
        while start < piece.end {
            // blocks aligned with the band's, so each sees its own widths
            let end = ((start / BLOCK + 1) * BLOCK).min(piece.end);
            let (block, rest) = out.split_at(end - start);
            body(start, end, block);
            out = rest;
            start = end;
        }
    });
}

/// Run `body(p, ..)` for every particle `p`, writing one value per output.
macro_rules! per_particle {
    ($n:expr, ($out:ident), |$p:ident| $body:block) => {{
        $crate::parallel::for_each_piece(0..$n, $out.as_mut_slice(), &move |range: std::ops::Range<usize>, $out: &mut [f64]| {
            for (offset, $p) in range.enumerate() {
                $out[offset] = $body;
            }
        });
    }};
    ($n:expr, ($($out:ident),+), |$p:ident| $body:block) => {{
        let outs = ($($out.as_mut_slice()),+);
        $crate::parallel::for_each_piece(0..$n, outs, &move |range: std::ops::Range<usize>, ($($out),+): ($(per_particle!(@slice $out)),+)| {
            for (offset, $p) in range.enumerate() {
                let values = $body;
                per_particle!(@store offset, values, $($out),+);
            }
        });
    }};
    (@slice $out:ident) => { &mut [f64] };
    (@store $o:ident, $v:ident, $a:ident, $b:ident) => { ($a[$o], $b[$o]) = $v; };
    (@store $o:ident, $v:ident, $a:ident, $b:ident, $c:ident) => { ($a[$o], $b[$o], $c[$o]) = $v; };
    (@store $o:ident, $v:ident, $a:ident, $b:ident, $c:ident, $d:ident) => {
        ($a[$o], $b[$o], $c[$o], $d[$o]) = $v;
    };
}
pub(crate) use per_particle;

/// What a rate evaluation reads besides the state.
#[derive(Clone, Copy)]
pub struct RateInputs<'a> {
    /// Every interacting pair once (from [`crate::neighbors::NeighborSearch::band`]).
    pub neighbours: &'a Neighbours,
    /// Pressure and sound speed.
    pub material: &'a dyn Material,
    /// Time of the state.
    pub t: f64,
    /// The step, used by GSPM's moving interface (eq. 18).
    pub dt: f64,
}

/// Evaluate the rates of `state` into `rates`.
///
/// With summation density this first recomputes `state.rho` (and `p`, `c` through the
/// material).
///
/// **How the sums are formed.** Every pair quantity that is the same for both particles
/// (`W`, `dW/dx`, the interface state) is computed once per pair into the workspace; then each
/// particle sums its neighbours' terms in ascending rank (position order; for particles
/// indexed left to right that is the order of the [`crate::neighbors::PairList`], the order
/// in which a loop over the pairs scattering into both particles would add them). Each
/// particle's sum depends on no other's: particles are summed side by side in SIMD lanes and
/// large states are split across threads (see [`crate::parallel`]), with the same result at
/// any thread count and for either search.
pub fn evaluate(
    options: &SchemeOptions,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let band = inputs.neighbours;
    let n = state.len();
    assert_eq!(
        band.particles(),
        n,
        "the neighbours were found for another number of particles"
    );
    if let Some(order) = band.order() {
        return evaluate_permuted(options, state, inputs, order, work, rates);
    }
    rates.reset(n);
    work.particles(n);
    work.prepare(state, band, options.density != DensityForm::Continuity);
    match options.density {
        DensityForm::Summation => sph::summation_density(state, band, work),
        DensityForm::Normalised => cspm::normalised_summation_density(state, band, work),
        DensityForm::Continuity => {}
    }
    if options.density != DensityForm::Continuity {
        inputs.material.update(inputs.t, state);
    }
    fill_volumes(state, work);
    if let Some(visc) = &options.viscosity {
        visc.sound_speeds(state, inputs.material, &mut work.visc_c);
        visc.pair_pass(state, band, &work.visc_c, &mut work.visc_pi);
    }
    let viscosity = options.viscosity.as_ref();
    match options.scheme {
        Scheme::Sph => sph::rates(options, viscosity, state, band, work, rates),
        Scheme::Cspm => cspm::rates(viscosity, state, band, work, rates)?,
        Scheme::Gspm => gspm::rates(options, viscosity, state, band, inputs.dt, work, rates)?,
    }
    if options.density != DensityForm::Continuity {
        rates.drho.iter_mut().for_each(|r| *r = 0.0);
    }
    if options.evolve_smoothing_length {
        smoothing_length_rate(state, band, work, rates);
    }
    Ok(())
}

/// [`evaluate`] for particles not indexed left to right: on a copy in rank order, with the
/// rates and the refreshed fields copied back.
fn evaluate_permuted(
    options: &SchemeOptions,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    order: &[u32],
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let mut sorted = work.sorted.take().unwrap_or_default();
    let (copy, sorted_rates) = &mut *sorted;
    for (to, from) in copy.fields_mut().into_iter().zip(state.fields()) {
        to.clear();
        to.extend(order.iter().map(|&k| from[k as usize]));
    }
    let band = inputs.neighbours.ranked();
    let result = evaluate(
        options,
        copy,
        RateInputs {
            neighbours: &band,
            ..inputs
        },
        work,
        sorted_rates,
    );
    rates.reset(state.len());
    for (r, &k) in order.iter().enumerate() {
        let k = k as usize;
        state.rho[k] = copy.rho[r];
        state.p[k] = copy.p[r];
        state.c[k] = copy.c[r];
        rates.drho[k] = sorted_rates.drho[r];
        rates.dv[k] = sorted_rates.dv[r];
        rates.de[k] = sorted_rates.de[r];
        rates.dh[k] = sorted_rates.dh[r];
    }
    work.sorted = Some(sorted);
    result.map_err(|f| SimulationFailure {
        particle: order[f.particle] as usize,
        ..f
    })
}

/// `V_i = m_i / rho_i` of every particle.
fn fill_volumes(state: &Particles, work: &mut Workspace) {
    let (m, rho) = (state.m.as_slice(), state.rho.as_slice());
    let volume = &mut work.volume;
    per_particle!(state.len(), (volume), |i| { m[i] / rho[i] });
}

simd_fn! {
/// Eq. (28): `dh_i/dt = -(h_i / rho_i) sum_j m_j (v_i - v_j) dW_ij/dx_i`.
fn smoothing_length_rate(state: &Particles, band: &Neighbours, work: &Workspace, rates: &mut Rates) {
    let (m, v, h, rho) = (&state.m[..], &state.v[..], &state.h[..], &state.rho[..]);
    let (dw, near) = (work.dw.as_slice(), work.near.as_slice());
    for_each_block(state.len(), rates.dh.as_mut_slice(), &|start, end, out: &mut [f64]| {
        let mut sum = [0.0; BLOCK];
        for run in runs(band, start, end) {
            let nk = run.pair(near);
            let (vi, vj, mj, dwk) = (run.mine(v), run.theirs(v), run.theirs(m), run.pair(dw));
            let sign = run.sign();
            let acc = run.acc(&mut sum);
            for l in 0..run.len {
                let dw = sign * dwk[l];
                let dvw = (vi[l] - vj[l]) * dw;
                let next = acc[l] + mj[l] * dvw;
                acc[l] = if nk[l] != 0 { next } else { acc[l] };
            }
        }
        for (l, (o, i)) in out.iter_mut().zip(start..end).enumerate() {
            *o = sum[l] * (-h[i] / rho[i]);
        }
    });
}
}

/// Refuse a CSPM-type denominator that has (nearly) vanished (the first such particle).
fn check_denominators(state: &Particles, denominator: &[f64]) -> Result<(), SimulationFailure> {
    match denominator
        .iter()
        .position(|d| d.abs() < MIN_CSPM_DENOMINATOR || !d.is_finite())
    {
        None => Ok(()),
        Some(i) => Err(SimulationFailure {
            cause: FailureCause::VanishingDenominator,
            time: f64::NAN,
            particle: i,
            x: state.x[i],
            value: denominator[i],
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::IdealGas;
    use crate::material::GasMaterial;
    use crate::neighbors::{NeighborSearch, SearchMethod};
    use proptest::prelude::*;

    /// A random ordered state: positions with random gaps, random fields.
    fn state(gaps: &[f64], v: &[f64], rho: &[f64], e: &[f64]) -> Particles {
        let n = gaps.len();
        let mut s = Particles::zeros(n);
        let mut x = 0.0;
        for i in 0..n {
            x += gaps[i];
            s.x[i] = x;
            s.v[i] = v[i];
            s.rho[i] = rho[i];
            s.e[i] = e[i];
            s.m[i] = rho[i] * gaps[i];
            s.h[i] = 0.03;
        }
        s
    }

    /// Rates of `options` for `s`; totals `(sum m dv, sum m (de + v dv), scale)`.
    fn totals(options: SchemeOptions, mut s: Particles) -> (f64, f64, f64) {
        let material = GasMaterial(IdealGas::new(1.4).unwrap());
        material.update(0.0, &mut s);
        let mut neighbours = crate::neighbors::Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&s.x, &s.h, &mut neighbours);
        let mut work = Workspace::default();
        let mut rates = Rates::default();
        let inputs = RateInputs {
            neighbours: &neighbours,
            material: &material,
            t: 0.0,
            dt: 1e-3,
        };
        evaluate(&options, &mut s, inputs, &mut work, &mut rates).expect("rates");
        let momentum: f64 = (0..s.len()).map(|i| s.m[i] * rates.dv[i]).sum();
        let energy: f64 = (0..s.len())
            .map(|i| s.m[i] * (rates.de[i] + s.v[i] * rates.dv[i]))
            .sum();
        let scale: f64 = (0..s.len())
            .map(|i| {
                s.m[i] * (rates.dv[i].abs() + rates.de[i].abs() + s.v[i].abs() * rates.dv[i].abs())
            })
            .sum();
        (momentum, energy, scale)
    }

    fn fields(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
        (
            prop::collection::vec(0.005f64..0.015, n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec(0.1f64..2.0, n),
            prop::collection::vec(0.5f64..3.0, n),
        )
    }

    proptest! {
        /// SPH's symmetric p/rho^2 form (with Monaghan's viscosity) conserves momentum and
        /// total energy in its rates to round-off, on any state.
        #[test]
        fn sph_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            let (p, en, scale) = totals(SchemeOptions::paper(Scheme::Sph), state(&gaps, &v, &rho, &e));
            prop_assert!(p.abs() <= 1e-13 * scale, "momentum rate {p:e} (scale {scale:e})");
            prop_assert!(en.abs() <= 1e-13 * scale, "energy rate {en:e} (scale {scale:e})");
        }

        /// So does the conservative GSPM variant.
        #[test]
        fn conservative_gspm_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            let mut options = SchemeOptions::paper(Scheme::Gspm);
            options.gspm_form = GspmForm::Conservative;
            for reconstruction in [Reconstruction::Constant, Reconstruction::Linear] {
                options.reconstruction = reconstruction;
                let (p, en, scale) = totals(options, state(&gaps, &v, &rho, &e));
                prop_assert!(p.abs() <= 1e-13 * scale, "momentum rate {p:e} (scale {scale:e})");
                prop_assert!(en.abs() <= 1e-13 * scale, "energy rate {en:e} (scale {scale:e})");
            }
        }
    }

    /// The paper's GSPM is not pairwise antisymmetric: on a generic state its rates change the
    /// total momentum. (This documents the property the shock-tube report measures.)
    #[test]
    fn paper_gspm_does_not_conserve_momentum() {
        let n = 60;
        let gaps: Vec<f64> = (0..n)
            .map(|i| 0.01 + 0.004 * ((i * 7 % 5) as f64 - 2.0) / 2.0)
            .collect();
        let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let rho: Vec<f64> = (0..n).map(|i| 1.0 + 0.5 * (i as f64 * 0.2).cos()).collect();
        let e = vec![2.0; n];
        let (p, _, scale) = totals(
            SchemeOptions::paper(Scheme::Gspm),
            state(&gaps, &v, &rho, &e),
        );
        assert!(
            p.abs() > 1e-6 * scale,
            "momentum rate {p:e} unexpectedly conserved"
        );
    }

    #[test]
    fn mass_is_exactly_conserved_by_construction() {
        use crate::integrator::{Simulation, TimeStep};
        use crate::scenes::shock_tube::RiemannScene;
        let scene = RiemannScene::paper(1);
        let material = GasMaterial(scene.gas());
        let initial = scene.particles();
        let m0 = initial.total_mass();
        for scheme in [Scheme::Sph, Scheme::Gspm] {
            let mut sim = Simulation::new(
                initial.clone(),
                &material,
                SchemeOptions::paper(scheme),
                TimeStep::Fixed(scene.dt),
                SearchMethod::Sorted,
            );
            sim.run_until(0.1).unwrap();
            assert_eq!(
                sim.state().total_mass(),
                m0,
                "{scheme}: particle masses never change"
            );
        }
    }
}
