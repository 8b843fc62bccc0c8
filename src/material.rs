//! How a scene turns density and energy into pressure and sound speed.
//!
//! A plain gas is its equation of state; the TNT slab adds a programmed burn that depends on
//! position and time. The integrator calls [`Material::update`] whenever `rho` or `e` change.

use crate::eos::{ColdMemo, ColdTable, ColdTerms, Eos, IdealGas, Jwl};
use crate::lanes::select;
use crate::particles::Particles;

/// Fills `p` and `c` of every particle from its `rho`, `e` (and, for a burn, `x` and `t`).
pub trait Material: Sync {
    /// Update `state.p` and `state.c` at time `t`.
    fn update(&self, t: f64, state: &mut Particles);

    /// The book's viscosity sound speed `sqrt((gamma - 1) e)` if this material has one.
    fn book_sound_speed(&self, _e: f64) -> Option<f64> {
        None
    }
}

/// A single ideal gas everywhere.
#[derive(Debug, Clone, Copy)]
pub struct GasMaterial(pub IdealGas);

impl Material for GasMaterial {
    fn update(&self, _t: f64, state: &mut Particles) {
        let (rho, e) = (&state.rho[..], &state.e[..]);
        let outputs = (&mut state.p[..], &mut state.c[..]);
        crate::parallel::for_each_piece(0..rho.len(), outputs, &|range, (p, c)| {
            for (k, i) in range.enumerate() {
                p[k] = self.0.pressure(rho[i], e[i]);
                c[k] = self.0.sound_speed(rho[i], e[i]);
            }
        });
    }

    /// Liu & Liu's code uses `c = sqrt((gamma - 1) e)` in its viscosity.
    fn book_sound_speed(&self, e: f64) -> Option<f64> {
        Some(((self.0.gamma() - 1.0) * e.max(0.0)).sqrt())
    }
}

/// The linear burn ramp of the programmed burn: the fraction of a cell of width `width`
/// centred on the particle that a front at distance `front` from the detonation point has
/// swept, for a particle at distance `distance` from it,
///
/// ```text
/// F = clamp((front - distance) / width + 1/2, 0, 1).
/// ```
///
/// `F` is 0 until the front is `width/2` short of the particle, 1/2 when the front passes the
/// particle's centre, 1 once it is `width/2` beyond; it never decreases as the front advances.
#[inline]
pub fn burn_fraction(front: f64, distance: f64, width: f64) -> f64 {
    ((front - distance) / width + 0.5).clamp(0.0, 1.0)
}

/// JWL detonation products released by a programmed burn (the TNT slab of section 5.3).
///
/// A front leaves the detonation point `x_d` at `t = 0` and runs at the prescribed speed `D`
/// in both directions; particle `i` is reached when `D t = |X_i - x_d|`, where `X_i` is its
/// **initial** position (a Lagrangian label: the explosive ahead of the front is at rest in the
/// exact solution, so initial and current positions agree there, and the burn does not depend
/// on how a scheme happens to move unburnt particles). Its pressure is the burn fraction times
/// eq. (27),
///
/// ```text
/// p_i = F_i(t) p_JWL(rho_i, e_i),   F_i(t) = burn_fraction(D t, |X_i - x_d|, w),
/// ```
///
/// and its sound speed is the adiabatic one of that material at frozen `F`,
/// `c^2 = d(F p)/drho|_s = F ((dp/drho)_e + F p (dp/de)_rho / rho^2)`: it vanishes with `F`,
/// so the unreacted explosive is a pressureless medium with zero impedance, and neither SPH's
/// viscosity nor GSPM's interface solver (eqs 15-17) lets a disturbance run ahead of the front,
/// as in the exact solution (whose unreacted explosive is at `p0 = 0`). The chemical energy
/// `e0` is in `e` from the start; the burn only decides when it can do work, so total energy
/// is conserved exactly by any scheme that conserves it for a plain equation of state.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgrammedBurn {
    /// Equation of state of the products.
    pub jwl: Jwl,
    /// Detonation point `x_d` (m).
    pub detonation_point: f64,
    /// Front speed `D` (m/s).
    pub speed: f64,
    /// Ramp width `w` (m) of [`burn_fraction`].
    pub width: f64,
    /// Initial positions `X_i`, indexed like the particles.
    pub initial_x: Vec<f64>,
    /// Which sound speed the burning material reports.
    pub sound_speed: BurnSoundSpeed,
    /// The burn model: the programmed burn alone (the paper's form) or with the compression
    /// ("beta") burn beside it.
    pub model: BurnModel,
    /// The JWL's density-only terms of the last update, per particle (scratch: it never
    /// changes a result, see [`ColdMemo`]).
    pub memo: ColdMemo,
}

