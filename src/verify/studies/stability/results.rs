//! What the stability study finds, typed: every run's class arranged by problem, variant, sweep
//! and swept value, with the fractions, first failures, counts and summaries the report
//! sections show. [`Results::of`] computes it all from the runs' outcomes, each section's part
//! by a constructor in that section's file (`Intro::of` in `intro.rs`, `Counts::of` in
//! `metrics.rs`, `VariantSummary::of` in `summary.rs`, `FirstFailing::of` in
//! `first_failing.rs`); the sections' render functions only format it.

use super::problems::Sweep;
use super::runs::{Outcome, Point, fraction};
use super::{Outcomes, SweepPoints};
use crate::evaluation::classification::ClassCounts;
use crate::measure::stability::{Breakdown, RunClass};
use std::collections::BTreeMap;

/// The results of the stability study.
#[derive(Debug, Clone)]
pub struct Results {
    /// Over every run (each once).
    pub(super) counts: Counts,
    /// What the introduction quotes.
    pub(super) intro: Intro,
    /// The problems, in the catalog's order.
    pub(super) problems: Vec<ProblemFacts>,
    /// The variants: every family and its twin.
    pub(super) variants: Vec<VariantFacts>,
    /// Per problem, per variant (indices of `problems` and `variants`).
    pub(super) pairs: Vec<Vec<Pair>>,
    /// Per problem and sweep, GSPM's ok fraction minus SPH's, where both variants run.
    pub(super) gspm_minus_sph: Option<Vec<BTreeMap<Sweep, f64>>>,
}

/// A problem and its base setting, as the tables show them.
#[derive(Debug, Clone)]
pub(super) struct ProblemFacts {
    pub(super) name: String,
    pub(super) particles: usize,
    pub(super) t_end: f64,
    /// The exact solution's fastest signal.
    pub(super) c_max: f64,
    /// The reference spacing of `h/dx`.
    pub(super) dx: f64,
    pub(super) h: f64,
    pub(super) dt: f64,
    pub(super) base_cfl: f64,
    pub(super) base_h_over_dx: f64,
    /// The measurement window at `t_end`.
    pub(super) window: (f64, f64),
}

/// A variant: its name, its family and what it comes to over every problem.
#[derive(Debug, Clone)]
pub(super) struct VariantFacts {
    pub(super) name: String,
    /// The index of its family in the parameters' `families`.
    pub(super) family: usize,
    /// How many problems' base runs broke down.
    pub(super) broken_problems: usize,
    /// Over every run of the variant.
    pub(super) summary: VariantSummary,
}

/// One variant on one problem: its base run and its sweeps.
#[derive(Debug, Clone)]
pub(super) struct Pair {
    pub(super) base: Outcome,
    pub(super) sweeps: BTreeMap<Sweep, SweepResult>,
}

/// One sweep of one variant on one problem.
#[derive(Debug, Clone)]
pub(super) struct SweepResult {
    /// A point per swept value, ascending.
    pub(super) points: Vec<Point>,
    /// The fraction of its runs that did not break down.
    pub(super) survived: f64,
    /// The fraction of its runs that were ok.
    pub(super) ok_fraction: f64,
    /// The first value whose worst run broke down (the CFL and disorder sweeps only: the
    /// h/dx sweep fails in both directions from its base, [`SweepResult::first_failing`]).
    pub(super) first_breakdown: Option<f64>,
    /// Where the sweep first fails, scanning from the base.
    pub(super) first_failing: FirstFailing,
}

/// What the introduction quotes besides the parameters.
#[derive(Debug, Clone)]
pub(super) struct Intro {
    /// The TV excess of the base runs of `gspm` and of `sph` on the shock tube.
    pub(super) measured_tv: [MeasuredTv; 2],
    /// The paper's `h` over the shock tube's coarsest spacing.
    pub(super) paper_h_over_dx: f64,
    /// The overshoot and undershoot at every jump, in %, that add up to the TV limit.
    pub(super) overshoot_percent: f64,
}

/// The TV excess of a variant's base run on the shock tube.
#[derive(Debug, Clone, Copy)]
pub(super) enum MeasuredTv {
    /// The shock tube or the variant is not in this run of the study.
    Absent,
    /// The run broke down.
    Failed,
    /// The run's TV excess of rho.
    Excess(f64),
}

/// How many runs there were, and how many were ok, oscillatory, broke down and panicked.
#[derive(Debug, Clone, Copy)]
pub(super) struct Counts {
    pub(super) total: usize,
    pub(super) ok: usize,
    pub(super) oscillatory: usize,
    pub(super) broke_down: usize,
    /// Runs in none of the three classes.
    pub(super) unclassified: usize,
    pub(super) panics: usize,
    /// Runs that reached t_end through local particle swaps.
    pub(super) swapped: usize,
}

