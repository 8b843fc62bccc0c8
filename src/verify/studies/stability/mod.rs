//! The stability study: where each scheme fails and why.
//!
//! On the paper's shock tube and Toro's tests 1-5, every scheme variant is run with and without
//! artificial viscosity over three one-at-a-time sweeps around the problem's base setting:
//!
//! - **CFL number** `C`: `dt = t_end / ceil(t_end c_max / (C h))`, i.e. the largest step of
//!   Courant number at most `C` that lands on `t_end`, where `c_max` is the exact solution's
//!   fastest signal, `max |u| + c` over the left, right and both star states (which bounds every
//!   wave speed, shocks included).
//! - **h/dx**: `h` over the coarsest initial spacing (the shock tube's right side, 0.0075; the
//!   even spacing of a Toro test), at the base CFL number (so `dt` scales with `h`).
//! - **Disorder** `delta`: positions jittered by `delta` times the local spacing with seeded
//!   random numbers, masses kept so the densities follow the layout
//!   ([`crate::problems::disorder`]), at the base CFL number and `h`.
//!
//! The base setting is the scene's own (the shock tube: the paper's `h = 0.015`, `dt = 0.005`;
//! a Toro test: `h = 1.5 dx` and its step). A family listed in `step_divisors` (and its twin)
//! runs every setting at that setting's step divided by its factor, as in the shock-tube
//! study: the sweeps keep their nominal `C`. Every run is classified by
//! [`crate::evaluation::classification::classify`]. Runs are independent and deterministic, so the
//! results do not depend on the number of threads.
//!
//! Evaluating the study ([`Results::of`]) arranges the runs' outcomes by problem, variant,
//! sweep and value and computes everything the report shows (the points' worst classes, the
//! fractions, where each sweep first fails, the counts and summaries); each section's file
//! only formats it.

use super::{StudyError, StudyResult, StudyRuns};
use crate::measure::stability::short;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::report::Report;
use first_failing::first_failing_section;
use intro::intro;
use maps::maps_section;
use metrics::{problem_metrics, run_counts, variant_metrics};
pub use params::Params;
use params::{check_params, seeds_of, sweep_values, variants_of};
use problems::{Problem, Setting, Sweep, problem, same};
use rayon::prelude::*;
pub use results::Results;
pub use runs::nan_tokens;
use runs::{Kept, Outcome, Point, SettingRun, setting_run};
use std::collections::BTreeMap;
use summary::{base_section, summary_section};

mod findings;
mod first_failing;
mod intro;
mod maps;
mod metrics;
mod params;
mod problems;
mod results;
mod runs;
mod summary;

/// The physical bounds' factor and energy-drift limit (in %) as the report writes them.
fn bound_words() -> (String, String) {
    use crate::integrator::bounds::{BOUND_FACTOR, MAX_ENERGY_DRIFT};
    (short(BOUND_FACTOR), short(100.0 * MAX_ENERGY_DRIFT))
}

/// The study of kind `stability`.
pub struct Stability;

inventory::submit! { super::Kind::of::<Stability>() }

impl super::Study for Stability {
    const KIND: &'static str = "stability";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        check_params(p)?;
        p.step_divisors.validate()?;
        variants_of(p)?;
        for name in &p.problems {
            problem(*name, p.toro_per_unit)?;
        }
        Ok(())
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let (problems, variants) = (problems_of(p)?, variants_of(p)?);
        Ok(jobs(p, &problems, &variants)
            .iter()
            .map(|(k, s)| {
                job_run(p, &problems, &variants, k, s).planned(&problems[k.0].1, p.tv_limit)
            })
            .collect())
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        // both were checked by `validate` when the catalog loaded
        let problems: Vec<String> = p.problems.iter().map(|n| n.name().to_string()).collect();
        let variants: Vec<String> = variants_of(p)
            .map(|v| v.into_iter().map(|(name, _, _)| name).collect())
            .unwrap_or_default();
        metrics::declared(&mut m, &problems, &variants);
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        Ok(Results::of(&Outcomes::read(p, runs)?))
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        render(p, results)
    }

    fn findings(_: &Params, name: &str, results: &Results) -> Vec<super::Finding> {
        findings::findings(name, results)
    }
}

/// A run's identity: problem, variant and [`Setting::key`].
type JobKey = (usize, usize, (u64, u64, u64, u64));

