//! One run of a setting (planned for the pipeline) and its classified outcome, and the points
//! of a sweep (its runs at one swept value).

use super::problems::{Problem, Setting};
use crate::evaluation::classification::{self, ClassCounts, classify};
use crate::failure::FailureCause;
use crate::integrator::TimeStep;
use crate::integrator::run::{RunRecord, RunSpec};
use crate::measure::stability::{Breakdown, Classification, NO_STATE_CAUSE, PANIC_CAUSE, RunClass};
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::pipeline::{PlannedRun, RunOf, RunResult, exact, exact_option};
use crate::problems::Problem as _;
use crate::problems::disorder::jitter;
use crate::problems::riemann_tube::measure::{measure, total_variation};
use crate::problems::riemann_tube::{RiemannScene, exact_bounds};
use crate::report::round6;
use serde::{Deserialize, Serialize};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The result of one run.
#[derive(Debug, Clone)]
pub(super) struct Outcome {
    pub(super) class: Classification,
    pub(super) l1_rho: Option<f64>,
    pub(super) steps: usize,
    /// Steps that ended with particles locally swapped (counted by the tangled-particle
    /// policy, `src/integrator/crossings.rs`; not a breakdown).
    pub(super) swapped_steps: usize,
}

/// An [`Outcome`] as a run's record keeps it: every number exact, the class and the cause by
/// name.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Kept {
    class: String,
    #[serde(with = "exact_option")]
    tv_excess: Option<f64>,
    #[serde(with = "exact")]
    tv_limit: f64,
    cause: Option<String>,
    #[serde(with = "exact_option")]
    time: Option<f64>,
    #[serde(with = "exact_option")]
    l1_rho: Option<f64>,
    steps: usize,
    swapped_steps: usize,
}

impl Kept {
    fn of(o: &Outcome) -> Self {
        let c = &o.class;
        Self {
            class: c.class.name().into(),
            tv_excess: c.tv_excess,
            tv_limit: c.tv_limit,
            cause: c.breakdown.as_ref().map(|b| b.cause.into()),
            time: c.breakdown.as_ref().and_then(|b| b.time),
            l1_rho: o.l1_rho,
            steps: o.steps,
            swapped_steps: o.swapped_steps,
        }
    }

    /// The outcome kept; a class or cause this gspm does not name is an error.
    pub(super) fn outcome(&self) -> Result<Outcome, String> {
        let class = [RunClass::Ok, RunClass::Oscillatory, RunClass::BrokeDown]
            .into_iter()
            .find(|c| c.name() == self.class)
            .ok_or_else(|| format!("unknown run class '{}'", self.class))?;
        let breakdown = match &self.cause {
            None => None,
            Some(cause) => Some(Breakdown {
                cause: cause_named(cause)?,
                time: self.time,
            }),
        };
        Ok(Outcome {
            class: Classification {
                class,
                tv_excess: self.tv_excess,
                tv_limit: self.tv_limit,
                breakdown,
            },
            l1_rho: self.l1_rho,
            steps: self.steps,
            swapped_steps: self.swapped_steps,
        })
    }
}

/// The cause of a breakdown by its name: a [`FailureCause`]'s, or the harness's own.
fn cause_named(name: &str) -> Result<&'static str, String> {
    match name {
        PANIC_CAUSE => Ok(PANIC_CAUSE),
        NO_STATE_CAUSE => Ok(NO_STATE_CAUSE),
        _ => FailureCause::named(name)
            .map(FailureCause::name)
            .ok_or_else(|| format!("unknown breakdown cause '{name}'")),
    }
}

/// One run of a setting: its spec (the scene's particles, jittered by the setting's
/// disorder, and its step divided by the family's divisor) and how its record is measured.
pub(super) struct SettingRun {
    spec: RunSpec,
    measuring: Measuring,
    /// The runner's own parameters, as exact text.
    settings: String,
}

/// What the measurement of a setting's run needs besides the record.
#[derive(Clone)]
struct Measuring {
    scene: RiemannScene,
    /// The measurement window at `t_end`.
    window: (f64, f64),
    /// The disorder's own variation of rho in the window, beyond the initial jump.
    noise_tv: f64,
}

/// The run of `options` at setting `s` of problem `p`, its step divided by `divisor`.
pub(super) fn setting_run(p: &Problem, options: Method, s: &Setting, divisor: f64) -> SettingRun {
    let scene = p.scene(s);
    let mut initial = scene.particles();
    let mut noise_tv = 0.0;
    let window = scene.window(scene.t_end);
    if s.disorder > 0.0 {
        let before = initial.clone();
        initial = jitter(&before, s.disorder, s.seed).expect("validated disorder fraction");
        // the disorder's own variation of rho in the window, beyond the initial jump
        let inside: Vec<usize> = (0..initial.len())
            .filter(|&i| initial.x[i] >= window.0 && initial.x[i] <= window.1)
            .collect();
        let rho: Vec<f64> = inside.iter().map(|&i| initial.rho[i]).collect();
        let nominal: Vec<f64> = inside.iter().map(|&i| before.rho[i]).collect();
        noise_tv = (total_variation(&rho) - total_variation(&nominal)).max(0.0);
    }
    let spec = RunSpec {
        initial,
        options,
        time_step: TimeStep::Fixed(scene.dt / divisor),
        t_end: scene.t_end,
        snapshots: vec![],
        search: SearchMethod::Sorted,
        record_budgets: false,
        bounds: Some(exact_bounds(&p.sol, scene.gamma)),
    };
    let settings = format!("{scene:?}; disorder {:?}; seed {}", s.disorder, s.key().3);
    SettingRun {
        spec,
        measuring: Measuring {
            scene,
            window,
            noise_tv,
        },
        settings,
    }
}

