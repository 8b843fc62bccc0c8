//! The report's opening: what the study measures, its timing policy and its scenes.

use super::params::Params;
use super::results::{Results, SceneResults, Setting};
use crate::measure::stability::short;
use crate::report::round6;

/// The opening paragraphs: the measures, the timing policy and the scenes.
pub(super) fn intro(p: &Params, results: &Results) -> String {
    let mut out = String::from(
        "What each scheme costs for a given accuracy. Every variant runs over the resolutions; \
         each run gives its scene's error (below) and two costs from **the same run**: the pair \
         interactions (pairs visited by all rate evaluations; deterministic, the machine-independent \
         measure of work) and the wall seconds of the time loop (this machine, its load at the \
         time: not in golden snapshots or gates). A run's wall time is measured once, with its \
         record, and every wall figure of the run (its row, its ns per pair, the wall chart, the \
         wall cost at a level) is computed from that one timing; a run shorter than ",
    );
    out.push_str(&format!(
        "{} s is repeated identically up to {} times and the smallest wall time kept. The \
         pipeline runs the plan's runs in parallel on every core, so a run's wall time includes \
         the work of the runs beside it and of the machine's other users; another invocation \
         times the run again, under another load, unless it reads the same record from one \
         results store (`--store`). For an accuracy level, a variant's cost is interpolated \
         linearly in log-log between the two resolutions whose errors first bracket it and only \
         such measured costs are ranked; `≤` means the coarsest run already meets it (a bound, \
         listed apart and never ranked), `not reached` that no run does (no extrapolation). \
         Each variant also runs once one refinement beyond the studied range, to show whether \
         it survives refinement; that run enters no cost.\n\n",
        short(p.min_timing_seconds),
        p.max_repeats
    ));
    out.push_str(&scenes_text(&results.scenes));
    out
}

/// What the study's scenes are and how each is refined and measured.
fn scenes_text(scenes: &[SceneResults]) -> String {
    let parts: Vec<String> = scenes
        .iter()
        .map(|s| match s.setting {
            Setting::Tnt {
                base,
                h0_over_dx,
                paper_dt,
                paper_particles,
            } => format!(
                "the TNT slab (N = {base} k, h0 = {} dx, dt = {paper_dt:e} \
                 ({paper_particles}/N) s, the TNT study's base setting; error: {})",
                round6(h0_over_dx),
                s.accuracy.axis
            ),
            Setting::Tube { base } => {
                format!("the paper's shock tube (N = {base} k, h and dt scaled by 1/k)")
            }
        })
        .collect();
    format!(
        "Scenes: {}. Another scene is one more arm of `scene_case` in \
         `src/verify/studies/work_precision/scenes.rs`.\n\n",
        parts.join("; ")
    )
}