/// How the burn fraction is set: by the programmed lighting time alone, or also by the
/// compression a particle has reached.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "model")]
pub enum BurnModel {
    /// `F = F_programmed` ([`burn_fraction`]), the paper's form.
    #[default]
    Programmed,
    /// `F = max(F_programmed, F_beta)` with the compression burn [`BetaBurn`] (Wilkins 1964).
    Beta(BetaBurn),
}

/// The names of the burn models on the command line and in scene files.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum BurnModelName {
    /// The programmed burn alone (the paper's form).
    #[default]
    Programmed,
    /// Programmed plus compression ("beta") burn.
    Beta,
}

/// The compression ("beta") burn of Wilkins (1964), as production hydrocodes combine it with
/// the programmed burn (LS-DYNA's `F2`):
///
/// ```text
/// F_beta = clamp((1 - V/V0) / (1 - V_cj/V0), 0, 1),   V = 1/rho,
/// ```
///
/// 0 at the initial specific volume `V0`, 1 once the particle is compressed to the C-J
/// volume `V_cj`. Behind the programmed front `F_programmed = 1`, so the maximum never lets a
/// particle un-burn as the Taylor wave expands it; ahead of it, a particle a smeared front has
/// already compressed starts to release its energy in proportion to that compression.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BetaBurn {
    /// Initial specific volume `V0` (m^3/kg).
    pub v0: f64,
    /// Specific volume `V_cj` (m^3/kg) at which the particle is fully burnt; `0 < V_cj < V0`.
    pub v_cj: f64,
}

impl BetaBurn {
    /// `F_beta` at density `rho`.
    #[inline]
    pub fn fraction(&self, rho: f64) -> f64 {
        let v = 1.0 / rho;
        ((1.0 - v / self.v0) / (1.0 - self.v_cj / self.v0)).clamp(0.0, 1.0)
    }
}

impl BurnModel {
    /// The burn fraction of a particle whose programmed fraction is `programmed`, at `rho`.
    #[inline]
    pub fn fraction(&self, programmed: f64, rho: f64) -> f64 {
        match self {
            BurnModel::Programmed => programmed,
            BurnModel::Beta(beta) => programmed.max(beta.fraction(rho)),
        }
    }
}

/// The sound speed of a partly burnt particle (it sets SPH's viscosity and GSPM's impedance).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum BurnSoundSpeed {
    /// The adiabatic sound speed of `F p_JWL` at frozen `F` (0 in the unreacted explosive).
    #[default]
    Frozen,
    /// The products' sound speed at `(rho, e)` whatever `F` is, so the unreacted explosive
    /// has the impedance of products at `(rho0, e0)` (a sensitivity option: a burning
    /// neighbour then loads it before the front arrives).
    Products,
}

impl ProgrammedBurn {
    /// Programmed burn fraction of particle `i` at time `t` (the burn model may raise it).
    #[inline]
    pub fn fraction(&self, i: usize, t: f64) -> f64 {
        self.fraction_at(self.initial_x[i], t)
    }

    /// Programmed burn fraction at time `t` of a particle that started at `x0`.
    #[inline]
    fn fraction_at(&self, x0: f64, t: f64) -> f64 {
        burn_fraction(
            self.speed * t.max(0.0),
            (x0 - self.detonation_point).abs(),
            self.width,
        )
    }

    /// Burn fraction of particle `i` at time `t` and density `rho` under the burn model.
    #[inline]
    pub fn burnt_fraction(&self, i: usize, t: f64, rho: f64) -> f64 {
        self.model.fraction(self.fraction(i, t), rho)
    }

    /// `(p, c)` of burnt fraction `f` at `(rho, e)`: `F p_JWL` and the frozen-`F` sound speed.
    #[inline(always)]
    pub fn state(&self, f: f64, rho: f64, e: f64) -> (f64, f64) {
        self.state_from(f, self.jwl.cold_terms(rho), rho, e)
    }

    /// [`Self::state`] from the JWL's [`ColdTerms`] of `rho` (the same bits).
    ///
    /// Branch-free (the unreacted case is selected, not skipped), so the update of every
    /// particle runs in SIMD lanes.
    #[inline(always)]
    fn state_from(&self, f: f64, cold: ColdTerms, rho: f64, e: f64) -> (f64, f64) {
        let frozen = self.sound_speed == BurnSoundSpeed::Frozen;
        let unreacted = (f <= 0.0) & frozen;
        let (p, dp_drho) = self.jwl.pressure_and_dp_drho_from(cold, rho, e);
        // c^2 = dp/drho + (p / rho^2) dp/de with dp/de = omega rho: omega p / rho (both
        // forms selected, not branched on, so that the lanes stay in SIMD registers)
        let w_over_rho = self.jwl.omega / rho;
        let c2 = select(
            frozen,
            f * (dp_drho + f * p * w_over_rho),
            dp_drho + p * w_over_rho,
        );
        (
            select(unreacted, 0.0, f * p),
            select(unreacted, 0.0, c2.max(0.0).sqrt()),
        )
    }
}

