//! The extension point: a [`ParticleMethod`] turns a state into rates. The built-in schemes
//! implement it through [`Method`]; a method of your own implements it on a type of its
//! own and runs through the same integrator, runs and measurements (see the README's "Adding a
//! method" and `tests/integration/toy_method.rs`).

use super::cost::PairCost;
use super::evaluate::{RateInputs, evaluate};
use super::options::{DensityForm, Method};
use super::workspace::{Rates, Workspace};
use crate::failure::SimulationFailure;
use crate::neighbors::SupportRule;
use crate::particles::Particles;

/// A particle method: everything the integrator needs to advance a state with it.
pub trait ParticleMethod: Send + Sync {
    /// The name reports print (for the built-in methods, the canonical variant name).
    fn name(&self) -> String;

    /// Whether `rho` is integrated from `drho/dt` (a continuity equation). If not, the method
    /// recomputes `state.rho` (and `p`, `c` through the material) inside [`Self::evaluate`], and
    /// the integrator leaves `rho` alone.
    fn integrates_density(&self) -> bool;

    /// Write the rates of `state` into `rates` (each of `drho`, `dv`, `de`, `dh` sized to the
    /// particles). `work` is scratch that persists between calls (the built-in methods keep
    /// their per-pair arrays there; a method of its own may ignore it).
    fn evaluate(
        &self,
        state: &mut Particles,
        inputs: RateInputs<'_>,
        work: &mut Workspace,
        rates: &mut Rates,
    ) -> Result<(), SimulationFailure>;

    /// The arithmetic counted per pair interaction, if it has been counted.
    fn pair_cost(&self) -> Option<PairCost> {
        None
    }

    /// Set the fields this method adds to a scene's initial state before the first step (a
    /// viscosity switch's `alpha`, an adaptive smoothing length). The default leaves it alone.
    fn initialise(&self, _state: &mut Particles) {}

    /// Which pairs the rate evaluation needs from the search (the mean-length rule unless
    /// the kernel is evaluated at each particle's own length).
    fn support_rule(&self) -> SupportRule {
        SupportRule::Mean
    }
}

impl ParticleMethod for Method {
    fn name(&self) -> String {
        self.to_string()
    }

    fn integrates_density(&self) -> bool {
        self.density == DensityForm::Continuity
    }

    fn evaluate(
        &self,
        state: &mut Particles,
        inputs: RateInputs<'_>,
        work: &mut Workspace,
        rates: &mut Rates,
    ) -> Result<(), SimulationFailure> {
        evaluate(self, state, inputs, work, rates)
    }

    fn pair_cost(&self) -> Option<PairCost> {
        Some(Method::pair_cost(self))
    }

    fn initialise(&self, state: &mut Particles) {
        if let (Some(_), Some(visc)) = (self.active_switch(), &self.viscosity) {
            state.alpha.iter_mut().for_each(|a| *a = visc.alpha);
        }
        if let Some(adaptive) = self.active_adaptive_h() {
            adaptive.initialise(state);
        }
    }

    fn support_rule(&self) -> SupportRule {
        self.active_adaptive_h()
            .map_or(SupportRule::Mean, |a| a.support())
    }
}
