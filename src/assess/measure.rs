//! The measurements of an assessed state, through the code `gspm run` measures its own
//! states with: [`crate::problems::riemann_tube::case::measured`] for the Riemann tubes,
//! [`crate::problems::tnt_slab::case::measured`] for the TNT slab, and
//! [`crate::problems::discontinuous_function::FunctionResult::errors`] for the function scene.
//! Mass, momentum and energy, where the state has masses, are compared with the scene's initial
//! state by [`crate::run::output::budget_summaries`] over the two levels known (`t = 0` and
//! the state's `t`).

use super::assessed::{Assessed, Samples};
use super::regions::{RegionSplit, split};
use super::scene::Target;
use crate::integrator::Budget;
use crate::measure::norms::ErrorNorms;
use crate::methods::operators::Estimate;
use crate::particles::Particles;
use crate::problems::discontinuous_function::{FunctionResult, FunctionScene, case as function};
use crate::problems::riemann_tube::Layout;
use crate::problems::riemann_tube::case as riemann;
use crate::problems::tnt_slab::case as tnt;
use crate::run::output::budget_summaries;
use crate::run::summary::{ConservationSummary, EnergySummary};
use std::collections::BTreeMap;

/// What is measured on one state.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// Errors per quantity (the keys of `gspm run`'s `errors`).
    pub errors: BTreeMap<String, ErrorNorms>,
    /// The `details` block (window or regions, and `metrics`).
    pub details: serde_json::Value,
    /// Total energy at `t = 0` and at `t`, where the state has masses.
    pub energy: Option<EnergySummary>,
    /// Mass and momentum against `t = 0`, where the state has masses.
    pub conservation: Option<ConservationSummary>,
    /// The errors that could not be measured, with why (as `gspm run`'s `unmeasured`).
    pub unmeasured: BTreeMap<String, String>,
    /// Why mass, momentum and energy are not reported, where they are not.
    pub no_budget: Option<&'static str>,
    /// The L1 split by region, for a Riemann tube.
    pub regions: Option<RegionSplit>,
}

/// Why a state without masses has no budgets.
pub const NO_MASSES: &str = "No masses were given: mass, momentum and energy are not reported.";
/// Why a state on an external tube has no budgets.
pub const NO_INITIAL_STATE: &str = "The state is compared on its own extent, not on a layout     of the harness: its initial particles are not known, so mass, momentum and energy are not     reported.";

/// Measure `state` on `target` at `t`; `has_mass` says whether its masses were given.
pub fn measure(target: &Target, t: f64, state: &Assessed, has_mass: bool) -> Measured {
    match (target, state) {
        (Target::Function(scene), Assessed::Samples(s)) => {
            let result = function_result(scene, s);
            let mut details = function::details(scene);
            details["region_coverage"] =
                serde_json::json!({"interior": result.interior_coverage(scene.field)});
            Measured {
                errors: function::error_keys(&result.errors(scene.field)),
                details,
                energy: None,
                conservation: None,
                unmeasured: result.unmeasured_errors(scene.field),
                no_budget: Some(NO_MASSES),
                regions: None,
            }
        }
        (_, Assessed::Particles(p)) => particle_measures(target, t, p, has_mass),
        _ => unreachable!("the state is read for its scene"),
    }
}

fn particle_measures(target: &Target, t: f64, p: &Particles, has_mass: bool) -> Measured {
    let (errors, details, initial, unmeasured) = match target {
        Target::Riemann(scene, exact) => {
            let (errors, details) = riemann::measured(scene, exact, Some(p), t);
            let unmeasured = riemann::unmeasured_errors(scene, t, &errors);
            let external = matches!(scene.layout, Layout::External { .. });
            (
                errors,
                details,
                (!external).then(|| scene.particles()),
                unmeasured,
            )
        }
        Target::Tnt(scene, reference) => {
            let mut details = tnt::scene_details(scene, reference);
            let errors = tnt::measured(scene, reference, p, t, &mut details);
            let unmeasured = tnt::unmeasured_errors(&errors);
            (errors, details, Some(scene.particles()), unmeasured)
        }
        Target::Function(_) => unreachable!("a function scene has samples"),
    };
    let (energy, conservation, no_budget) = match (has_mass, initial) {
        (false, _) => (None, None, Some(NO_MASSES)),
        (true, None) => (None, None, Some(NO_INITIAL_STATE)),
        (true, Some(initial)) => {
            let (energy, conservation) =
                budget_summaries(&[Budget::of(&initial, 0.0), Budget::of(p, t)], Some(p));
            (energy, conservation, None)
        }
    };
    Measured {
        errors,
        details,
        energy,
        conservation,
        unmeasured,
        no_budget,
        regions: split(target, t, p),
    }
}

/// The samples as the function scene's result: the scene's volumes `dx` and `h = h_ratio dx`,
/// the exact field at the samples' positions.
fn function_result(scene: &FunctionScene, s: &Samples) -> FunctionResult {
    let dx = scene.dx();
    FunctionResult {
        volume: vec![dx; s.x.len()],
        estimate: Estimate {
            f: s.f.clone(),
            fx: s.fx.clone(),
        },
        f_exact: s.x.iter().map(|&x| scene.field.value(x)).collect(),
        fx_exact: s.x.iter().map(|&x| scene.field.derivative(x)).collect(),
        x: s.x.clone(),
        dx,
        h: scene.h_ratio * dx,
        pairs: 0,
    }
}
