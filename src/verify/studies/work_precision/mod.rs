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
//!
//! [`evaluate`] computes the typed [`Results`] (`results.rs`: every point, pair slope, level
//! cost, ranking and chart point) from the runs' records, with no I/O; [`render`] formats them
//! (`intro.rs`, `scene_section.rs`, `costs.rs`) into the report, its metrics, charts and golden
//! values.

use super::{StudyError, StudyResult, StudyRuns};
pub use crate::evaluation::ranking::{LevelCost, cost_at_level};
use crate::pipeline::PlannedRun;
use crate::report::Report;
use crate::run::SceneName;
pub use accuracy::{Accuracy, accuracy};
pub use levels::level_key;
pub use params::Params;
use params::{check_params, check_scene_accuracies, refused_variants};
use results::Lines;
use results::scene_results;
pub use results::{
    Bound, Cost, Curve, Finer, Head, LevelRanking, Line, PeerLine, Ranked, Results, SceneResults,
    Setting,
};
use scene_section::{scene_metrics, scene_section};
pub use scenes::TNT_BASE_PARTICLES;
use scenes::{SceneCase, peer_lines, peer_runs, planned_point, scene_case, setting, work_point};
use timed::timed_record;

mod accuracy;
mod costs;
mod findings;
mod intro;
mod levels;
mod params;
mod results;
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

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        evaluate(p, runs)
    }

    fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
        render(p, name, results)
    }

    fn findings(_: &Params, name: &str, results: &Results) -> Vec<super::Finding> {
        findings::findings(name, results)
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
    /// Smallest wall time over the repetitions: the one timing of this run, kept with its
    /// record, that every cost of the run is computed from.
    pub wall: f64,
    /// Repetitions made.
    pub repeats: usize,
    /// The breakdown, if the run failed.
    pub failure: Option<String>,
}

impl WorkPoint {
    /// The run's wall time per pair interaction, in nanoseconds (`None` without pairs): from
    /// the run's one timing, [`WorkPoint::wall`].
    pub fn ns_per_pair(&self) -> Option<f64> {
        (self.pairs > 0).then(|| 1e9 * self.wall / self.pairs as f64)
    }
}

/// Evaluate the study from its runs: per scene its points, fits and rankings.
pub fn evaluate(p: &Params, runs: &StudyRuns) -> Result<Results, StudyError> {
    let scenes = p
        .scenes
        .iter()
        .map(|&scene| {
            let lines = run_lines(p, scene, runs)?;
            let peers = peer_lines(&peer_runs(p, scene)?, runs)?;
            Ok(scene_results(p, (scene, setting(scene)), lines, peers))
        })
        .collect::<Result<_, StudyError>>()?;
    Ok(Results { scenes })
}

/// The report of study `name`'s `results`: the opening, then per scene the methods it covers
/// and its section (its charts' files named after the study).
pub fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
    let mut r = Report::starting_with(intro::intro(p, results));
    for s in &results.scenes {
        r.push(&s.coverage.markdown(
            &format!(
                "the {} runs (the cheapest-scheme tables rank these only)",
                s.scene.name()
            ),
            "verification/work-precision.toml",
            "variants",
        ));
        scene_section(&mut r, s, name);
    }
    r.finish()
}

/// A scene's runs: per refinement, ascending, its case and one run per variant (in the order of
/// `p.variants`), the last at `p.beyond_refinement`, one refinement beyond the studied range.
/// The plan declares them and the evaluation reads them from this one list.
fn scene_runs(
    p: &Params,
    scene_name: SceneName,
) -> Result<Vec<(usize, SceneCase, Vec<PlannedRun>)>, StudyError> {
    p.refinement
        .iter()
        .chain(std::iter::once(&p.beyond_refinement))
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

/// Every variant over the resolutions of a scene and beyond them, from its runs' records.
fn run_lines(p: &Params, scene_name: SceneName, runs: &StudyRuns) -> Result<Lines, StudyError> {
    let mut points: Vec<Vec<WorkPoint>> = vec![Vec::new(); p.variants.len()];
    for (k, case, planned) in scene_runs(p, scene_name)? {
        for (run, pts) in planned.iter().zip(points.iter_mut()) {
            let record = timed_record(runs, run)?;
            pts.push(work_point(&case, k, &record));
        }
    }
    Ok(p.variants
        .iter()
        .zip(points)
        .map(|(v, mut pts)| {
            let beyond = pts.pop().expect("the run beyond the range");
            (v.to_string(), pts, beyond)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{Plan, Runs};
    use crate::verify::studies::Study as _;

    /// The study planned and evaluated on its own: its runs, its results, its report and the
    /// count of declared runs it did not read.
    fn alone(p: &Params) -> (Vec<PlannedRun>, Results, StudyResult, usize) {
        let declared = WorkPrecision::plan(p, "work-precision").unwrap();
        let mut plan = Plan::new();
        plan.add("work-precision", &declared);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&declared);
        let results = WorkPrecision::evaluate(p, "work-precision", &view).unwrap();
        let report = WorkPrecision::render(p, "work-precision", &results);
        (declared, results, report, view.unread())
    }

    #[test]
    fn the_study_declares_one_timed_run_per_point_and_reads_them_all() {
        let p = Params {
            variants: crate::methods::registry::names(&["sph", "gspm"]),
            refinement: vec![1, 2],
            min_timing_seconds: 0.0,
            ..Params::default()
        };
        let (declared, results, report, unread) = alone(&p);
        // two refinements and the one beyond, two variants
        assert_eq!(declared.len(), 6);
        assert!(declared.iter().all(|r| r.description.runner == "timed"));
        assert_eq!(unread, 0);
        let [tube] = &results.scenes[..] else {
            panic!("one scene")
        };
        let pairs = |v: usize, k: usize| {
            let line = &tube.lines[v];
            line.points.iter().find(|pt| pt.k == k).map(|pt| pt.pairs)
        };
        assert_eq!(tube.lines[0].variant, "sph");
        assert_eq!(pairs(0, 1), Some(183888));
        assert!(pairs(1, 2).is_some_and(|n| n > 0));
        assert_eq!(tube.by_pairs.len(), p.levels.len());
        // each variant's run beyond the range (k = 8) is read but is in no line
        assert!(
            tube.lines
                .iter()
                .all(|l| l.beyond.k == 8 && l.points.len() == 2)
        );
        assert_eq!(report.metrics["shock-tube.failed_beyond"], 0.0);
        assert_eq!(report.metrics["shock-tube.sph.beyond.broke_down"], 0.0);
        // wall time is shown, never ranked
        assert!(report.markdown.contains("wall time (unranked)"));
        assert!(!report.markdown.contains("by wall time"));
        // the report writes what the evaluation found, and only what the study declares
        WorkPrecision::metrics(&p, "work-precision")
            .check(&report.metrics)
            .unwrap();
        // the timing policy is part of each run's identity
        let slower = Params {
            min_timing_seconds: 0.5,
            ..p.clone()
        };
        let other = WorkPrecision::plan(&slower, "work-precision").unwrap();
        assert!(declared.iter().zip(&other).all(|(a, b)| a.key != b.key));
    }
}
