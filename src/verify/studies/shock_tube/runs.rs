//! One case of the study: its planned run ([`planned_case`]) and the [`Case`] read back from
//! the pipeline with its measurements. The plan of every case is in [`super::plan`].

use super::params::Params;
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

/// The runs of `jobs` (a variant and what makes its scene), each at its variant's step.
pub(super) fn planned_all<K>(
    p: &Params,
    jobs: &[(Method, K)],
    scene: impl Fn(&K) -> RiemannScene,
) -> impl Iterator<Item = PlannedRun> {
    jobs.iter()
        .map(move |(v, k)| planned_case(v, &scene(k), p.step_divisor(v)))
        .collect::<Vec<_>>()
        .into_iter()
}