impl SettingRun {
    /// The run as the pipeline plans it (runner `jittered`), measured as it ends into its
    /// [`Outcome`] on problem `p` with the limit `tv_limit` (its record keeps only that).
    pub(super) fn planned(&self, p: &Problem, tv_limit: f64) -> PlannedRun {
        let m = &self.measuring;
        let of = RunOf {
            runner: "jittered",
            problem: m.scene.scene_name(),
            settings: self.settings.clone(),
        };
        let scene = m.scene.clone();
        let what = format!(
            "stability outcome: solution {:?}; tv limit {tv_limit:?}; window {:?}; disorder tv {:?}",
            p.sol, m.window, m.noise_tv
        );
        let (m, p) = (m.clone(), p.clone());
        PlannedRun::plain(of, self.spec.clone(), move || scene.material()).measured(
            what,
            move |result| {
                let outcome = m.outcome(&p, result, tv_limit);
                serde_json::to_value(Kept::of(&outcome)).expect("an outcome serializes")
            },
        )
    }
}

impl Measuring {
    /// The classified outcome of the run's `result` on problem `p`: a run that panicked, or
    /// whose measurement panics, is [`classification::panicked`].
    fn outcome(&self, p: &Problem, result: &RunResult, tv_limit: f64) -> Outcome {
        let measured = result.as_ref().ok().and_then(|record| {
            catch_unwind(AssertUnwindSafe(|| self.measured(p, record, tv_limit))).ok()
        });
        measured.unwrap_or_else(|| Outcome {
            class: classification::panicked(tv_limit),
            l1_rho: None,
            steps: 0,
            swapped_steps: 0,
        })
    }

    /// TV excess (with the disorder's own variation allowed), L1 of rho and the class of
    /// `record`.
    fn measured(&self, p: &Problem, record: &RunRecord, tv_limit: f64) -> Outcome {
        let (scene, window) = (&self.scene, self.window);
        let mut limit = tv_limit;
        let mut tv = None;
        let mut l1 = None;
        if let Some(state) = &record.final_state {
            let m = measure(
                state,
                &p.sol,
                &scene.gas(),
                scene.x0,
                scene.t_end,
                (window, scene.nominal_h()),
            );
            // allow the variation the disorder itself put in, relative to the exact TV
            let mut xs: Vec<f64> = state
                .x
                .iter()
                .copied()
                .filter(|&x| x >= window.0 && x <= window.1)
                .collect();
            xs.sort_by(f64::total_cmp);
            let exact: Vec<f64> = xs
                .iter()
                .map(|&x| p.sol.sample_at(x, scene.x0, scene.t_end).rho)
                .collect();
            let tv_exact = total_variation(&exact);
            if tv_exact > 0.0 {
                limit += self.noise_tv / tv_exact;
            }
            tv = Some(m.tv_excess_rho);
            l1 = m.errors.get("rho").map(|e| e.l1).filter(|v| v.is_finite());
        }
        Outcome {
            class: classify(record, tv, limit),
            l1_rho: l1,
            steps: record.steps,
            swapped_steps: record.crossings.steps,
        }
    }
}

/// Runs at one swept value (one per seed where disorder > 0, else one) and what they add up
/// to, classified when the study is evaluated.
#[derive(Debug, Clone)]
pub(super) struct Point {
    pub(super) value: f64,
    pub(super) runs: Vec<Outcome>,
    /// The value is the problem's base setting.
    pub(super) base: bool,
    /// The worst class of the runs ([`classification::worst`]).
    pub(super) worst: RunClass,
    /// How many of the runs broke down.
    pub(super) broken: usize,
    /// The first run's breakdown, if any broke down.
    pub(super) first_breakdown: Option<Breakdown>,
}

impl Point {
    /// The runs `runs` at `value` (`base` when it is the base setting), classified.
    pub(super) fn of(value: f64, runs: Vec<Outcome>, base: bool) -> Self {
        let classes = || runs.iter().map(|o| &o.class);
        Self {
            value,
            worst: classification::worst(classes()),
            broken: ClassCounts::of(classes()).broke_down,
            first_breakdown: runs.iter().find_map(|o| o.class.breakdown.clone()),
            base,
            runs,
        }
    }

    /// Golden code: [`code`] per run, joined by `/`.
    pub(super) fn code(&self) -> String {
        self.runs.iter().map(code).collect::<Vec<_>>().join("/")
    }
}

/// Golden code of one run: `ok`, `osc` or `<cause letter>@<time>`.
pub(super) fn code(o: &Outcome) -> String {
    match (&o.class.class, &o.class.breakdown) {
        (RunClass::Ok, _) => "ok".to_string(),
        (RunClass::Oscillatory, _) => "osc".to_string(),
        (_, Some(b)) => match b.time {
            Some(t) => format!("{}@{}", b.code(), round6(t)),
            None => b.code().to_string(),
        },
        _ => "?".to_string(),
    }
}

/// The fraction of the runs of `points` whose class satisfies `f`.
pub(super) fn fraction(points: &[Point], f: impl Fn(RunClass) -> bool) -> f64 {
    classification::fraction(
        points.iter().flat_map(|p| p.runs.iter().map(|o| &o.class)),
        f,
    )
}

/// Count tokens that read as a non-number (`NaN`, `inf`) in report text.
pub fn nan_tokens(text: &str) -> usize {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|t| {
            let t = t.to_ascii_lowercase();
            t == "nan" || t == "inf" || t == "infinity"
        })
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_tokens_are_counted() {
        assert_eq!(nan_tokens("L1 NaN, inf | nan-ish |finance| 1e-3"), 3);
        assert_eq!(nan_tokens("failed, n/a"), 0);
    }
}
