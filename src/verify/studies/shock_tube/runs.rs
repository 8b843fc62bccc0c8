//! The study's runs: every case it reads, declared in [`plan`] from the same job lists the
//! sections read them by, and a [`Case`] read back from the pipeline with its measurements.

use super::params::Params;
use super::refinement::Refinement;
use super::sensitivity::{eta_jobs, h_jobs, h_scene};
use super::steps::{step_jobs, step_settings};
use crate::integrator::run::RunRecord;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::riemann_tube::measure::ShockMetrics;
use crate::verify::studies::{StudyError, StudyRuns};
use std::sync::Arc;

/// One run and its measurements.
pub(super) struct Case {
    pub(super) variant: String,
    pub(super) record: Arc<RunRecord>,
    pub(super) metrics: Option<ShockMetrics>,
}

/// `scene` at its step divided by `divisor`.
fn at_step(scene: &RiemannScene, divisor: f64) -> RiemannScene {
    RiemannScene {
        dt: scene.dt / divisor,
        ..scene.clone()
    }
}

/// The run of `variant` on `scene`, at the scene's step divided by `divisor` (`gspm run`'s
/// run of that scene: every study asking for it shares it).
pub(super) fn planned_case(variant: &Method, scene: &RiemannScene, divisor: f64) -> PlannedRun {
    PlannedRun::problem(
        &at_step(scene, divisor),
        *variant,
        &[],
        SearchMethod::Sorted,
    )
}

/// The case of [`planned_case`], read from the runs and measured against the exact solution.
pub(super) fn case(
    variant: &Method,
    scene: &RiemannScene,
    divisor: f64,
    runs: &StudyRuns,
) -> Result<Case, StudyError> {
    let record = runs.record(&planned_case(variant, scene, divisor))?;
    let scene = &at_step(scene, divisor);
    let metrics = match (&record.final_state, scene.exact()) {
        (Some(state), Ok(sol)) => Some(scene.measure_final(state, &sol)),
        _ => None,
    };
    Ok(Case {
        variant: variant.to_string(),
        record,
        metrics,
    })
}

/// The cases of `jobs` (a variant and what makes its scene), each at its variant's step.
pub(super) fn cases<K>(
    p: &Params,
    jobs: &[(Method, K)],
    scene: impl Fn(&K) -> RiemannScene,
    runs: &StudyRuns,
) -> Vec<Result<Case, StudyError>> {
    jobs.iter()
        .map(|(v, k)| case(v, &scene(k), p.step_divisor(v), runs))
        .collect()
}

fn planned_all<K>(
    p: &Params,
    jobs: &[(Method, K)],
    scene: impl Fn(&K) -> RiemannScene,
) -> impl Iterator<Item = PlannedRun> {
    jobs.iter()
        .map(move |(v, k)| planned_case(v, &scene(k), p.step_divisor(v)))
        .collect::<Vec<_>>()
        .into_iter()
}

/// Every run the study reads, section by section, as [`super::run`] reads them.
pub(super) fn plan(p: &Params, name: &str) -> Result<Vec<PlannedRun>, StudyError> {
    let scene = RiemannScene::paper(1);
    let sol = scene.exact().map_err(|source| StudyError::Riemann {
        case: scene.name.into(),
        source,
    })?;
    let mut out: Vec<PlannedRun> = p
        .variants
        .iter()
        .map(|v| planned_case(v, &scene, p.step_divisor(v)))
        .collect();
    if !p.h_variants.is_empty() {
        out.extend(planned_all(p, &h_jobs(p), |h| h_scene(&scene, *h)));
    }
    out.extend(
        eta_jobs(p)
            .iter()
            .map(|(v, _, m)| planned_case(m, &scene, p.step_divisor(v))),
    );
    if !p.refinement_variants.is_empty() {
        out.extend(Refinement::standard(p, name).planned());
    }
    if !p.long_refinement_variants.is_empty() {
        out.extend(Refinement::long(p, name).planned());
    }
    if p.step_variants.len() >= 2 {
        let settings = step_settings(p, &scene, &sol);
        out.extend(step_jobs(p, &settings).into_iter().map(|(run, _)| run));
    }
    Ok(out)
}

impl Refinement<'_> {
    /// The runs of this series.
    pub(super) fn planned(&self) -> Vec<PlannedRun> {
        planned_all(self.params, &self.jobs(), |k| RiemannScene::paper(*k)).collect()
    }
}