impl Material for ProgrammedBurn {
    fn update(&self, t: f64, state: &mut Particles) {
        debug_assert_eq!(state.len(), self.initial_x.len());
        let mut own = ColdTable::default();
        let mut held = self.memo.table();
        let table = held.as_deref_mut().unwrap_or(&mut own);
        table.ready(&self.jwl, &state.rho);
        burn_update(self, t, state, table);
    }
}

/// Particles per chunk of [`burn_update`].
const BURN_CHUNK: usize = 8;

crate::parallel::simd_fn! {
/// [`ProgrammedBurn`]'s update as lane loops over chunks of particles. A chunk whose
/// particles are all unreacted (with the frozen sound speed) skips the JWL: [`ProgrammedBurn::state`]
/// selects `(0, 0)` for each of them, so the result is the same bit for bit. A chunk whose
/// densities are those of its entries in `memo` reuses their [`ColdTerms`] (the same bits as
/// forming them again); any other chunk forms them and keeps them there. Every chunk but a
/// short last one runs [`BURN_CHUNK`] lanes as fixed-size arrays, so the lane loops, the
/// tests and the zero stores compile to SIMD registers without calls.
fn burn_update(burn: &ProgrammedBurn, t: f64, state: &mut Particles, memo: &mut ColdTable) {
    let n = burn.initial_x.len();
    let whole = n / BURN_CHUNK * BURN_CHUNK;
    let (rho, e) = (&state.rho[..n], &state.e[..n]);
    let (p, c) = (&mut state.p[..n], &mut state.c[..n]);
    let inputs = burn.initial_x[..whole]
        .chunks_exact(BURN_CHUNK)
        .zip(rho[..whole].chunks_exact(BURN_CHUNK))
        .zip(e[..whole].chunks_exact(BURN_CHUNK));
    let outputs = p[..whole]
        .chunks_exact_mut(BURN_CHUNK)
        .zip(c[..whole].chunks_exact_mut(BURN_CHUNK));
    let entries = memo.rho[..whole]
        .chunks_exact_mut(BURN_CHUNK)
        .zip(memo.p[..whole].chunks_exact_mut(BURN_CHUNK))
        .zip(memo.dp_drho[..whole].chunks_exact_mut(BURN_CHUNK));
    for ((((x0, rho), e), (p, c)), entry) in inputs.zip(outputs).zip(entries) {
        let lanes = |v: &[f64]| -> Lanes { v.try_into().expect("a whole chunk") };
        let (p_lanes, c_lanes) = burn_chunk(burn, t, (lanes(x0), lanes(rho), lanes(e)), entry);
        p.copy_from_slice(&p_lanes);
        c.copy_from_slice(&c_lanes);
    }
    for i in whole..n {
        let f = burn.burnt_fraction(i, t, rho[i]);
        (p[i], c[i]) = burn.state(f, rho[i], e[i]);
    }
}
}

/// The lanes of one whole chunk of [`burn_update`].
type Lanes = [f64; BURN_CHUNK];

/// A chunk's entries of the memo: densities, [`ColdTerms::p`], [`ColdTerms::dp_drho`].
type Entries<'a> = ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]);

/// One whole chunk of [`burn_update`]: `(p, c)` of the particles `(x0, rho, e)`, with the
/// chunk's `entries` of the memo. The burn model is applied after the programmed fractions
/// (the same `max`), so no lane loop branches.
#[inline(always)]
fn burn_chunk(
    burn: &ProgrammedBurn,
    t: f64,
    (x0, rho, e): (Lanes, Lanes, Lanes),
    ((memo_rho, memo_p), memo_dp): Entries<'_>,
) -> (Lanes, Lanes) {
    let mut f = [0.0; BURN_CHUNK];
    for l in 0..BURN_CHUNK {
        f[l] = burn.fraction_at(x0[l], t);
    }
    if burn.model != BurnModel::Programmed {
        for l in 0..BURN_CHUNK {
            f[l] = burn.model.fraction(f[l], rho[l]);
        }
    }
    let mut unreacted = true;
    for fraction in f {
        unreacted &= fraction <= 0.0;
    }
    let (mut p, mut c) = ([0.0; BURN_CHUNK], [0.0; BURN_CHUNK]);
    if burn.sound_speed == BurnSoundSpeed::Frozen && unreacted {
        return (p, c);
    }
    let lanes = |v: &[f64]| -> Lanes { v.try_into().expect("a whole chunk") };
    let mut known = true;
    for (r, m) in rho.iter().zip(lanes(memo_rho)) {
        known &= r.to_bits() == m.to_bits();
    }
    // the terms as arrays of lanes (a loop over the memo's slices would not stay in SIMD)
    let (cold_p, cold_dp) = if known {
        (lanes(memo_p), lanes(memo_dp))
    } else {
        let cold = cold_lanes(&burn.jwl, rho);
        memo_rho.copy_from_slice(&rho);
        memo_p.copy_from_slice(&cold.0);
        memo_dp.copy_from_slice(&cold.1);
        cold
    };
    for l in 0..BURN_CHUNK {
        let cold = ColdTerms {
            p: cold_p[l],
            dp_drho: cold_dp[l],
        };
        (p[l], c[l]) = burn.state_from(f[l], cold, rho[l], e[l]);
    }
    (p, c)
}

