//! Every section's results, typed, as `evaluate` computes them.

use super::comparison::MainComparison;
use super::energy::Energy;
use super::fluctuation::FluctuationOverTime;
use super::particle_number::ParticleNumber;
use super::profiles::Profile;
use super::sensitivity::SensitivityRun;
use super::setting::Setting;
use super::setup::Setup;

/// Every section's results.
#[derive(Debug, Clone)]
pub(super) struct Sections {
    /// The main scene and its exact C-J state.
    pub(super) set: Setting,
    /// The setup's figures and the methods covered.
    pub(super) setup: Setup,
    /// The main comparison.
    pub(super) main: MainComparison,
    /// The GSPM forms' fluctuation over SPH's over time, with a form beside SPH.
    pub(super) fluctuation: Option<FluctuationOverTime>,
    /// Figures 12-13.
    pub(super) profiles: Vec<Profile>,
    /// Figure 14 and where the energy goes.
    pub(super) energy: Energy,
    /// The particle-number study (figures 15-18, orders, the four properties).
    pub(super) particle_number: ParticleNumber,
    /// The burn-model sensitivity runs.
    pub(super) sensitivity: Vec<SensitivityRun>,
}