/// A scheme variant: its name, options and the index of its family.
type Variant = (String, Method, usize);

/// The points of one sweep.
type SweepPoints = Vec<Point>;

/// The problems, variants and the outcome of every run (each once), which
/// [`Results::of`] arranges and classifies.
struct Outcomes<'a> {
    p: &'a Params,
    problems: Vec<(String, Problem)>,
    variants: Vec<Variant>,
    results: BTreeMap<JobKey, Outcome>,
}

/// The study's problems, by name.
fn problems_of(p: &Params) -> Result<Vec<(String, Problem)>, StudyError> {
    p.problems
        .iter()
        .map(|n| problem(*n, p.toro_per_unit).map(|pr| (n.name().to_string(), pr)))
        .collect()
}

/// Every run of the study, once: per problem and variant, the base setting and every point of
/// every sweep (a point that is the base is the base run).
fn jobs(
    p: &Params,
    problems: &[(String, Problem)],
    variants: &[Variant],
) -> BTreeMap<JobKey, Setting> {
    let mut jobs: BTreeMap<JobKey, Setting> = BTreeMap::new();
    for (pi, (_, pr)) in problems.iter().enumerate() {
        for vi in 0..variants.len() {
            jobs.insert((pi, vi, pr.base().key()), pr.base());
            for sweep in Sweep::ALL {
                for &value in sweep_values(p, sweep) {
                    for seed in seeds_of(p, sweep, value) {
                        let s = pr.setting(sweep, value, seed);
                        jobs.insert((pi, vi, s.key()), s);
                    }
                }
            }
        }
    }
    jobs
}

/// The run of job `key` at setting `s`: its variant's options, at its family's step divisor.
fn job_run(
    p: &Params,
    problems: &[(String, Problem)],
    variants: &[Variant],
    &(pi, vi, _): &JobKey,
    s: &Setting,
) -> SettingRun {
    let (_, options, family) = &variants[vi];
    let divisor = p.step_divisors.of(&p.families[*family]);
    setting_run(&problems[pi].1, *options, s, divisor)
}

impl<'a> Outcomes<'a> {
    /// Every job's outcome, from its run's result in `runs` (measured in parallel; each
    /// outcome depends on its run alone).
    fn read(p: &'a Params, runs: &StudyRuns) -> Result<Self, StudyError> {
        let problems = problems_of(p)?;
        let variants = variants_of(p)?;
        let list: Vec<_> = jobs(p, &problems, &variants).into_iter().collect();
        let outcomes: Vec<Outcome> = list
            .par_iter()
            .map(|(k, s)| {
                let run = job_run(p, &problems, &variants, k, s);
                let planned = run.planned(&problems[k.0].1, p.tv_limit);
                let kept: Kept = runs.measurement(&planned)?;
                kept.outcome().map_err(|e| {
                    StudyError::Run(crate::pipeline::UndeclaredRun::Kept {
                        run: planned.line(),
                        read: format!("a stability outcome that does not read ({e})"),
                    })
                })
            })
            .collect::<Result<_, StudyError>>()?;
        let results = list.into_iter().map(|(k, _)| k).zip(outcomes).collect();
        Ok(Self {
            p,
            problems,
            variants,
            results,
        })
    }

    /// The base run of problem `pi` with variant `vi`.
    fn base(&self, pi: usize, vi: usize) -> &Outcome {
        &self.results[&(pi, vi, self.problems[pi].1.base().key())]
    }

    /// Per problem and variant: the sweeps' points, classified.
    fn points(&self) -> Vec<Vec<BTreeMap<Sweep, SweepPoints>>> {
        let p = self.p;
        let mut all_points = Vec::new();
        for (pi, (_, pr)) in self.problems.iter().enumerate() {
            let mut per_variant = Vec::new();
            for vi in 0..self.variants.len() {
                let mut sweeps = BTreeMap::new();
                for sweep in Sweep::ALL {
                    let base_value = match sweep {
                        Sweep::Cfl => pr.base_cfl,
                        Sweep::HOverDx => pr.base_h_over_dx,
                        Sweep::Disorder => 0.0,
                    };
                    let points: SweepPoints = sweep_values(p, sweep)
                        .iter()
                        .map(|&value| {
                            let runs = seeds_of(p, sweep, value)
                                .into_iter()
                                .map(|seed| {
                                    let key = (pi, vi, pr.setting(sweep, value, seed).key());
                                    self.results[&key].clone()
                                })
                                .collect();
                            Point::of(value, runs, same(value, base_value))
                        })
                        .collect();
                    sweeps.insert(sweep, points);
                }
                per_variant.push(sweeps);
            }
            all_points.push(per_variant);
        }
        all_points
    }
}

