//! The shock-tube study (paper section 5.2, figures 7-10): every scheme variant on the paper's
//! uneven layout against the exact solution, the sensitivity to `h`, and the refinement study
//! `N = 400 k` with observed L1 orders.

use super::{StudyError, StudyResult, StudyRuns};
use crate::particles::Particles;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::{RiemannScene, paper_split_text};
use crate::report::Report;
use crate::report::plot::Band;
use comparison::{comparison, comparison_metrics, comparison_section};
use findings::{Findings, findings};
use intro::{Setup, intro};
pub use params::Params;
use profiles::{profile_charts, profiles};
use refinement::{Refinement, refinement, refinement_section};
pub use results::Results;
use runs::{Case, case};
use sensitivity::{
    eta_sensitivity, eta_sensitivity_section, h_sensitivity, h_sensitivity_section,
    sensitivity_metrics,
};
use steps::{step_metrics, step_section, step_sweep};

mod comparison;
mod findings;
mod intro;
mod params;
mod plan;
mod profiles;
mod refinement;
mod results;
mod runs;
mod sensitivity;
mod steps;
mod versus;

/// The study of kind `shock-tube`.
pub struct ShockTube;

inventory::submit! { super::Kind::of::<ShockTube>() }

impl super::Study for ShockTube {
    const KIND: &'static str = "shock-tube";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        if !p.refinement_variants.is_empty() {
            super::need_two("refinement", p.refinement.len())?;
        }
        if !p.long_refinement_variants.is_empty() {
            super::need_two("long_refinement", p.long_refinement.len())?;
        }
        p.step_divisors.validate()?;
        if let Some(v) = p
            .eta_variants
            .iter()
            .find(|v| v.active_adaptive_h().is_none())
        {
            return Err(StudyError::parameter(format!(
                "eta_variants: '{v}' has no adaptive smoothing length"
            )));
        }
        if p.eta_values.iter().any(|&e| !(e > 0.0 && e.is_finite())) {
            return Err(StudyError::parameter(
                "eta_values: every value must be a positive finite number",
            ));
        }
        if p.step_cfl
            .iter()
            .chain(&p.step_dt)
            .any(|&x| !(x > 0.0 && x.is_finite()))
        {
            return Err(StudyError::parameter(
                "step_cfl and step_dt: every value must be a positive finite number",
            ));
        }
        if p.step_adaptive.iter().any(|&c| !(c > 0.0 && c <= 1.0)) {
            return Err(StudyError::parameter(
                "step_adaptive: every Courant number must be positive and at most one",
            ));
        }
        match p
            .step_toro
            .iter()
            .find(|&&n| RiemannScene::toro(n, p.step_toro_per_unit).is_none())
        {
            Some(n) => Err(StudyError::parameter(format!(
                "step_toro: no Toro test {n} with {} particles per unit",
                p.step_toro_per_unit
            ))),
            None => Ok(()),
        }
    }

    fn plan(p: &Params, name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        plan::plan(p, name)
    }

    fn metrics(p: &Params, name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        m.add(WALLS_MOMENTUM);
        let variants: Vec<String> = p.variants.iter().map(|v| v.to_string()).collect();
        comparison_metrics(&mut m, &variants);
        sensitivity_metrics(&mut m, p);
        if !p.refinement_variants.is_empty() {
            Refinement::standard(p, name).metrics(&mut m);
        }
        if !p.long_refinement_variants.is_empty() {
            Refinement::long(p, name).metrics(&mut m);
        }
        step_metrics(&mut m, p);
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        evaluate(p, name, runs)
    }

    fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
        render(p, name, results)
    }
}

/// The metric of the net end force over the run, `(p_L - p_R) t_end`.
const WALLS_MOMENTUM: &str = "walls.momentum";

