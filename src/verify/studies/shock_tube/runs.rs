//! The cases of the study: each variant's planned run and the [`Case`] read back from the
//! pipeline, at the variant's step ([`crate::verify::studies::riemann_case`] has one case).
//! The plan of every case is in [`super::plan`].

use super::params::Params;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
pub(super) use crate::verify::studies::riemann_case::{Case, case, planned_case};
use crate::verify::studies::{StudyError, StudyRuns};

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
