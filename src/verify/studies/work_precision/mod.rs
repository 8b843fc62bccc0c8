//! The work-precision study: what each scheme costs for a given accuracy.
//!
//! Per scene, every scheme variant runs over its resolutions; each run gives one point
//! (cost, L1(rho)) with the cost either in **pair interactions** (the pairs visited by all rate
//! evaluations: deterministic, machine-independent) or in **wall seconds** of the time loop
//! (machine- and load-dependent). Both come from the same run, so the lines compare fairly.
//! Every run is declared in the study's plan (`scene_runs`, the one list the plan and the
//! evaluation share) and made by the pipeline's runner `timed` (`timed.rs`): a run shorter than
//! `min_timing_seconds` is repeated (identically: the results are deterministic) up to
//! `max_repeats` times, keeping the smallest wall time, the usual estimate least disturbed by
//! other work on the machine. The pipeline runs the plan's runs in parallel, so the wall times
//! include the load of the other runs.
//!
//! For an accuracy level `L`, a variant's cost is interpolated linearly in log-log between the
//! two successive resolutions whose errors bracket `L` (the first crossing from the coarse end);
//! a level already met at the coarsest resolution costs *at most* that run; a level never met is
//! *not reached* (no extrapolation).

use super::{StudyError, StudyResult, StudyRuns};
pub use crate::evaluation::ranking::{LevelCost, cost_at_level};
use crate::measure::stability::short;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::report::Report;
use crate::run::SceneName;
pub use accuracy::{Accuracy, accuracy};
pub use levels::level_key;
pub use params::Params;
use params::{check_params, check_scene_accuracies, refused_variants};
use scene_section::{scene_metrics, scene_section};
pub use scenes::TNT_BASE_PARTICLES;
use scenes::{
    SceneCase, peer_lines, peer_runs, planned_point, scene_case, scenes_text, work_point,
};
use timed::timed_record;

mod accuracy;
mod costs;
mod levels;
mod params;
mod scene_section;
mod scenes;
mod timed;

/// The study of kind `work-precision`.
pub struct WorkPrecision;

inventory::submit! { super::Kind::of::<WorkPrecision>() }

impl super::Study for WorkPrecision {
    const KIND: &'static str = "work-precision";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("refinement", p.refinement.len())?;
        check_params(p)?;
        p.step_divisors.validate()?;
        check_scene_accuracies(&p.scenes)?;
        for &scene in &p.scenes {
            scene_case(scene, 1)?;
            refused_variants(p, scene)?;
        }
        for name in &p.peers {
            crate::assess::peer::lookup(name)
                .map_err(|e| StudyError::parameter(format!("peers: {e}")))?;
        }
        Ok(())
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let mut out = Vec::new();
        for &scene in &p.scenes {
            for (_, _, runs) in scene_runs(p, scene)? {
                out.extend(runs);
            }
            for peer in peer_runs(p, scene)? {
                out.extend(peer.runs().cloned());
                out.extend(peer.states()?);
            }
        }
        Ok(out)
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        let variants: Vec<String> = p.variants.iter().map(|v| v.to_string()).collect();
        for &scene in &p.scenes {
            scene_metrics(&mut m, p, scene, &variants);
        }
        m
    }

    type Results = StudyResult;

    fn render(_: &Params, _: &str, results: &StudyResult) -> StudyResult {
        results.clone()
    }

    fn evaluate(
        p: &Params,
        _name: &str,
        runs: &super::StudyRuns,
    ) -> Result<StudyResult, StudyError> {
        run(p, runs)
    }
}

/// One run: its resolution, error and costs.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkPoint {
    /// Refinement factor.
    pub k: usize,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: usize,
    /// The scene's error ([`accuracy`]; `None` if the run broke down).
    pub error: Option<f64>,
    /// Pair interactions.
    pub pairs: u64,
    /// Smallest wall time over the repetitions.
    pub wall: f64,
    /// Repetitions made.
    pub repeats: usize,
    /// The breakdown, if the run failed.
    pub failure: Option<String>,
}

