//! The study's parameters, the candidate schemes of the four properties, and their checks
//! (made once, when the catalog loads).

use crate::material::{BurnModel, BurnModelName};
use crate::methods::registry::{self, names};
use crate::methods::{Method, MethodName, UnknownMethod, parse_method};
use crate::problems::Problem;
use crate::problems::tnt_slab::TntSlab;
use crate::report::round6;
use crate::verify::studies::StudyError;
use crate::verify::studies::tnt_properties::Targets;
use serde::Deserialize;

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Particles of the main comparison (the paper's 1000).
    pub particles: usize,
    /// End time (s).
    pub t_end: f64,
    /// Profile snapshot times (s), figures 12-13; the last one is the "late" time of the
    /// metrics.
    pub snapshots: Vec<f64>,
    /// Variants of the main comparison: `sph`, `cspm`, `gspm`, `gspm-conservative`.
    pub variants: Vec<MethodName>,
    /// Particle counts of the particle-number study.
    pub refinement: Vec<usize>,
    /// Variants of the particle-number study (figures 15-18 are drawn for the first).
    pub refinement_variants: Vec<MethodName>,
    /// Particle counts of the order study of the other variants.
    pub order_refinement: Vec<usize>,
    /// Variants whose L1 orders are measured on `order_refinement` (besides
    /// `refinement_variants` on `refinement`).
    pub order_variants: Vec<MethodName>,
    /// Times of the peak histories (s), figures 15-18.
    pub peak_times: Vec<f64>,
    /// Particles of the burn-model sensitivity runs (0: none).
    pub sensitivity_particles: usize,
    /// Burn ramp widths (in dx) of the sensitivity runs.
    pub sensitivity_burn_cells: Vec<f64>,
    /// `h0 / dx` of the sensitivity runs.
    pub sensitivity_h_ratios: Vec<f64>,
    /// Times (s) at which the main comparison's fluctuations are compared (empty: the
    /// snapshot times): the fluctuation claims hold over these, not at one snapshot.
    pub fluctuation_times: Vec<f64>,
    /// Candidate schemes for the four properties: a method with one scene setting (h0/dx, burn)
    /// at every N, run on `candidate_refinement`.
    pub candidates: Vec<Candidate>,
    /// Particle counts of the candidates.
    pub candidate_refinement: Vec<usize>,
    /// The thresholds of the four properties.
    pub targets: Targets,
}

/// A candidate scheme: a method and the scene settings it runs with, the same at every N.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// Its key in metrics and tables (no dots).
    pub name: String,
    /// The method.
    pub variant: MethodName,
    /// `h0 / dx` at N = [`H_REFERENCE_PARTICLES`] (default: the scene's).
    #[serde(default)]
    pub h_ratio: Option<f64>,
    /// `h0/dx` grows as `(N / H_REFERENCE_PARTICLES)^h_exponent` (0: fixed `h0/dx`).
    #[serde(default)]
    pub h_exponent: f64,
    /// The burn model (the beta burn completes at this JWL set's C-J volume).
    #[serde(default)]
    pub burn_model: BurnModelName,
    /// Burn ramp width in dx (default: the scene's).
    #[serde(default)]
    pub burn_cells: Option<f64>,
    /// Its particle counts (default: the study's `candidate_refinement`).
    #[serde(default)]
    pub refinement: Option<Vec<usize>>,
}

/// The particle count at which a candidate's `h_ratio` applies as given.
pub const H_REFERENCE_PARTICLES: f64 = 1000.0;

impl Candidate {
    /// Its particle counts.
    pub(super) fn ns<'a>(&'a self, p: &'a Params) -> &'a [usize] {
        self.refinement
            .as_deref()
            .unwrap_or(&p.candidate_refinement)
    }

    /// `h0 / dx` at `n` particles.
    pub(super) fn h_ratio_at(&self, base: f64, n: usize) -> f64 {
        self.h_ratio.unwrap_or(base) * (n as f64 / H_REFERENCE_PARTICLES).powf(self.h_exponent)
    }

    /// `scene` with this candidate's settings.
    pub(super) fn apply(&self, mut scene: TntSlab) -> TntSlab {
        let dx = scene.dx();
        scene.h0 = self.h_ratio_at(scene.h0 / dx, scene.particles) * dx;
        if let Some(k) = self.burn_cells {
            scene.burn_width = k * dx;
        }
        if self.burn_model == BurnModelName::Beta {
            scene.burn_model = BurnModel::Beta(scene.beta_at_cj().expect("validated"));
        }
        scene
    }

    /// The label of tables and charts.
    pub(super) fn label(&self) -> String {
        let h = match (self.h_ratio, self.h_exponent) {
            (None, 0.0) => String::new(),
            (Some(r), 0.0) => format!(", h0 = {} dx", round6(r)),
            (r, e) => format!(
                ", h0/dx = {} (N/{H_REFERENCE_PARTICLES})^{}",
                round6(r.unwrap_or(1.5)),
                round6(e)
            ),
        };
        let w = self
            .burn_cells
            .map(|k| format!(", w = {} dx", round6(k)))
            .unwrap_or_default();
        let burn = match self.burn_model {
            BurnModelName::Programmed => "",
            BurnModelName::Beta => ", beta burn",
        };
        format!("{}{h}{w}{burn}", label(&self.variant.to_string()))
    }
}

