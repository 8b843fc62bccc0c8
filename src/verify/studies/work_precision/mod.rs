//! The work-precision study: what each scheme costs for a given accuracy.
//!
//! Per scene, every scheme variant runs over its resolutions; each run gives one point
//! (cost, L1(rho)) with the cost either in **pair interactions** (the pairs visited by all rate
//! evaluations: deterministic, machine-independent) or in **wall seconds** of the time loop
//! (machine- and load-dependent). Both come from the same run, so the lines compare fairly.
//! Runs are made one after another (never two of this study at once), and a run shorter than
//! `min_timing_seconds` is repeated (identically: the results are deterministic) up to
//! `max_repeats` times, keeping the smallest wall time, the usual estimate least disturbed by
//! other work on the machine.
//!
//! For an accuracy level `L`, a variant's cost is interpolated linearly in log-log between the
//! two successive resolutions whose errors bracket `L` (the first crossing from the coarse end);
//! a level already met at the coarsest resolution costs *at most* that run; a level never met is
//! *not reached* (no extrapolation).

use super::{StudyError, StudyResult};
use crate::measure::stability::short;
use crate::methods::Method;
use crate::report::Report;
use crate::run::SceneName;
pub use levels::{LevelCost, cost_at_level, level_key};
pub use params::Params;
use params::{check_params, check_scene_accuracies, refused_variants};
use scene_section::scene_section;
pub use scenes::{Accuracy, TNT_BASE_PARTICLES, accuracy};
use scenes::{SceneCase, peer_lines, run_point, scene_case, scenes_text};

mod costs;
mod levels;
mod params;
mod scene_section;
mod scenes;

/// The study of kind `work-precision`.
pub struct WorkPrecision;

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

    fn run(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<StudyResult, StudyError> {
        run(p)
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

/// Run the study.
pub fn run(p: &Params) -> Result<StudyResult, StudyError> {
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
        let lines = run_lines(p, &variants, scene)?;
        let peers = peer_lines(p, scene)?;
        scene_section(&mut r, p, scene, &lines, &peers);
    }
    Ok(r.finish())
}

/// Per variant, its points over the resolutions.
type Lines = Vec<(String, Vec<WorkPoint>)>;

/// Every variant over the resolutions of a scene.
fn run_lines(
    p: &Params,
    variants: &[(String, Method)],
    scene_name: SceneName,
) -> Result<Lines, StudyError> {
    let cases: Vec<(usize, SceneCase)> = p
        .refinement
        .iter()
        .map(|&k| scene_case(scene_name, k).map(|c| (k, c)))
        .collect::<Result<_, _>>()?;
    // one after another, so that the runs of this study never compete with each other, and
    // resolution by resolution across the variants, so that a change of the machine's load
    // during the study affects every line alike
    let mut lines: Lines = variants
        .iter()
        .map(|(v, _)| (v.clone(), Vec::new()))
        .collect();
    for (k, case) in &cases {
        for ((_, options), (_, pts)) in variants.iter().zip(lines.iter_mut()) {
            pts.push(run_point(case, *options, *k, p)?);
        }
    }
    Ok(lines)
}