/// Evaluate the study from its runs.
pub fn run(p: &Params, runs: &StudyRuns) -> Result<StudyResult, StudyError> {
    let variants: Vec<(String, Method)> = p
        .variants
        .iter()
        .map(|v| (v.to_string(), v.method()))
        .collect();
    let mut r = Report::starting_with(
        "What each scheme costs for a given accuracy. Every variant runs over the resolutions; \
         each run gives its scene's error (below) and two costs from **the same run**: the pair \
         interactions (pairs visited by all rate evaluations; deterministic, the machine-independent \
         measure of work) and the wall seconds of the time loop (this machine, its load at the \
         time: not in golden snapshots or gates). Runs are made one after another; a run shorter \
         than ",
    );
    r.push(&format!(
        "{} s is repeated identically up to {} times and the smallest wall time kept. \
         For an accuracy level, a variant's cost is interpolated linearly in log-log between the two \
         resolutions whose errors first bracket it; `≤` means the coarsest run already meets it, \
         `not reached` that no run does (no extrapolation).\n\n",
        short(p.min_timing_seconds),
        p.max_repeats
    ));
    r.push(&scenes_text(&p.scenes));
    for &scene in &p.scenes {
        let names: Vec<String> = variants.iter().map(|v| v.0.clone()).collect();
        r.push(
            &super::coverage::Coverage::of(&names, |m| crate::problems::refuses(scene, m))
                .markdown(
                    &format!(
                        "the {} runs (the cheapest-scheme tables rank these only)",
                        scene.name()
                    ),
                    "verification/work-precision.toml",
                    "variants",
                ),
        );
        let lines = run_lines(p, &variants, scene, runs)?;
        let peers = peer_lines(&peer_runs(p, scene)?, runs)?;
        scene_section(&mut r, p, scene, &lines, &peers);
    }
    Ok(r.finish())
}

/// Per variant, its points over the resolutions.
type Lines = Vec<(String, Vec<WorkPoint>)>;

/// A scene's runs: per refinement, ascending, its case and one run per variant (in the order of
/// `p.variants`). The plan declares them and the evaluation reads them from this one list.
fn scene_runs(
    p: &Params,
    scene_name: SceneName,
) -> Result<Vec<(usize, SceneCase, Vec<PlannedRun>)>, StudyError> {
    p.refinement
        .iter()
        .map(|&k| {
            let case = scene_case(scene_name, k)?;
            let runs = p
                .variants
                .iter()
                .map(|v| planned_point(&case, v.method(), p))
                .collect();
            Ok((k, case, runs))
        })
        .collect()
}

/// Every variant over the resolutions of a scene, from its runs' records.
fn run_lines(
    p: &Params,
    variants: &[(String, Method)],
    scene_name: SceneName,
    runs: &StudyRuns,
) -> Result<Lines, StudyError> {
    let mut lines: Lines = variants
        .iter()
        .map(|(v, _)| (v.clone(), Vec::new()))
        .collect();
    for (k, case, planned) in scene_runs(p, scene_name)? {
        for (run, (_, pts)) in planned.iter().zip(lines.iter_mut()) {
            let record = timed_record(runs, run)?;
            pts.push(work_point(&case, k, &record));
        }
    }
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{Plan, Runs};
    use crate::verify::studies::Study as _;

    /// The study planned and run on its own.
    fn alone(p: &Params) -> (Vec<PlannedRun>, StudyResult, usize) {
        let declared = WorkPrecision::plan(p, "work-precision").unwrap();
        let mut plan = Plan::new();
        plan.add("work-precision", &declared);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&declared);
        let result = WorkPrecision::run(p, "work-precision", &view).unwrap();
        (declared, result, view.unread())
    }

    #[test]
    fn the_study_declares_one_timed_run_per_point_and_reads_them_all() {
        let p = Params {
            variants: crate::methods::registry::names(&["sph", "gspm"]),
            refinement: vec![1, 2],
            min_timing_seconds: 0.0,
            ..Params::default()
        };
        let (declared, result, unread) = alone(&p);
        assert_eq!(declared.len(), 4);
        assert!(declared.iter().all(|r| r.description.runner == "timed"));
        assert_eq!(unread, 0);
        let pairs = |v: &str, k: usize| {
            result
                .metrics
                .get(&format!("shock-tube.{v}.k{k}.pairs"))
                .copied()
        };
        assert_eq!(pairs("sph", 1), Some(183888.0));
        assert!(pairs("gspm", 2).is_some());
        // the timing policy is part of each run's identity
        let slower = Params {
            min_timing_seconds: 0.5,
            ..p.clone()
        };
        let other = WorkPrecision::plan(&slower, "work-precision").unwrap();
        assert!(declared.iter().zip(&other).all(|(a, b)| a.key != b.key));
    }
}