/// One variant over every run of every sweep and problem (each run once).
#[derive(Debug, Clone)]
pub(super) struct VariantSummary {
    /// Its runs by class.
    pub(super) counts: ClassCounts,
    /// The causes of its breakdowns with how many runs each stopped, the most frequent first.
    pub(super) causes: Vec<(&'static str, usize)>,
    /// The problems whose base run did not break down.
    pub(super) survived_base: Vec<String>,
}

/// Where a sweep first fails.
#[derive(Debug, Clone)]
pub(super) enum FirstFailing {
    /// The base setting itself broke down.
    AtBase(Failing),
    /// The h/dx sweep, scanned from the base outwards: towards the smallest value `lo` and
    /// towards the largest `hi`.
    BothWays {
        smaller: Scan,
        larger: Scan,
        lo: f64,
        hi: f64,
    },
    /// A sweep scanned upwards from its smallest value `lo` to its largest `hi`; `at_first`
    /// when the smallest value already broke down.
    Upwards {
        scan: Scan,
        at_first: bool,
        lo: f64,
        hi: f64,
    },
}

/// A scan over a sweep's points in one direction.
#[derive(Debug, Clone)]
pub(super) struct Scan {
    /// The first point that broke down.
    pub(super) breakdown: Option<Failing>,
    /// The first value that was oscillatory (before the breakdown, if any).
    pub(super) oscillatory: Option<f64>,
}

/// A swept value at which a run broke down.
#[derive(Debug, Clone)]
pub(super) struct Failing {
    pub(super) value: f64,
    /// The first run's breakdown.
    pub(super) breakdown: Option<Breakdown>,
    /// `(broke down, runs)` where the value has more than one run (seed).
    pub(super) seeds: Option<(usize, usize)>,
}

impl Results {
    /// Everything the report shows, from every run's outcome.
    pub(super) fn of(o: &Outcomes) -> Self {
        let all_points = o.points();
        let pairs: Vec<Vec<Pair>> = all_points
            .into_iter()
            .enumerate()
            .map(|(pi, per_variant)| {
                let base_h_over_dx = o.problems[pi].1.base_h_over_dx;
                per_variant
                    .into_iter()
                    .enumerate()
                    .map(|(vi, sweeps)| Pair {
                        base: o.base(pi, vi).clone(),
                        sweeps: sweeps
                            .into_iter()
                            .map(|(sweep, points)| {
                                (sweep, sweep_result(sweep, points, base_h_over_dx))
                            })
                            .collect(),
                    })
                    .collect()
            })
            .collect();
        let problems = o
            .problems
            .iter()
            .map(|(name, pr)| ProblemFacts {
                name: name.clone(),
                particles: pr.scene.particle_count(),
                t_end: pr.scene.t_end,
                c_max: pr.c_max,
                dx: pr.dx,
                h: pr.scene.h,
                dt: pr.scene.dt,
                base_cfl: pr.base_cfl,
                base_h_over_dx: pr.base_h_over_dx,
                window: pr.scene.window(pr.scene.t_end),
            })
            .collect();
        let variants = o
            .variants
            .iter()
            .enumerate()
            .map(|(vi, (name, _, family))| VariantFacts {
                name: name.clone(),
                family: *family,
                broken_problems: (0..o.problems.len())
                    .filter(|&pi| o.base(pi, vi).class.class == RunClass::BrokeDown)
                    .count(),
                summary: VariantSummary::of(o, vi),
            })
            .collect();
        Self {
            counts: Counts::of(o.results.values()),
            intro: Intro::of(o),
            gspm_minus_sph: gspm_minus_sph(o, &pairs),
            problems,
            variants,
            pairs,
        }
    }
}

/// The sweep `sweep` of a problem whose base h/dx is `base_h_over_dx`, from its points.
fn sweep_result(sweep: Sweep, points: SweepPoints, base_h_over_dx: f64) -> SweepResult {
    SweepResult {
        survived: fraction(&points, |c| c != RunClass::BrokeDown),
        ok_fraction: fraction(&points, |c| c == RunClass::Ok),
        first_breakdown: (sweep != Sweep::HOverDx)
            .then(|| {
                points
                    .iter()
                    .find(|pt| pt.worst == RunClass::BrokeDown)
                    .map(|pt| pt.value)
            })
            .flatten(),
        first_failing: FirstFailing::of(sweep, &points, base_h_over_dx),
        points,
    }
}

/// Per problem and sweep, GSPM's ok fraction minus SPH's, when both are variants.
fn gspm_minus_sph(o: &Outcomes, pairs: &[Vec<Pair>]) -> Option<Vec<BTreeMap<Sweep, f64>>> {
    let index = |name: &str| o.variants.iter().position(|(n, _, _)| n == name);
    let (g, sph) = (index("gspm")?, index("sph")?);
    Some(
        pairs
            .iter()
            .map(|per_variant| {
                Sweep::ALL
                    .into_iter()
                    .map(|sweep| {
                        let ok = |vi: usize| per_variant[vi].sweeps[&sweep].ok_fraction;
                        (sweep, ok(g) - ok(sph))
                    })
                    .collect()
            })
            .collect(),
    )
}
