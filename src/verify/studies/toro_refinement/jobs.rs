//! The study's runs, from one job list that both `plan` and `evaluate` use: each refined
//! method on each Toro test at each resolution, and each candidate of the selection rule on
//! the paper's shock tube.

use super::params::Params;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
use crate::verify::studies::riemann_case::planned_case;

/// One Toro run: a method on test `test` at `per_unit` particles per unit length.
#[derive(Debug, Clone, Copy)]
pub(super) struct ToroJob {
    pub(super) test: usize,
    pub(super) method: Method,
    pub(super) per_unit: usize,
}

/// Toro's test `test` at `per_unit` particles per unit length (validated when the catalog
/// loads).
pub(super) fn toro_scene(test: usize, per_unit: usize) -> RiemannScene {
    RiemannScene::toro(test, per_unit).expect("validated: tests 1-5")
}

/// The paper's shock tube at the selection factor.
pub(super) fn selection_scene(p: &Params) -> RiemannScene {
    RiemannScene::paper(p.selection_factor)
}

/// Every Toro run: by test, then method, then resolution.
pub(super) fn toro_jobs(p: &Params) -> Vec<ToroJob> {
    let methods = p.refined_methods();
    p.tests
        .iter()
        .flat_map(|&test| {
            let methods = methods.clone();
            methods.into_iter().flat_map(move |method| {
                p.per_unit.iter().map(move |&per_unit| ToroJob {
                    test,
                    method,
                    per_unit,
                })
            })
        })
        .collect()
}

/// Every candidate of the selection rule, family by family.
pub(super) fn selection_jobs(p: &Params) -> Vec<Method> {
    p.families
        .iter()
        .flat_map(|f| f.candidates.iter().copied())
        .collect()
}

/// The runs the study reads.
pub(super) fn planned(p: &Params) -> Vec<PlannedRun> {
    let toro = toro_jobs(p).into_iter().map(|j| {
        planned_case(
            &j.method,
            &toro_scene(j.test, j.per_unit),
            p.step_divisors.of(&j.method),
        )
    });
    let tube = selection_scene(p);
    let selection = selection_jobs(p)
        .into_iter()
        .map(move |m| planned_case(&m, &tube, p.step_divisors.of(&m)));
    toro.chain(selection)
        .chain(super::sweep::sweep_planned(p))
        .collect()
}
