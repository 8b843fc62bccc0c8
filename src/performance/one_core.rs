//! The whole step per pair interaction on one core, SPH and GSPM, side by side with the C loop
//! (`sph1d.c`, [`super::c_loop`]) at the same N and h/dx.
//!
//! The C loop steps N evenly spaced particles with `h = h/dx * dx` and support `2h`, so every
//! particle away from the ends has `2 h/dx` pairs with larger ranks. gspm's runs beside it are
//! the shock tube's states (`RiemannScene::paper`'s gases and domain) on the same even layout,
//! `h` = [`H_OVER_DX`] spacings and the paper's `dt / h`, timed by
//! [`super::seconds_per_step`] (two warm-up steps, then search, rates and leapfrog) in a pool of
//! one thread. Each of the [`ROUNDS`] rounds runs the C loop, gspm's SPH and gspm's GSPM in
//! turn, so that the ratios of one round share the machine's load of that moment.

use super::c_loop::CLoop;
use crate::methods::{Method, Scheme};
use crate::neighbors::SearchMethod;
use crate::problems::riemann_tube::{Layout, PAPER_DT, PAPER_H, RiemannScene};

/// The smoothing length in particle spacings of the C loop's runs and of gspm's beside them
/// (the C loop's choice: the paper's tube has it on its dense side).
pub const H_OVER_DX: f64 = 8.0;

/// Paired rounds per N: `1 - 2 / 2^5 = 93.8 %` coverage of a ratio's median.
pub const ROUNDS: usize = 5;

/// Pair interactions per timed run, about: the steps of a run are this over the pairs of a
/// step, within [`MIN_STEPS`] and [`MAX_STEPS`].
const PAIRS_PER_RUN: f64 = 4e7;
/// The fewest timed steps of a run.
const MIN_STEPS: usize = 5;
/// The most timed steps of a run.
const MAX_STEPS: usize = 200;

/// Seconds per pair interaction of each round at one N.
#[derive(Debug, Clone, PartialEq)]
pub struct OneCore {
    /// Particles.
    pub n: usize,
    /// The C loop's seconds per pair, per round, or why it was not measured.
    pub c_loop: Result<Vec<f64>, String>,
    /// gspm's SPH whole step, per round.
    pub sph: Vec<f64>,
    /// gspm's GSPM whole step, per round.
    pub gspm: Vec<f64>,
    /// The timed steps a run asks for.
    pub steps: usize,
    /// The fewest timed steps an SPH run completed over the rounds (fewer than `steps` when
    /// its flow breaks down first: its figure is then over the steps before the breakdown).
    pub sph_steps: usize,
    /// The same for GSPM.
    pub gspm_steps: usize,
}

/// The paper's shock tube on `n` evenly spaced particles with `h` = [`H_OVER_DX`] spacings
/// and the paper's ratio of `dt` to `h`.
pub fn even_tube(n: usize) -> RiemannScene {
    let paper = RiemannScene::paper(1);
    let dx = (paper.domain.1 - paper.domain.0) / n as f64;
    let h = H_OVER_DX * dx;
    RiemannScene {
        layout: Layout::Even { n },
        h,
        dt: h * PAPER_DT / PAPER_H,
        ..paper
    }
}

/// Timed steps of a run at `n` particles.
fn steps_at(n: usize) -> usize {
    let pairs_per_step = 2.0 * H_OVER_DX * n as f64;
    ((PAIRS_PER_RUN / pairs_per_step).round() as usize).clamp(MIN_STEPS, MAX_STEPS)
}

/// How the steps of a run are chosen, for the report.
pub fn steps_text() -> String {
    format!(
        "{PAIRS_PER_RUN:e} pair interactions' worth of timed steps a run, {MIN_STEPS} to {MAX_STEPS}"
    )
}

/// gspm's whole step per pair interaction at `n` with `scheme`, one run, in the current pool,
/// and the timed steps it completed.
fn gspm_per_pair(n: usize, scheme: Scheme, steps: usize) -> (f64, usize) {
    let scene = even_tube(n);
    let timing = super::seconds_per_step(
        &scene,
        Method::paper(scheme),
        SearchMethod::Sorted,
        steps,
        1,
    );
    (timing.seconds / timing.pairs.max(1) as f64, timing.steps)
}

/// [`ROUNDS`] rounds at each of `ns`, in a pool of one thread; `c_loop` is the built loop or
/// why there is none.
pub fn measure(ns: &[usize], c_loop: &Result<CLoop, String>) -> Vec<OneCore> {
    super::pool(1).install(|| {
        ns.iter()
            .map(|&n| {
                let steps = steps_at(n);
                let mut c_times: Result<Vec<f64>, String> = match c_loop {
                    Ok(_) => Ok(Vec::new()),
                    Err(why) => Err(why.clone()),
                };
                let (mut sph, mut gspm) = (Vec::new(), Vec::new());
                let (mut sph_steps, mut gspm_steps) = (steps, steps);
                for _ in 0..ROUNDS {
                    if let (Ok(built), Ok(times)) = (c_loop, &mut c_times) {
                        match built.ns_per_pair(n, H_OVER_DX, steps) {
                            Ok(ns) => times.push(ns * 1e-9),
                            Err(why) => c_times = Err(why),
                        }
                    }
                    let (per_pair, taken) = gspm_per_pair(n, Scheme::Sph, steps);
                    sph.push(per_pair);
                    sph_steps = sph_steps.min(taken);
                    let (per_pair, taken) = gspm_per_pair(n, Scheme::Gspm, steps);
                    gspm.push(per_pair);
                    gspm_steps = gspm_steps.min(taken);
                }
                OneCore {
                    n,
                    c_loop: c_times,
                    sph,
                    gspm,
                    steps,
                    sph_steps,
                    gspm_steps,
                }
            })
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_even_tube_has_the_c_loops_spacing_and_smoothing_length() {
        let scene = even_tube(6400);
        let p = scene.particles();
        assert_eq!(p.len(), 6400);
        let dx = p.x[1] - p.x[0];
        assert!((p.h[0] / dx - H_OVER_DX).abs() < 1e-9, "{}", p.h[0] / dx);
        // the paper's dt / h
        assert!((scene.dt / scene.h - PAPER_DT / PAPER_H).abs() < 1e-15);
    }

    #[test]
    fn runs_are_long_enough_and_bounded() {
        assert_eq!(steps_at(6400), MAX_STEPS);
        assert_eq!(steps_at(1_000_000), MIN_STEPS);
        assert_eq!(steps_at(102_400), 24);
    }
}
