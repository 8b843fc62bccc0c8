//! The Toro refinement (issue 29, item 7): the paper's SPH and GSPM, and the best SPH and
//! GSPH forms (picked on the shock tube by the rule of [`selection`]), refined on Toro's tests
//! 1-5 at their own t_end and the scene's step. Per test and method: each run's class and
//! L1(rho, v, p), the observed orders with their 95 % intervals over the runs that completed,
//! and the verdict "L1 converges" by the one interval rule; every breakdown with its cause
//! and time; a conclusion per method over every test. Then the choices made on other problems
//! checked here (issue 29, item 4; [`sweep`]): the adaptive-h variants' eta, chosen on the shock
//! tube, and the TNT candidate's h/dx, chosen on the TNT slab.

use super::{StudyError, StudyResult, StudyRuns};
use crate::measure::stability::PANIC_CAUSE;
use crate::pipeline::PlannedRun;
use crate::report::Report;
use conclusions::{conclusions, conclusions_section};
pub use params::{Family, Params};
use refinement::{refinement_metrics, refinements, test_section};
pub use results::Results;
use selection::{AGREES, select, selection_section};

mod conclusions;
mod jobs;
mod params;
mod refinement;
mod results;
mod selection;
mod setting;
mod sweep;

/// The study of kind `toro-refinement`.
pub struct ToroRefinement;

inventory::submit! { super::Kind::of::<ToroRefinement>() }

/// The metric of the count of runs that panicked inside the harness.
const PANICKED: &str = "runs.panicked";

/// Fewest particles per unit length accepted (the stability study's floor).
const MIN_PER_UNIT: usize = 20;

impl super::Study for ToroRefinement {
    const KIND: &'static str = "toro-refinement";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("per_unit", p.per_unit.len())?;
        p.step_divisors.validate()?;
        if let Some(t) = p.tests.iter().find(|&&t| !(1..=5).contains(&t)) {
            return Err(StudyError::parameter(format!(
                "tests: no Toro test {t} (1-5)"
            )));
        }
        if p.tests.is_empty() || p.refined_methods().is_empty() {
            return Err(StudyError::parameter(
                "tests and methods (or families): at least one of each",
            ));
        }
        resolutions("per_unit", &p.per_unit)?;
        if let Some(f) = p
            .families
            .iter()
            .find(|f| !f.candidates.contains(&f.refined))
        {
            return Err(StudyError::parameter(format!(
                "families: '{}' refines '{}', which is not one of its candidates",
                f.name, f.refined
            )));
        }
        for s in sweep::Setting::ALL {
            sweep::validate(p, s)?;
        }
        if p.selection_factor == 0 {
            return Err(StudyError::parameter("selection_factor: at least 1"));
        }
        if !(p.tv_limit > 0.0 && p.tv_limit.is_finite() && p.converges_at_least.is_finite()) {
            return Err(StudyError::parameter(format!(
                "tv_limit = {} must be positive and finite, converges_at_least = {} finite",
                p.tv_limit, p.converges_at_least
            )));
        }
        Ok(())
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        Ok(jobs::planned(p))
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        m.add(PANICKED);
        if !p.families.is_empty() {
            m.add(AGREES);
        }
        refinement_metrics(&mut m, p);
        sweep::sweep_metrics(&mut m, p);
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        let selection = select(p, runs)?;
        let tests = refinements(p, runs)?;
        let mut sweeps = Vec::new();
        for s in sweep::Setting::ALL {
            sweeps.extend(sweep::sweeps(p, s, runs)?);
        }
        let panicked = tests
            .iter()
            .flat_map(|t| &t.methods)
            .flat_map(|m| &m.runs)
            .chain(
                sweeps
                    .iter()
                    .flat_map(|v| &v.tests)
                    .flat_map(|t| &t.values)
                    .flat_map(|e| &e.runs),
            )
            .filter(|o| {
                o.class
                    .breakdown
                    .as_ref()
                    .is_some_and(|b| b.cause == PANIC_CAUSE)
            })
            .count();
        Ok(Results {
            selection_agrees: selection.iter().all(|f| f.agrees),
            selection,
            conclusions: conclusions(&tests),
            tests,
            panicked,
            sweeps,
        })
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        let mut r = Report::starting_with(intro(p));
        r.metric(PANICKED, results.panicked as f64);
        selection_section(&mut r, p, &results.selection, results.selection_agrees);
        r.push("\n## Refinement per test\n");
        for t in &results.tests {
            test_section(&mut r, p, t);
        }
        conclusions_section(&mut r, p, &results.conclusions);
        sweep::sweep_sections(&mut r, p, &results.sweeps);
        r.finish()
    }
}

/// Refuse resolutions (particles per unit length) that are fewer than two, not increasing, or
/// below [`MIN_PER_UNIT`]; `name` is the catalog key.
fn resolutions(name: &str, per_unit: &[usize]) -> Result<(), StudyError> {
    if per_unit.len() < 2 || per_unit[0] < MIN_PER_UNIT || per_unit.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(StudyError::parameter(format!(
            "{name}: at least two, increasing, from at least {MIN_PER_UNIT}, got {per_unit:?}"
        )));
    }
    Ok(())
}

/// What the study runs and how it judges.
fn intro(p: &Params) -> String {
    let steps = p.step_divisors.describe().map_or(String::new(), |d| {
        format!(" Every method runs at the scene's step except {d} (the same factor at every N and on the shock tube; `step_divisors` in the study's catalog file, the stability and shock-tube studies' factor).")
    });
    format!(
        "Toro's tests 1-5 (his Table 4.1, `gspm run toro-N --particles P`: P particles per unit length, h = 1.5 dx, each test's own t_end, the step of `RiemannScene::toro`, as the stability study runs them) refined at {} particles per unit length.{steps} Each run is classified as ok, oscillatory (TV(rho)/TV(rho_exact) - 1 above {}) or broke down (with its cause and time). The observed order of L1 in the window is the least-squares slope of log L1 against log dx with its 95 % interval (Student t), fitted over the runs that completed; a fit that leaves runs out says so. \"Converges\" is the one interval rule: the whole interval at or above {} over at least {} refinements holds, the whole interval below it fails, anything else is not established.\n",
        crate::report::joined(&p.per_unit, |n| n.to_string()),
        p.tv_limit,
        p.converges_at_least,
        p.min_refinements,
    )
}
