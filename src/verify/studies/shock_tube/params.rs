//! The study's parameters: the variants, the refinement levels, the `h` and `eta`
//! sensitivity values and the step sweep.

use crate::methods::Method;
use serde::Deserialize;

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Scheme variants (names as `gspm run` writes them, e.g. `gspm-muscl`).
    pub variants: Vec<Method>,
    /// Variants of the refinement study.
    pub refinement_variants: Vec<Method>,
    /// Refinement factors `k` (`N = 400 k`).
    pub refinement: Vec<usize>,
    /// Variants of the long refinement (to N = 25 600 and beyond; none by default).
    pub long_refinement_variants: Vec<Method>,
    /// Refinement factors of the long refinement.
    pub long_refinement: Vec<usize>,
    /// Smoothing lengths of the sensitivity table (at `N = 400`).
    pub h_values: Vec<f64>,
    /// Variants of the sensitivity table.
    pub h_variants: Vec<Method>,
    /// `eta` of `rho h = eta m` for the adaptive-h sensitivity table (at `N = 400`).
    pub eta_values: Vec<f64>,
    /// Adaptive-h variants of that table.
    pub eta_variants: Vec<Method>,
    /// Variants of the step sweep: the plain form first, the forms that claim to improve on it
    /// after it (a "fix" must survive every step the first survives).
    pub step_variants: Vec<Method>,
    /// Courant numbers `C` of the step sweep (`dt = C h / c_max`, landing on `t_end`).
    pub step_cfl: Vec<f64>,
    /// Fixed steps `dt` of the step sweep.
    pub step_dt: Vec<f64>,
    /// Courant numbers `C` of the adaptive step of the sweep (`dt = C min_i h_i / (c_i +
    /// |v_i|)` before every step, as `gspm run --cfl C`).
    pub step_adaptive: Vec<f64>,
    /// Toro tests run at their base setting by the step sweep's variants.
    pub step_toro: Vec<usize>,
    /// Particles per unit length of those Toro tests.
    pub step_toro_per_unit: usize,
    /// Variants that run at the scene's step divided by a factor (the same at every N):
    /// canonical name -> factor. SPH with adaptive h resolves the left state several times
    /// finer than the paper's fixed h and is unstable at the paper's step.
    pub step_divisors: crate::verify::studies::step_divisors::StepDivisors,
}

impl Params {
    /// The factor that `variant`'s step is divided by (1 unless listed).
    pub(super) fn step_divisor(&self, variant: &Method) -> f64 {
        self.step_divisors.of(variant)
    }
}

/// The paper forms of SPH and GSPM.
fn paper_sph_and_gspm() -> Vec<Method> {
    use crate::methods::Scheme;
    vec![Method::paper(Scheme::Sph), Method::paper(Scheme::Gspm)]
}

impl Default for Params {
    fn default() -> Self {
        Self {
            variants: paper_sph_and_gspm(),
            refinement_variants: paper_sph_and_gspm(),
            refinement: vec![1, 2, 4, 8, 16],
            long_refinement_variants: vec![],
            long_refinement: vec![],
            h_values: vec![0.0075, 0.01, 0.015, 0.02, 0.03],
            h_variants: paper_sph_and_gspm(),
            step_variants: vec![],
            step_cfl: vec![],
            step_dt: vec![],
            step_adaptive: vec![],
            step_toro: vec![],
            step_toro_per_unit: 100,
            step_divisors: Default::default(),
            eta_values: vec![],
            eta_variants: vec![],
        }
    }
}
