//! The function-approximation scene of section 5.1: a fixed field on `[-1, 1]`, no time.
//!
//! Default field: the discontinuous function of eq. (24), `f = x^2` on `[-1, 0.5]` and
//! `f = -0.5 - x^2` on `(0.5, 1]`, with derivative eq. (25) (`2x`, then `-2x`; the jump at
//! `x = 0.5` has no derivative, and eq. 25 is compared away from it as the paper does).
//! `N` particles sit at the centres of `N` equal cells (`dx = 2/N`, 40 particles give the
//! paper's `dx = 0.05`), each with volume `dx` (`m = dx`, `rho = 1`).
//!
//! The paper gives no smoothing length for this test. Default: `h = 1.5 dx`, the ratio the
//! paper states for its TNT scene (support `2h = 3 dx`, three neighbours each side); the
//! report shows the sensitivity to `h/dx`.
//!
//! A smooth field `sin(pi x)` is offered beside it for convergence studies.

pub mod case;

use crate::measure::coverage::RegionCoverage;
use crate::measure::norms::{ErrorNorms, error_norms};
use crate::methods::Scheme;
use crate::methods::operators::{Estimate, VanishingDenominator, estimate};
use crate::neighbors::{NeighborSearch, PairList, SearchMethod};
use serde::{Deserialize, Serialize};

/// The interval `[a, b]` the particles fill.
pub const DOMAIN: (f64, f64) = (-1.0, 1.0);
/// Position of the jump in eq. (24).
pub const JUMP: f64 = 0.5;
/// The default number of particles (the paper's `dx = 0.05`).
pub const DEFAULT_PARTICLES: usize = 40;
/// The default `h / dx`.
pub const DEFAULT_H_RATIO: f64 = 1.5;

/// The field sampled by the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Field {
    /// Eq. (24): `x^2`, then `-0.5 - x^2` beyond `x = 0.5`.
    #[default]
    Discontinuous,
    /// `sin(pi x)`: smooth, for observed orders.
    Sine,
}

impl Field {
    /// Exact `f(x)`.
    pub fn value(self, x: f64) -> f64 {
        match self {
            Field::Discontinuous if x <= JUMP => x * x,
            Field::Discontinuous => -0.5 - x * x,
            Field::Sine => (std::f64::consts::PI * x).sin(),
        }
    }

    /// Exact `df/dx` (eq. 25 for the discontinuous field).
    pub fn derivative(self, x: f64) -> f64 {
        match self {
            Field::Discontinuous if x <= JUMP => 2.0 * x,
            Field::Discontinuous => -2.0 * x,
            Field::Sine => std::f64::consts::PI * (std::f64::consts::PI * x).cos(),
        }
    }
}

/// Parameters of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunctionScene {
    /// Field to sample.
    pub field: Field,
    /// Number of particles on `[-1, 1]`.
    pub particles: usize,
    /// Smoothing length over particle spacing.
    pub h_ratio: f64,
}

impl Default for FunctionScene {
    fn default() -> Self {
        Self {
            field: Field::Discontinuous,
            particles: DEFAULT_PARTICLES,
            h_ratio: DEFAULT_H_RATIO,
        }
    }
}

/// Estimated and exact values at the particles.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionResult {
    /// Particle positions.
    pub x: Vec<f64>,
    /// Particle volumes.
    pub volume: Vec<f64>,
    /// The estimates.
    pub estimate: Estimate,
    /// Exact `f` at the particles.
    pub f_exact: Vec<f64>,
    /// Exact `df/dx` at the particles.
    pub fx_exact: Vec<f64>,
    /// Particle spacing.
    pub dx: f64,
    /// Smoothing length.
    pub h: f64,
    /// Interacting pairs of the estimate.
    pub pairs: usize,
}

/// Errors of `f` and `df/dx` over one region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegionErrors {
    /// Norms of the value.
    pub f: ErrorNorms,
    /// Norms of the derivative.
    pub fx: ErrorNorms,
}

/// Errors overall, at the boundaries and at the jump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FunctionErrors {
    /// Over all particles.
    pub overall: RegionErrors,
    /// Over the two particles nearest each end of the domain (four in all).
    pub boundary: RegionErrors,
    /// Over the particles within `2 h0` of the jump (none for a smooth field; `h0` nominal).
    pub jump: Option<RegionErrors>,
    /// Over the particles farther than `2 h0` from both ends and from the jump.
    pub interior: RegionErrors,
}

impl FunctionScene {
    /// Particle spacing `(b - a) / N` on [`DOMAIN`] (`2 / N`).
    pub fn dx(&self) -> f64 {
        (DOMAIN.1 - DOMAIN.0) / self.particles as f64
    }

    /// Estimate the field with `scheme`.
    pub fn run(&self, scheme: Scheme) -> Result<FunctionResult, VanishingDenominator> {
        let n = self.particles;
        let dx = self.dx();
        let h = self.h_ratio * dx;
        let x: Vec<f64> = (0..n).map(|k| DOMAIN.0 + (k as f64 + 0.5) * dx).collect();
        let volume = vec![dx; n];
        let hs = vec![h; n];
        let f: Vec<f64> = x.iter().map(|&x| self.field.value(x)).collect();
        let mut pairs = PairList::default();
        NeighborSearch::new(SearchMethod::Sorted).find(&x, &hs, &mut pairs);
        let estimate = estimate(scheme, &x, &volume, &hs, &f, &pairs)?;
        let fx_exact = x.iter().map(|&x| self.field.derivative(x)).collect();
        Ok(FunctionResult {
            estimate,
            f_exact: f,
            fx_exact,
            volume,
            x,
            dx,
            h,
            pairs: pairs.len(),
        })
    }
}