impl Default for Params {
    fn default() -> Self {
        Self {
            particles: 1000,
            t_end: 14.4e-6,
            snapshots: vec![4e-6, 12e-6],
            variants: names(&["sph", "cspm", "gspm", "gspm-conservative"]),
            refinement: vec![250, 500, 1000, 2000, 4000],
            refinement_variants: names(&["gspm"]),
            order_refinement: vec![250, 500, 1000, 2000],
            order_variants: names(&["gspm-conservative", "sph", "cspm"]),
            peak_times: (1..=14).map(|k| k as f64 * 1e-6).collect(),
            sensitivity_particles: 500,
            sensitivity_burn_cells: vec![0.75, 3.0],
            sensitivity_h_ratios: vec![2.0, 3.0],
            fluctuation_times: vec![],
            candidates: vec![],
            candidate_refinement: vec![250, 500, 1000, 2000],
            targets: Targets::default(),
        }
    }
}

/// The method of a name as the slab runs it (`h` evolved by eq. 28; see [`Problem::method`]).
pub fn variant_options(name: &str) -> Result<Method, UnknownMethod> {
    let method = parse_method(name)?;
    Ok(TntSlab::default().method(method))
}

/// The chart label of a method name (the registry's).
pub(super) fn label(variant: &str) -> String {
    variant_options(variant).map_or_else(|_| variant.to_uppercase(), |m| registry::label(&m))
}

pub(super) fn check(p: &Params) -> Result<(), StudyError> {
    if p.snapshots.is_empty() {
        return Err(StudyError::parameter("snapshots: at least one time"));
    }
    for &t in p
        .snapshots
        .iter()
        .chain(&p.peak_times)
        .chain(&p.fluctuation_times)
    {
        if !(t > 0.0 && t <= p.t_end) {
            return Err(StudyError::parameter(format!(
                "snapshot/peak time {t} is not positive and at most t_end = {}",
                p.t_end
            )));
        }
    }
    for &n in p
        .refinement
        .iter()
        .chain(&p.order_refinement)
        .chain([&p.particles])
    {
        let mut s = TntSlab::with_particles(n);
        s.t_end = p.t_end;
        s.validate()
            .map_err(|e| StudyError::parameter(format!("particles = {n}: {e}")))?;
    }
    check_candidates(p)
}

/// Each candidate's name is a metric key of its own, and its scene is valid at every N.
fn check_candidates(p: &Params) -> Result<(), StudyError> {
    for (k, c) in p.candidates.iter().enumerate() {
        let taken = p
            .variants
            .iter()
            .chain(&p.refinement_variants)
            .chain(&p.order_variants);
        if c.name.is_empty()
            || c.name.contains('.')
            || p.candidates[..k].iter().any(|o| o.name == c.name)
            || taken.map(|v| v.to_string()).any(|v| v == c.name)
        {
            return Err(StudyError::parameter(format!(
                "candidate name '{}': non-empty, without dots, and unlike every other candidate and variant",
                c.name
            )));
        }
        for &n in c.ns(p) {
            let base = scene_at(p, n);
            base.validate()
                .and_then(|_| c.apply(base).validate())
                .map_err(|e| {
                    StudyError::parameter(format!("candidate {} at N = {n}: {e}", c.name))
                })?;
        }
    }
    Ok(())
}

/// The spacing of the peak times (from 0 when there is one).
pub(super) fn peak_spacing(p: &Params) -> f64 {
    match p.peak_times[..] {
        [a, b, ..] => b - a,
        [a] => a,
        [] => p.t_end,
    }
}

pub(super) fn scene_at(p: &Params, n: usize) -> TntSlab {
    let mut s = TntSlab::with_particles(n);
    s.t_end = p.t_end;
    s
}

#[cfg(test)]
mod tests {
    use super::super::TntSlabStudy;
    use super::*;
    use crate::methods::{GspmForm, Scheme};
    use crate::verify::studies::Study;

    #[test]
    fn variant_names() {
        assert_eq!(variant_options("sph").unwrap().scheme, Scheme::Sph);
        let c = variant_options("gspm-conservative").unwrap();
        assert_eq!(
            (c.scheme, c.gspm_form),
            (Scheme::Gspm, GspmForm::Conservative)
        );
        assert!(c.evolve_smoothing_length);
        assert!(variant_options("gspm-fast").is_err());
        let bad = toml::from_str::<Params>("variants = [\"nope\"]").unwrap_err();
        assert!(bad.to_string().contains("'nope'"), "{bad}");
        let late = Params {
            snapshots: vec![20e-6],
            ..Params::default()
        };
        assert!(
            TntSlabStudy::validate(&late)
                .unwrap_err()
                .to_string()
                .contains("t_end")
        );
    }
}
