//! The typed vocabulary of the built-in methods: a [`Scheme`] and its options.
//!
//! A [`Method`] value *is* a method: [`super::grammar`] gives it a name that
//! round-trips (`gspm-conservative-muscl+summation`), [`super::registry`] lists the named
//! variants the studies use.

use super::conductivity::ArtificialConductivity;
use super::cost::PairCost;
use super::grad_h::AdaptiveSmoothing;
use super::switch::ViscositySwitch;
use super::viscosity::ArtificialViscosity;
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
    /// Inutsuka's Godunov SPH (2002): a Riemann problem per pair, SPH-type exchange through
    /// its `p*` and `v*` (`gsph.rs`).
    Gsph,
}

impl Scheme {
    /// Every scheme, in the paper's order (derived from the enum: a new scheme is listed
    /// without editing a list).
    pub fn all() -> impl Iterator<Item = Scheme> {
        <Scheme as clap::ValueEnum>::value_variants()
            .iter()
            .copied()
    }

    /// The arithmetic counted per pair interaction of one rate evaluation.
    pub fn pair_cost(self) -> PairCost {
        match self {
            Scheme::Sph => super::sph::PAIR_COST,
            Scheme::Cspm => super::cspm::PAIR_COST,
            Scheme::Gspm => super::gspm::PAIR_COST,
            Scheme::Gsph => super::gsph::PAIR_COST,
        }
    }

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Sph => "sph",
            Scheme::Cspm => "cspm",
            Scheme::Gspm => "gspm",
            Scheme::Gsph => "gsph",
        }
    }

    /// The paper's three schemes (the studies of its static operators cover these).
    pub const PAPER: [Scheme; 3] = [Scheme::Sph, Scheme::Cspm, Scheme::Gspm];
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

/// Which Riemann solver GSPH uses at each pair's interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum RiemannSolver {
    /// The exact solver (Toro ch. 4; Inutsuka 2002).
    #[default]
    Exact,
    /// HLLC's star state (Toro ch. 10; Puri & Ramachandran 2014).
    Hllc,
}

/// How GSPH interpolates the specific volume between a pair (Inutsuka's `V_ij^2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum GsphVolume {
    /// `V_ij^2 = 1/rho^2` of each particle (Inutsuka's delta interpolation).
    #[default]
    Point,
    /// Linear interpolation of `1/rho` between the pair (Inutsuka 2002, eqs 55-57).
    Linear,
}

/// A built-in method: a [`Scheme`] and everything else it needs to know besides the state.
///
/// Serialised as its fields (`summary.json`'s `options`); deserialised from its name (the
/// catalog and scene files), see [`super::grammar`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String")]
pub struct Method {
    /// The scheme.
    pub scheme: Scheme,
    /// Density form.
    pub density: DensityForm,
    /// Artificial viscosity, if any.
    pub viscosity: Option<ArtificialViscosity>,
    /// GSPM variant (ignored by SPH and CSPM).
    pub gspm_form: GspmForm,
    /// GSPM and GSPH interface-state reconstruction (ignored by SPH and CSPM): for GSPH,
    /// [`Reconstruction::Linear`] is Inutsuka's second-order interpolation.
    pub reconstruction: Reconstruction,
    /// GSPH's Riemann solver (ignored by the other schemes).
    pub riemann: RiemannSolver,
    /// GSPH's specific-volume interpolation (ignored by the other schemes).
    pub volume: GsphVolume,
    /// Keep the `v* dt` displacement of the interface in eq. (18) (the paper's form); without
    /// it the interface sits at the volume-weighted point between the particles.
    pub interface_motion: bool,
    /// Evolve `h` by eq. (28) (overridden by [`Self::adaptive_h`]).
    pub evolve_smoothing_length: bool,
    /// Artificial conductivity (Price 2008), SPH only.
    pub conductivity: Option<ArtificialConductivity>,
    /// A viscosity switch: a per-particle `alpha_i` integrated in time (Morris & Monaghan
    /// 1997), SPH with viscosity only.
    pub switch: Option<ViscositySwitch>,
    /// Adaptive smoothing length `rho_i h_i = eta m_i` solved with the summation density: for
    /// SPH (with summation density) with the grad-h terms of the momentum and energy equations
    /// (Springel & Hernquist 2002; Price 2012); for GSPH in Inutsuka's variable-h form (2002:
    /// the same eqs 52-60, each kernel at its particle's own `h`, no grad-h terms).
    pub adaptive_h: Option<AdaptiveSmoothing>,
}

