//! The study's parameters: the Toro tests and resolutions, the methods refined, the rule that
//! picks the best SPH and GSPH forms on the shock tube, the steps and the convergence
//! threshold.

use crate::methods::Method;
use crate::verify::studies::step_divisors::StepDivisors;
use serde::Deserialize;

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Toro's tests (1-5) refined.
    pub tests: Vec<usize>,
    /// Particles per unit length, coarse to fine (`gspm run toro-N --particles P`).
    pub per_unit: Vec<usize>,
    /// Methods refined whatever the rule picks (the paper's SPH and GSPM).
    pub methods: Vec<Method>,
    /// The families whose best form is refined, each picked on the shock tube by the rule of
    /// [`super::selection`].
    pub families: Vec<Family>,
    /// The shock tube's refinement factor `k` (`N = 400 k`) at which the rule compares the
    /// candidates: the finest of the shock-tube study's refinement.
    pub selection_factor: usize,
    /// Variants run at the scene's step divided by a factor, on the shock tube and on every
    /// Toro test at every resolution (the stability and shock-tube studies' factors).
    pub step_divisors: StepDivisors,
    /// The verdict "L1 converges" holds when the whole 95 % interval of the observed order is
    /// at or above this order.
    pub converges_at_least: f64,
    /// Fewest refinements (halvings of dx) a fit must span to establish the verdict.
    pub min_refinements: usize,
    /// A finished run whose `TV(rho)/TV(rho_exact) - 1` exceeds this is oscillatory (the
    /// stability study's limit).
    pub tv_limit: f64,
    /// The `eta` values swept on every test for each of [`Params::eta_variants`] (the
    /// shock-tube study's eta table's values, the catalog's own among them): the check of a
    /// choice made on the shock tube on a second problem ([`super::eta`]).
    pub eta_values: Vec<f64>,
    /// The adaptive-h variants whose `eta` is checked (none: no sweep).
    pub eta_variants: Vec<Method>,
    /// The resolutions of the eta sweep, particles per unit length, coarse to fine.
    pub eta_per_unit: Vec<usize>,
    /// The smoothing lengths `h/dx` swept on every test for each of
    /// [`Params::h_ratio_variants`]: the Toro scene's own 1.5 and [`Params::h_ratio_choice`]
    /// among them ([`super::setting::Setting::HOverDx`]).
    pub h_ratio_values: Vec<f64>,
    /// The `h/dx` under test: a choice made on another problem (the TNT candidate's
    /// `h0 = 2 dx`, chosen on the TNT slab), checked here on a second one. Needed with
    /// [`Params::h_ratio_variants`].
    pub h_ratio_choice: Option<f64>,
    /// The fixed-h variants whose `h/dx` is checked (none: no sweep).
    pub h_ratio_variants: Vec<Method>,
    /// The resolutions of the h/dx sweep, particles per unit length, coarse to fine.
    pub h_ratio_per_unit: Vec<usize>,
}

/// One family of variants and the form the catalog refines as its best.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Family {
    /// Its name in the report (`SPH`, `GSPH`).
    pub name: String,
    /// The forms the rule compares.
    pub candidates: Vec<Method>,
    /// The form refined on Toro's tests as the family's best: it must be the rule's pick, or
    /// the study's selection check fails.
    pub refined: Method,
}

impl Params {
    /// Every method refined: [`Params::methods`], then each family's refined form, each once.
    pub fn refined_methods(&self) -> Vec<Method> {
        let mut all: Vec<Method> = Vec::new();
        for m in self
            .methods
            .iter()
            .chain(self.families.iter().map(|f| &f.refined))
        {
            if !all.contains(m) {
                all.push(*m);
            }
        }
        all
    }
}

impl Default for Params {
    fn default() -> Self {
        use crate::methods::Scheme;
        Self {
            tests: vec![1, 2, 3, 4, 5],
            per_unit: vec![100, 200, 400],
            methods: vec![Method::paper(Scheme::Sph), Method::paper(Scheme::Gspm)],
            families: vec![],
            selection_factor: 16,
            step_divisors: StepDivisors::default(),
            converges_at_least: 0.0,
            min_refinements: 2,
            tv_limit: 0.25,
            eta_values: vec![],
            eta_variants: vec![],
            eta_per_unit: vec![],
            h_ratio_values: vec![],
            h_ratio_choice: None,
            h_ratio_variants: vec![],
            h_ratio_per_unit: vec![],
        }
    }
}
