//! What a run will hold and how long it will step, estimated before it starts, so that a
//! request the machine cannot hold (or would step for ever) is refused as bad input instead of
//! dying with SIGABRT or being killed.
//!
//! **Memory.** A run holds, per particle, its state and the integrator's copies of it
//! (leapfrog half step, last healthy state, the synchronised final state, the CSV text), per
//! interacting pair the band engine's kernel values and interface states, and per snapshot one
//! synchronised copy of the state and its CSV text (every snapshot file is held in memory
//! until the output is committed) with a few small records (its entry in `summary.json`, its
//! file name). The estimate is
//!
//! `bytes = PER_PARTICLE N + PER_PAIR pairs + (PER_SNAPSHOT N + PER_SNAPSHOT_FIXED) snapshots + FIXED`
//!
//! with `pairs` counted on the initial layout by a sweep (an upper bound with the largest `h`,
//! without storing the pairs) and `snapshots` the distinct snapshot times (a time given twice
//! is refused when the request is prepared). The per-particle and per-pair constants were
//! fitted on GSPM (the scheme with the most per-pair state) at N = 400 000 only, by running
//! with h = 1, 2 and 4 times the scene's, and are checked against the peak resident set
//! (VmHWM) at other sizes in the closing note of issue 12; the per-snapshot ones are upper
//! bounds from the state's layout and the CSV number format, checked against the peak
//! resident set of runs with 1, 1 000 and 10 000 snapshots
//! (`tests/integration/bounded_inputs.rs`).
//!
//! **Steps.** `ceil(t_end / dt)` above [`MAX_STEPS`] is refused with the count unless the
//! request raises the cap with `--max-steps`. Under a Courant step (`--cfl`) `dt` is the first
//! step, from the initial state.

use super::problem::Problem;
use crate::integrator::{TimeStep, courant_step};
use crate::material::Material;
use crate::run::output::CSV_ROW_MAX;
use crate::run::request::{InputError, RunRequest, out_of_range};

/// Bytes per particle (state, integrator copies, rates, CSV text).
pub const PER_PARTICLE: f64 = 420.0;
/// Bytes per interacting pair (the band engine's per-pair values).
pub const PER_PAIR: f64 = 40.0;
/// Bytes per particle and snapshot: one synchronised copy of the state's nine fields
/// (72 bytes) and its CSV row, at most [`CSV_ROW_MAX`] bytes.
pub const PER_SNAPSHOT: f64 = 72.0 + CSV_ROW_MAX as f64;
/// Bytes per snapshot whatever the particle count: its `summary.json` entry (as a JSON value
/// and as text), its file name (in the request, the file list, the plan and the manifest)
/// and the ten allocations of its state and text.
pub const PER_SNAPSHOT_FIXED: f64 = 2048.0;
/// Bytes of the process itself: the peak resident set of a 20-particle run with one snapshot
/// was 6.2 to 7.7 MB over 120 runs (alone and beside three busy loops) and 8.3 MB once, in a
/// full `cargo test` (`tests/integration/bounded_inputs.rs`), above the 8 MB this was before.
pub const FIXED: f64 = 10.0e6;
/// The largest step count a run takes without `--max-steps`.
pub const MAX_STEPS: f64 = 1e8;

/// What a run is estimated to hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryEstimate {
    /// Particles.
    pub particles: usize,
    /// Interacting pairs of the initial layout (an upper bound).
    pub pairs: u64,
    /// Snapshots held until the end.
    pub snapshots: usize,
    /// Estimated peak bytes.
    pub bytes: f64,
}

/// Pairs `i < j` of the sorted positions `x` closer than `2 h_max`: an upper bound on the
/// pairs a kernel of support `2h` finds, counted without storing them.
pub fn pair_bound(x: &[f64], h_max: f64) -> u64 {
    let reach = 2.0 * h_max;
    let mut count = 0u64;
    let mut j = 0;
    for i in 0..x.len() {
        j = j.max(i + 1);
        while j < x.len() && x[j] - x[i] < reach {
            j += 1;
        }
        count += (j - i - 1) as u64;
    }
    count
}

/// The estimate for `problem` with `snapshots` snapshot times.
pub fn estimate(problem: &impl Problem, snapshots: usize) -> MemoryEstimate {
    let state = problem.particles();
    let h_max = state.h.iter().copied().fold(0.0, f64::max);
    let pairs = pair_bound(&state.x, h_max);
    let n = state.len();
    MemoryEstimate {
        particles: n,
        pairs,
        snapshots,
        bytes: PER_PARTICLE * n as f64
            + PER_PAIR * pairs as f64
            + (PER_SNAPSHOT * n as f64 + PER_SNAPSHOT_FIXED) * snapshots as f64
            + FIXED,
    }
}

/// `MemAvailable` of `/proc/meminfo` in bytes (`None` where the system does not say).
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuse `problem` if its step count or its memory estimate is beyond bounds.
pub fn check(problem: &impl Problem, req: &RunRequest) -> Result<(), InputError> {
    let (dt, which) = first_step(problem);
    let steps = (problem.t_end() / dt).ceil();
    let cap = req.max_steps.map_or(MAX_STEPS, |m| m as f64);
    if steps > cap {
        return Err(out_of_range(
            &format!("the step count t_end / {which}"),
            format!(
                "{steps:e} (t_end = {:e} s, {which} = {dt:e} s)",
                problem.t_end()
            ),
            &format!("at most {cap:e} steps; raise the cap with --max-steps if this is meant"),
        ));
    }
    let e = estimate(problem, req.snapshot_times().len());
    if let Some(available) = available_memory()
        && e.bytes > available
    {
        return Err(out_of_range(
            "the run's memory",
            format!(
                "an estimated {:.1} GB ({} particles, {} pairs, {} snapshots)",
                e.bytes / 1e9,
                e.particles,
                e.pairs,
                e.snapshots
            ),
            &format!(
                "at most the {:.1} GB this machine has available",
                available / 1e9
            ),
        ));
    }
    Ok(())
}

/// The step the count is estimated with, and its name: the fixed `dt`, or under a Courant
/// step the first one, from the initial state (`dt0`; the flow may shorten later steps, so the
/// count is then a lower bound).
fn first_step(problem: &impl Problem) -> (f64, &'static str) {
    match problem.time_step() {
        TimeStep::Fixed(dt) => (dt, "dt"),
        TimeStep::Cfl { number, max } => {
            let mut state = problem.particles();
            problem.material().update(0.0, &mut state);
            (courant_step(&state, number, max), "dt0")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_closer_than_the_support_are_counted_once() {
        // spacing 1, support 2 h = 2.5: each particle pairs with the next two
        let x: Vec<f64> = (0..6).map(f64::from).collect();
        assert_eq!(pair_bound(&x, 1.25), 5 + 4);
        // support 2 h = 1 is not strictly above the spacing: no pair
        assert_eq!(pair_bound(&x, 0.5), 0);
        // support covering everything: 6 choose 2
        assert_eq!(pair_bound(&x, 100.0), 15);
        assert_eq!(pair_bound(&[], 1.0), 0);
    }
}