impl Method {
    /// The paper's form of each scheme: SPH as in Liu & Liu's book (summation density,
    /// Monaghan viscosity); CSPM eqs 11-13 without viscosity; GSPM eqs 18-23 (continuity
    /// density eq. 21, no viscosity: the acoustic Riemann solver provides the dissipation).
    /// GSPH's base form is Inutsuka's first-order one: summation density, the exact solver,
    /// the point form of `V_ij^2`, no viscosity.
    pub fn paper(scheme: Scheme) -> Self {
        let base = Self {
            scheme,
            density: DensityForm::Continuity,
            viscosity: None,
            gspm_form: GspmForm::Paper,
            reconstruction: Reconstruction::Constant,
            riemann: RiemannSolver::Exact,
            volume: GsphVolume::Point,
            interface_motion: true,
            evolve_smoothing_length: false,
            conductivity: None,
            switch: None,
            adaptive_h: None,
        };
        match scheme {
            Scheme::Sph => Self {
                density: DensityForm::Summation,
                viscosity: Some(ArtificialViscosity::default()),
                ..base
            },
            Scheme::Gsph => Self {
                density: DensityForm::Summation,
                ..base
            },
            Scheme::Cspm | Scheme::Gspm => base,
        }
    }

    /// Why this combination of options cannot run, if it cannot (options that the name
    /// grammar refuses but flags can still set).
    pub fn unsupported(&self) -> Option<String> {
        (self.scheme == Scheme::Gsph && self.density != DensityForm::Summation).then(|| {
            "gsph sums its density (Inutsuka's eq. 52); --density summation is its only form"
                .to_string()
        })
    }
}

impl Method {
    /// The viscosity switch, where it applies (SPH with viscosity).
    pub fn active_switch(&self) -> Option<&ViscositySwitch> {
        self.switch
            .as_ref()
            .filter(|_| self.scheme == Scheme::Sph && self.viscosity.is_some())
    }

    /// The artificial conductivity, where it applies (SPH).
    pub fn active_conductivity(&self) -> Option<&ArtificialConductivity> {
        self.conductivity
            .as_ref()
            .filter(|_| self.scheme == Scheme::Sph)
    }

    /// The arithmetic counted per pair interaction: the scheme's and its options'.
    pub fn pair_cost(&self) -> PairCost {
        let mut cost = self.scheme.pair_cost();
        if self.active_switch().is_some() {
            cost = cost + super::switch::PAIR_COST;
        }
        if self.active_conductivity().is_some() {
            cost = cost + super::conductivity::PAIR_COST;
        }
        if self.active_adaptive_h().is_some() {
            cost = cost
                + match self.scheme {
                    Scheme::Gsph => super::gsph::ADAPTIVE_PAIR_COST,
                    _ => super::grad_h::PAIR_COST,
                };
        }
        cost
    }

    /// The adaptive smoothing length, where it applies (SPH with summation density, and GSPH,
    /// which always sums its density).
    pub fn active_adaptive_h(&self) -> Option<&AdaptiveSmoothing> {
        self.adaptive_h.as_ref().filter(|_| match self.scheme {
            Scheme::Sph => self.density == DensityForm::Summation,
            Scheme::Gsph => true,
            Scheme::Cspm | Scheme::Gspm => false,
        })
    }
}