/// Format the results: metrics, markdown, charts and golden values.
fn render(p: &Params, results: &Results) -> StudyResult {
    let mut r = Report::new();
    run_counts(&mut r, &results.counts);
    r.push(&intro(p, results));
    problem_metrics(&mut r, results);
    variant_metrics(&mut r, results);
    maps_section(&mut r, p, results);
    first_failing_section(&mut r, p, results);
    base_section(&mut r, results);
    summary_section(&mut r, results);
    // the report's own text, checked as written: a number it could not show
    let nan = nan_tokens(&r.markdown) as f64;
    r.metric(metrics::NAN_TOKENS, nan);
    r.finish()
}

/// A table with a row per variant and a column per problem, after the variant's name.
fn variant_rows(results: &Results, cell: impl Fn(usize, usize) -> String) -> Vec<Vec<String>> {
    results
        .variants
        .iter()
        .enumerate()
        .map(|(vi, v)| {
            std::iter::once(format!("`{}`", v.name))
                .chain((0..results.problems.len()).map(|pi| cell(pi, vi)))
                .collect()
        })
        .collect()
}

fn joined_by(items: impl Iterator<Item = String>, sep: &str) -> String {
    items.collect::<Vec<_>>().join(sep)
}

#[cfg(test)]
mod tests {

    use super::*;
    use crate::pipeline::{Plan, Runs};
    use crate::run::SceneName;
    use crate::verify::studies::Study as _;

    /// The study's runs planned and run on their own, then `evaluate` of them (every declared
    /// run read).
    fn alone<T>(p: &Params, evaluate: impl FnOnce(&StudyRuns) -> T) -> T {
        let declared = <Stability as super::super::Study>::plan(p, "stability").unwrap();
        let mut plan = Plan::new();
        plan.add("stability", &declared);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&declared);
        let out = evaluate(&view);
        assert_eq!(view.unread(), 0);
        out
    }

    #[test]
    fn a_listed_family_and_its_twin_run_at_the_divided_step() {
        let p = Params {
            // two rarefactions: every variant reaches t_end, so its steps are all its steps
            problems: vec![SceneName::Toro2],
            toro_per_unit: 40,
            families: vec!["sph".parse().unwrap(), "gspm".parse().unwrap()],
            cfl: vec![0.3],
            h_over_dx: vec![2.0],
            disorder: vec![0.0],
            step_divisors: toml::from_str("sph = 4").unwrap(),
            ..Params::default()
        };
        let results = alone(&p, |runs| {
            Stability::evaluate(&p, "stability", runs).unwrap()
        });
        let steps: Vec<(&str, usize)> = (0..results.variants.len())
            .map(|vi| {
                (
                    results.variants[vi].name.as_str(),
                    results.pairs[0][vi].base.steps,
                )
            })
            .collect();
        // the scene's steps, four times over for sph and sph-noav only
        let base = results.problems[0].t_end / results.problems[0].dt;
        let base = base.round() as usize;
        assert_eq!(
            steps,
            [
                ("sph", 4 * base),
                ("sph-noav", 4 * base),
                ("gspm", base),
                ("gspm+av", base)
            ]
        );
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let p = Params {
            problems: vec![SceneName::ShockTube, SceneName::Toro1],
            families: vec!["sph".parse().unwrap()],
            toro_per_unit: 40,
            cfl: vec![0.2, 1.5],
            h_over_dx: vec![0.75, 2.0],
            disorder: vec![0.0, 0.5],
            seeds: vec![1, 2],
            tv_limit: 0.25,
            step_divisors: Default::default(),
        };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| alone(&p, |runs| Stability::run(&p, "stability", runs).unwrap()));
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| alone(&p, |runs| Stability::run(&p, "stability", runs).unwrap()));
        assert_eq!(one.golden, two.golden);
        assert_eq!(one.metrics, two.metrics);
        assert_eq!(one.markdown, two.markdown);
        assert_eq!(one.metrics["runs.unclassified"], 0.0);
    }
}
