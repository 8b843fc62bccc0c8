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
use crate::neighbors::PairList;
use crate::operators::MIN_CSPM_DENOMINATOR;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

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
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// `W_ij` of each pair.
    w: Vec<f64>,
    /// `dW_ij/dx_i` of each pair.
    dw: Vec<f64>,
    /// CSPM-type gradient denominators.
    denominator: Vec<f64>,
    /// CSPM-type numerators of the velocity and pressure gradients.
    velocity_gradient: Vec<f64>,
    pressure_gradient: Vec<f64>,
    /// Second accumulator for normalised sums.
    normaliser: Vec<f64>,
    /// Per-particle velocity slopes for GSPM's reconstruction.
    slope_v: Vec<f64>,
    /// Per-particle pressure slopes for GSPM's reconstruction.
    slope_p: Vec<f64>,
}

impl Workspace {
    fn prepare(&mut self, state: &Particles, pairs: &PairList) {
        let n = state.len();
        self.w.clear();
        self.dw.clear();
        for (&a, &b) in pairs.i.iter().zip(&pairs.j) {
            let (i, j) = (a as usize, b as usize);
            let (w, dw) =
                kernel::w_and_dw_dx(state.x[i] - state.x[j], 0.5 * (state.h[i] + state.h[j]));
            self.w.push(w);
            self.dw.push(dw);
        }
        for v in [
            &mut self.denominator,
            &mut self.velocity_gradient,
            &mut self.pressure_gradient,
            &mut self.normaliser,
            &mut self.slope_v,
            &mut self.slope_p,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }
    }
}

/// What a rate evaluation reads besides the state.
#[derive(Clone, Copy)]
pub struct RateInputs<'a> {
    /// Every interacting pair once.
    pub pairs: &'a PairList,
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
pub fn evaluate(
    options: &SchemeOptions,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let RateInputs {
        pairs,
        material,
        t,
        dt,
    } = inputs;
    let n = state.len();
    rates.reset(n);
    work.prepare(state, pairs);
    match options.density {
        DensityForm::Summation => sph::summation_density(state, pairs, work),
        DensityForm::Normalised => cspm::normalised_summation_density(state, pairs, work),
        DensityForm::Continuity => {}
    }
    if options.density != DensityForm::Continuity {
        material.update(t, state);
    }
    match options.scheme {
        Scheme::Sph => sph::rates(options, state, pairs, work, rates),
        Scheme::Cspm => cspm::rates(options, state, pairs, work, rates)?,
        Scheme::Gspm => gspm::rates(options, state, pairs, dt, work, rates)?,
    }
    if let Some(visc) = &options.viscosity {
        visc.add_to(state, pairs, material, work, rates);
    }
    if options.density != DensityForm::Continuity {
        rates.drho.iter_mut().for_each(|r| *r = 0.0);
    }
    if options.evolve_smoothing_length {
        smoothing_length_rate(state, pairs, work, rates);
    }
    Ok(())
}

/// Eq. (28): `dh_i/dt = -(h_i / rho_i) sum_j m_j (v_i - v_j) dW_ij/dx_i`.
fn smoothing_length_rate(state: &Particles, pairs: &PairList, work: &Workspace, rates: &mut Rates) {
    for (k, (&a, &b)) in pairs.i.iter().zip(&pairs.j).enumerate() {
        let (i, j) = (a as usize, b as usize);
        let dvw = (state.v[i] - state.v[j]) * work.dw[k];
        rates.dh[i] += state.m[j] * dvw;
        rates.dh[j] += state.m[i] * dvw;
    }
    for i in 0..state.len() {
        rates.dh[i] *= -state.h[i] / state.rho[i];
    }
}

/// Refuse a CSPM-type denominator that has (nearly) vanished.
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
        let mut pairs = PairList::default();
        NeighborSearch::new(SearchMethod::Sorted).find(&s.x, &s.h, &mut pairs);
        let mut work = Workspace::default();
        let mut rates = Rates::default();
        let inputs = RateInputs {
            pairs: &pairs,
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