impl FunctionResult {
    /// The scene's nominal smoothing length `h0 = 1.5 dx` ([`DEFAULT_H_RATIO`]), which fixes
    /// the jump and interior regions: the estimate's own `h` ([`Self::h`], `--h-ratio`)
    /// never enters them (issue 27).
    pub fn nominal_h(&self) -> f64 {
        DEFAULT_H_RATIO * self.dx
    }

    /// Whether particle `i` lies within `2h` of the jump (never, for a smooth field).
    fn near_jump_for(&self, h: f64, field: Field, i: usize) -> bool {
        field == Field::Discontinuous && (self.x[i] - JUMP).abs() < 2.0 * h
    }

    /// Whether particle `i` lies within `2 h0` of the jump (the nominal `h0`).
    fn near_jump(&self, field: Field, i: usize) -> bool {
        self.near_jump_for(self.nominal_h(), field, i)
    }

    /// Whether particle `i` is farther than `2h` from both ends and from the jump.
    fn interior_for(&self, h: f64, field: Field, i: usize) -> bool {
        let support = 2.0 * h;
        let near_end = self.x[i] + 1.0 < support || 1.0 - self.x[i] < support;
        !self.near_jump_for(h, field, i) && !near_end
    }

    /// Whether particle `i` is farther than `2 h0` (the nominal `h0`) from both ends and
    /// from the jump.
    fn interior(&self, field: Field, i: usize) -> bool {
        self.interior_for(self.nominal_h(), field, i)
    }

    /// The interior region against the one the estimate's own `h` would leave
    /// ([`RegionCoverage`]; the jump region grows with `h` and is not reported).
    pub fn interior_coverage(&self, field: Field) -> RegionCoverage {
        let h = vec![self.h; self.x.len()];
        RegionCoverage::count(INTERIOR_REGION, self.nominal_h(), &h, |h, i| {
            self.interior_for(h, field, i)
        })
    }

    /// The error keys (`f.jump`, ...) whose region holds no particle (their norms in
    /// [`FunctionResult::errors`] are NaN), each with the region in words.
    pub fn empty_regions(&self, field: Field) -> Vec<(&'static str, &'static str)> {
        let n = self.x.len();
        let mut empty = Vec::new();
        if field == Field::Discontinuous && !(0..n).any(|i| self.near_jump(field, i)) {
            empty.extend([("f.jump", JUMP_REGION), ("fx.jump", JUMP_REGION)]);
        }
        if !(0..n).any(|i| self.interior(field, i)) {
            empty.extend([
                ("f.interior", INTERIOR_REGION),
                ("fx.interior", INTERIOR_REGION),
            ]);
        }
        empty
    }

    /// [`Self::empty_regions`] as `summary.json`'s `unmeasured`: each key with why.
    pub fn unmeasured_errors(&self, field: Field) -> std::collections::BTreeMap<String, String> {
        self.empty_regions(field)
            .into_iter()
            .map(|(key, region)| (key.to_string(), format!("no particle lies {region}")))
            .collect()
    }

    /// Errors over the regions the paper discusses.
    pub fn errors(&self, field: Field) -> FunctionErrors {
        let n = self.x.len();
        let region = |sel: &dyn Fn(usize) -> bool| RegionErrors {
            f: error_norms(&self.estimate.f, &self.f_exact, &self.volume, sel).unwrap_or(NAN_NORMS),
            fx: error_norms(&self.estimate.fx, &self.fx_exact, &self.volume, sel)
                .unwrap_or(NAN_NORMS),
        };
        FunctionErrors {
            overall: region(&|_| true),
            boundary: region(&|i| i < 2 || i + 2 >= n),
            jump: (field == Field::Discontinuous).then(|| region(&|i| self.near_jump(field, i))),
            interior: region(&|i| self.interior(field, i)),
        }
    }
}

/// The jump region, as the summary names it.
pub const JUMP_REGION: &str =
    "within 2 h0 of the jump at x = 0.5 (h0 = 1.5 dx, the scene's nominal smoothing length)";
/// The interior region, as the summary names it.
pub const INTERIOR_REGION: &str = "farther than 2 h0 from both ends and from the jump (h0 = 1.5 dx, the scene's nominal smoothing length)";

const NAN_NORMS: ErrorNorms = ErrorNorms {
    l1: f64::NAN,
    linf: f64::NAN,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_layout() {
        let scene = FunctionScene::default();
        let r = scene.run(Scheme::Sph).unwrap();
        assert_eq!(r.x.len(), 40);
        assert!((r.dx - 0.05).abs() < 1e-15);
        assert!((r.x[0] + 0.975).abs() < 1e-12 && (r.x[39] - 0.975).abs() < 1e-12);
        assert!(
            r.x.iter().all(|&x| (x - JUMP).abs() > 1e-3),
            "no particle sits on the jump"
        );
    }

    #[test]
    fn cspm_removes_the_boundary_defect_for_the_smooth_part() {
        let scene = FunctionScene::default();
        let sph = scene.run(Scheme::Sph).unwrap().errors(scene.field);
        let cspm = scene.run(Scheme::Cspm).unwrap().errors(scene.field);
        assert!(cspm.boundary.f.linf < 0.2 * sph.boundary.f.linf);
        assert!(cspm.boundary.fx.linf < 0.2 * sph.boundary.fx.linf);
    }

    #[test]
    fn smooth_field_errors_shrink_under_refinement() {
        let err = |n| {
            let scene = FunctionScene {
                field: Field::Sine,
                particles: n,
                h_ratio: 1.5,
            };
            scene
                .run(Scheme::Cspm)
                .unwrap()
                .errors(Field::Sine)
                .overall
                .fx
                .l1
        };
        assert!(err(160) < 0.3 * err(40));
    }
}