fn nan_if_none(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// Where the 4:1 spacing jump sits at the end: between the last left-layout particle and the
/// first right-layout one, widened by one support on each side.
fn uneven_band(state: &Particles, scene: &RiemannScene) -> Band {
    let left_count = scene.left_particles();
    let a = state.x[left_count - 1] - 2.0 * scene.h;
    let b = state.x[left_count] + 2.0 * scene.h;
    Band {
        x0: a,
        x1: b,
        label: format!("layout's {} spacing jump (±2h)", paper_split_text()),
    }
}

/// Evaluate the study named `name` from its runs.
pub fn evaluate(p: &Params, name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
    let scene = RiemannScene::paper(1);
    let sol = scene.exact().map_err(|source| StudyError::Riemann {
        case: scene.name.into(),
        source,
    })?;
    // the N = 400 comparison
    let cases: Vec<Case> = p
        .variants
        .iter()
        .map(|v| case(v, &scene, p.step_divisor(v), runs))
        .collect::<Result<_, _>>()?;
    let coverage = super::coverage::Coverage::of(
        &cases.iter().map(|c| c.variant.clone()).collect::<Vec<_>>(),
        |_| None,
    );
    let comparison = comparison(cases, &scene);
    let profiles = profiles(
        &comparison.cases.iter().map(|c| &c.case).collect::<Vec<_>>(),
        &scene,
        &sol,
    );
    let h_sensitivity = if p.h_variants.is_empty() {
        None
    } else {
        Some(h_sensitivity(p, &scene, runs)?)
    };
    let eta_sensitivity = eta_sensitivity(p, &scene, runs)?;
    let refinement_of = |series: Refinement| refinement(&series, runs);
    let refinement = (!p.refinement_variants.is_empty())
        .then(|| refinement_of(Refinement::standard(p, name)))
        .transpose()?;
    let long_refinement = (!p.long_refinement_variants.is_empty())
        .then(|| refinement_of(Refinement::long(p, name)))
        .transpose()?;
    let steps = step_sweep(p, &scene, &sol, runs)?;
    let walls_momentum = (scene.left.p - scene.right.p) * scene.t_end;
    let findings = Findings::new(
        |v| {
            let order = refinement
                .as_ref()
                .map_or(refinement::Order::NONE, |r| r.order_rho(v));
            (comparison.figures(v), order)
        },
        walls_momentum,
        steps.as_ref(),
        &versus::Sweeps {
            refinements: refinement.iter().chain(&long_refinement).collect(),
            h_sensitivity: h_sensitivity.as_ref(),
        },
    );
    Ok(Results {
        setup: Setup::of(&scene, &sol),
        walls_momentum,
        coverage,
        comparison,
        profiles,
        h_sensitivity,
        eta_sensitivity,
        refinement,
        long_refinement,
        steps,
        findings,
    })
}

/// The report of the study named `name` (the stem of its charts' files) from its results.
pub fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
    let scene = &results.setup.scene;
    let mut r = Report::starting_with(intro(&results.setup));
    if let Some(listed) = p.step_divisors.describe() {
        r.push(&format!(
            "Steps: every variant runs at the scene's dt except {listed} (the same factor at \
             every N; `step_divisors` in the study's catalog file).\n\n"
        ));
    }
    r.metric(WALLS_MOMENTUM, results.walls_momentum);
    r.push(
        &results
            .coverage
            .markdown("the comparison", "the study's catalog file", "variants"),
    );
    comparison_section(&mut r, &results.comparison, scene);
    profile_charts(&mut r, name, &results.profiles, scene);
    if let Some(table) = &results.h_sensitivity {
        h_sensitivity_section(&mut r, p, scene, table);
    }
    if let Some(table) = &results.eta_sensitivity {
        eta_sensitivity_section(&mut r, p, table);
    }
    if let Some(result) = &results.refinement {
        refinement_section(&mut r, &Refinement::standard(p, name), result);
    }
    if let Some(result) = &results.long_refinement {
        refinement_section(&mut r, &Refinement::long(p, name), result);
    }
    if let Some(sweep) = &results.steps {
        step_section(&mut r, scene, sweep);
    }
    r.push(&findings(&results.findings));
    r.finish()
}
