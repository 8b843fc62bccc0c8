//! What the study finds, typed: computed by [`super::evaluate`], formatted by
//! [`super::render`].

use super::comparison::Comparison;
use super::findings::Findings;
use super::intro::Setup;
use super::profiles::Profiles;
use super::refinement::RefinementResult;
use super::sensitivity::Sensitivity;
use super::steps::StepSweep;
use crate::verify::studies::coverage::Coverage;

/// Every section's results, in the report's order.
pub struct Results {
    /// The paper's tube and its exact solution, as the introduction describes them.
    pub(super) setup: Setup,
    /// The net end force over the run, `(p_L - p_R) t_end`: what a non-conservative form
    /// gains when its free end particles stay put like walls.
    pub(super) walls_momentum: f64,
    /// Which of the catalog's variants the comparison ran.
    pub(super) coverage: Coverage,
    /// Every variant at the paper's step and N.
    pub(super) comparison: Comparison,
    /// Figures 7-10.
    pub(super) profiles: Profiles,
    /// The `h` sensitivity (when it has variants).
    pub(super) h_sensitivity: Option<Sensitivity>,
    /// The `eta` sensitivity (when it has variants and values).
    pub(super) eta_sensitivity: Option<Sensitivity>,
    /// The refinement `N = 400 k` (when it has variants).
    pub(super) refinement: Option<RefinementResult>,
    /// The long refinement (when it has variants).
    pub(super) long_refinement: Option<RefinementResult>,
    /// The step sweep (with at least two variants).
    pub(super) steps: Option<StepSweep>,
    /// What the numbers say about the paper's GSPM.
    pub(super) findings: Findings,
}
