//! The study's plan: every case it reads, declared from the same job lists the sections read
//! them by.

use super::params::Params;
use super::refinement::Refinement;
use super::runs::{planned_all, planned_case};
use super::sensitivity::{eta_jobs, h_jobs, h_scene};
use super::steps::{step_jobs, step_settings};
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
use crate::verify::studies::StudyError;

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