/// The [`ColdTerms`] of a chunk's densities, as `(p, dp_drho)` lanes.
#[inline(always)]
fn cold_lanes(jwl: &Jwl, rho: Lanes) -> (Lanes, Lanes) {
    let (mut p, mut dp) = ([0.0; BURN_CHUNK], [0.0; BURN_CHUNK]);
    for l in 0..BURN_CHUNK {
        let cold = jwl.cold_terms(rho[l]);
        (p[l], dp[l]) = (cold.p, cold.dp_drho);
    }
    (p, dp)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chunked update equals the state of every particle on its own: unreacted chunks,
    /// a chunk the front is crossing and burnt ones, a partial last chunk, both sound speeds,
    /// and again after `e` and one chunk's densities changed (the memo reused and renewed).
    #[test]
    fn the_chunked_burn_update_is_the_per_particle_state() {
        let n = 5 * BURN_CHUNK + 3;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        // the compression burn lights the compressed particles ahead of the front
        let beta = BurnModel::Beta(BetaBurn {
            v0: 1.0 / 1630.0,
            v_cj: 1.0 / 1700.0,
        });
        let cases = [BurnSoundSpeed::Frozen, BurnSoundSpeed::Products]
            .into_iter()
            .flat_map(|sound_speed| [(sound_speed, BurnModel::Programmed), (sound_speed, beta)]);
        for (sound_speed, model) in cases {
            let burn = ProgrammedBurn {
                jwl: Jwl::tnt_llnl(),
                detonation_point: 0.0,
                speed: Jwl::TNT_DETONATION_SPEED,
                width: 3e-3,
                initial_x: x.clone(),
                sound_speed,
                model,
                memo: ColdMemo::default(),
            };
            let mut state = Particles {
                x: x.clone(),
                rho: (0..n).map(|k| 1630.0 + k as f64).collect(),
                e: vec![Jwl::TNT_E0; n],
                p: vec![f64::NAN; n],
                c: vec![f64::NAN; n],
                ..Particles::default()
            };
            // the front at 2.5 chunks: burnt, crossing and unreacted chunks
            let t = 2.5 * BURN_CHUNK as f64 * 1e-3 / burn.speed;
            burn.update(t, &mut state);
            assert_per_particle(&burn, t, &state);
            let unreacted = state.p.iter().filter(|&&p| p == 0.0).count();
            if model == BurnModel::Programmed {
                assert!(
                    unreacted > BURN_CHUNK && unreacted < n - BURN_CHUNK,
                    "{unreacted}"
                );
            } else {
                // the front lights the uncompressed first particle, compression every other
                assert_eq!(unreacted, 0);
            }
            // later, with every e changed and one burnt chunk's density: the memo's entries
            // serve the other chunks, the changed one forms its own again
            let later = 1.2 * t;
            state.e.iter_mut().for_each(|e| *e *= 0.9);
            state.rho[BURN_CHUNK + 3] *= 1.01;
            burn.update(later, &mut state);
            assert_per_particle(&burn, later, &state);
        }
    }

    /// Each particle's `(p, c)` in `state` is its own [`ProgrammedBurn::state`], bit for bit.
    fn assert_per_particle(burn: &ProgrammedBurn, t: f64, state: &Particles) {
        for i in 0..state.len() {
            let f = burn.burnt_fraction(i, t, state.rho[i]);
            let (p, c) = burn.state(f, state.rho[i], state.e[i]);
            assert_eq!(
                (state.p[i].to_bits(), state.c[i].to_bits()),
                (p.to_bits(), c.to_bits()),
                "{i} at {t}"
            );
        }
    }
}
