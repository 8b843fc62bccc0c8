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
//! [`crate::measure::stability::classify`]. Runs are independent and deterministic, so the
//! results do not depend on the number of threads.

use super::{StudyError, StudyResult};
use crate::integrator::TimeStep;
use crate::integrator::run::RunSpec;
use crate::measure::stability::{Breakdown, Classification, RunClass, classify, short};
use crate::methods::{ArtificialViscosity, Method};
use crate::neighbors::SearchMethod;
use crate::problems::Problem as _;
use crate::problems::disorder::{MAX_FRACTION, OFFSET_RANGE, jitter};
use crate::problems::riemann_tube::cfl::{dt_at_cfl, fastest_signal};
use crate::problems::riemann_tube::measure::{TV_EXCESS_RHO, measure, total_variation};
use crate::problems::riemann_tube::{
    Layout, PAPER_H, PAPER_SPACING, RiemannScene, TORO_H_RATIO, exact_bounds,
};
use crate::report::class_grid::{Cell, ClassGrid, ColumnGroup, Row, RowGroup, render_grid};
use crate::report::{Report, round6, table};
use crate::riemann::exact::RiemannSolution;
use crate::run::SceneName;
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The physical bounds' factor and energy-drift limit (in %) as the report writes them.
fn bound_words() -> (String, String) {
    use crate::integrator::bounds::{BOUND_FACTOR, MAX_ENERGY_DRIFT};
    (short(BOUND_FACTOR), short(100.0 * MAX_ENERGY_DRIFT))
}

/// The study of kind `stability`.
pub struct Stability;

impl super::Study for Stability {
    const KIND: &'static str = "stability";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        check_params(p)?;
        p.step_divisors.validate()?;
        variants_of(p)?;
        for name in &p.problems {
            problem(name.name(), p.toro_per_unit)?;
        }
        Ok(())
    }

    fn run(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<StudyResult, StudyError> {
        run(p)
    }
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Problems: `shock-tube`, `toro-1` ... `toro-5`.
    pub problems: Vec<SceneName>,
    /// Scheme variants (names as `gspm run` writes them); each is also run with its artificial
    /// viscosity switched (on where the variant has none, off where it has).
    pub families: Vec<Method>,
    /// Particles per unit length of the Toro tests.
    pub toro_per_unit: usize,
    /// CFL numbers of the time-step sweep (ascending).
    pub cfl: Vec<f64>,
    /// `h / dx` values of the smoothing-length sweep (ascending).
    pub h_over_dx: Vec<f64>,
    /// Disorder fractions (ascending, in `[0, 1)`).
    pub disorder: Vec<f64>,
    /// Seeds of the disorder sweep (one run per seed and fraction > 0).
    pub seeds: Vec<u64>,
    /// The oscillation limit on the TV excess of `rho` (plus the initial disorder's own).
    pub tv_limit: f64,
    /// Families that run every setting at its step divided by a factor (their twins too).
    pub step_divisors: super::step_divisors::StepDivisors,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            problems: vec![SceneName::ShockTube],
            families: vec![
                Method::paper(crate::methods::Scheme::Sph),
                Method::paper(crate::methods::Scheme::Gspm),
            ],
            toro_per_unit: 100,
            cfl: vec![0.1, 0.2, 0.4, 0.8],
            h_over_dx: vec![1.0, 1.5, 2.0],
            disorder: vec![0.0, 0.3],
            seeds: vec![1],
            tv_limit: 0.25,
            step_divisors: Default::default(),
        }
    }
}

/// A problem with what its sweeps need.
#[derive(Debug, Clone)]
struct Problem {
    scene: RiemannScene,
    sol: RiemannSolution,
    /// Fastest signal of the exact solution.
    c_max: f64,
    /// Reference spacing of `h/dx`.
    dx: f64,
    /// The scene's own CFL number `dt c_max / h`.
    base_cfl: f64,
    /// The scene's own `h / dx`.
    base_h_over_dx: f64,
}

fn unknown_problem(name: &str) -> StudyError {
    StudyError::parameter(format!(
        "unknown problem '{name}' (shock-tube, toro-1 ... toro-5)"
    ))
}

/// Fewest particles per unit length accepted for a Toro test.
const MIN_TORO_PER_UNIT: usize = 20;

fn problem(name: &str, per_unit: usize) -> Result<Problem, StudyError> {
    let scene = if name == "shock-tube" {
        RiemannScene::paper(1)
    } else {
        let number = name
            .strip_prefix("toro-")
            .and_then(|n| n.parse::<usize>().ok())
            .ok_or_else(|| unknown_problem(name))?;
        if per_unit < MIN_TORO_PER_UNIT {
            return Err(StudyError::parameter(format!(
                "toro_per_unit = {per_unit} is below {MIN_TORO_PER_UNIT}"
            )));
        }
        RiemannScene::toro(number, per_unit).ok_or_else(|| unknown_problem(name))?
    };
    let sol = scene.exact().map_err(|source| StudyError::Riemann {
        case: name.to_string(),
        source,
    })?;
    let dx = match scene.layout {
        // the coarse right side of the 4:1 layout
        Layout::PaperUneven { k } => PAPER_SPACING.1 / k as f64,
        Layout::Even { n } => (scene.domain.1 - scene.domain.0) / n as f64,
    };
    let c_max = fastest_signal(&sol);
    Ok(Problem {
        base_cfl: scene.dt * c_max / scene.h,
        base_h_over_dx: scene.h / dx,
        scene,
        sol,
        c_max,
        dx,
    })
}

/// The three sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Sweep {
    Cfl,
    HOverDx,
    Disorder,
}

impl Sweep {
    const ALL: [Sweep; 3] = [Sweep::Cfl, Sweep::HOverDx, Sweep::Disorder];

    fn key(self) -> &'static str {
        match self {
            Sweep::Cfl => "cfl",
            Sweep::HOverDx => "h_over_dx",
            Sweep::Disorder => "disorder",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Sweep::Cfl => "CFL number C",
            Sweep::HOverDx => "h/dx",
            Sweep::Disorder => "disorder δ",
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Setting {
    cfl: f64,
    h_over_dx: f64,
    disorder: f64,
    seed: u64,
}

impl Setting {
    fn key(&self) -> (u64, u64, u64, u64) {
        (
            self.cfl.to_bits(),
            self.h_over_dx.to_bits(),
            self.disorder.to_bits(),
            if self.disorder == 0.0 { 0 } else { self.seed },
        )
    }
}

/// The same value up to round-off (a swept value that is the base is the base run).
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl Problem {
    fn base(&self) -> Setting {
        Setting {
            cfl: self.base_cfl,
            h_over_dx: self.base_h_over_dx,
            disorder: 0.0,
            seed: 0,
        }
    }

    /// The setting of `sweep` at `value` (and `seed`), snapped to the base where it equals it.
    fn setting(&self, sweep: Sweep, value: f64, seed: u64) -> Setting {
        let mut s = self.base();
        match sweep {
            Sweep::Cfl if !same(value, self.base_cfl) => s.cfl = value,
            Sweep::HOverDx if !same(value, self.base_h_over_dx) => s.h_over_dx = value,
            Sweep::Disorder if value > 0.0 => {
                s.disorder = value;
                s.seed = seed;
            }
            _ => {}
        }
        s
    }

    /// The scene of a setting: the base scene itself, or `h` and `dt` from the setting.
    fn scene(&self, s: &Setting) -> RiemannScene {
        let mut scene = self.scene.clone();
        if s.h_over_dx.to_bits() != self.base_h_over_dx.to_bits() {
            scene.h = s.h_over_dx * self.dx;
        }
        if s.cfl.to_bits() != self.base_cfl.to_bits()
            || s.h_over_dx.to_bits() != self.base_h_over_dx.to_bits()
        {
            scene.dt = dt_at_cfl(scene.t_end, self.c_max, s.cfl, scene.h);
        }
        scene
    }
}

/// A run's identity: problem, variant and [`Setting::key`].
type JobKey = (usize, usize, (u64, u64, u64, u64));

/// The result of one run.
#[derive(Debug, Clone)]
struct Outcome {
    class: Classification,
    l1_rho: Option<f64>,
    steps: usize,
    /// Steps that ended with particles locally swapped (counted by the tangled-particle
    /// policy, `src/integrator/crossings.rs`; not a breakdown).
    swapped_steps: usize,
}

/// Run `options` at setting `s` of problem `p`, its step divided by `divisor`.
fn run_setting(p: &Problem, options: Method, s: &Setting, divisor: f64, tv_limit: f64) -> Outcome {
    let attempt = catch_unwind(AssertUnwindSafe(|| {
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
        let record = crate::integrator::run::run(&spec, &scene.material());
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
                limit += noise_tv / tv_exact;
            }
            tv = Some(m.tv_excess_rho);
            l1 = m.errors.get("rho").map(|e| e.l1).filter(|v| v.is_finite());
        }
        Outcome {
            class: classify(&record, tv, limit),
            l1_rho: l1,
            steps: record.steps,
            swapped_steps: record.crossings.steps,
        }
    }));
    attempt.unwrap_or_else(|_| Outcome {
        class: Classification::panicked(tv_limit),
        l1_rho: None,
        steps: 0,
        swapped_steps: 0,
    })
}

/// A variant and its artificial-viscosity twin.
fn with_twin(options: Method) -> [(String, Method); 2] {
    let mut twin = options;
    twin.viscosity = match options.viscosity {
        Some(_) => None,
        None => Some(ArtificialViscosity::default()),
    };
    [(options.to_string(), options), (twin.to_string(), twin)]
}

/// Runs at one swept value: one per seed (disorder > 0) or one.
struct Point<'a> {
    value: f64,
    runs: Vec<&'a Outcome>,
    base: bool,
}

impl Point<'_> {
    fn worst(&self) -> RunClass {
        self.runs
            .iter()
            .map(|o| o.class.class)
            .max()
            .unwrap_or(RunClass::BrokeDown)
    }

    fn broken(&self) -> usize {
        self.runs
            .iter()
            .filter(|o| o.class.class == RunClass::BrokeDown)
            .count()
    }

    fn first_breakdown(&self) -> Option<&Breakdown> {
        self.runs.iter().find_map(|o| o.class.breakdown.as_ref())
    }

    /// Golden code: `ok`, `osc`, `<cause letter>@<time>` per run, joined by `/`.
    fn code(&self) -> String {
        self.runs
            .iter()
            .map(|o| match (&o.class.class, &o.class.breakdown) {
                (RunClass::Ok, _) => "ok".to_string(),
                (RunClass::Oscillatory, _) => "osc".to_string(),
                (_, Some(b)) => match b.time {
                    Some(t) => format!("{}@{}", b.code(), round6(t)),
                    None => b.code().to_string(),
                },
                _ => "?".to_string(),
            })
            .collect::<Vec<_>>()
            .join("/")
    }
}

/// What the first failing settings of a sweep are, as report text.
fn first_failing(sweep: Sweep, points: &[Point], base: f64) -> String {
    let describe = |pt: &Point| {
        let b = pt
            .first_breakdown()
            .map(|b| b.describe())
            .unwrap_or_default();
        let seeds = if pt.runs.len() > 1 {
            format!(", {}/{} seeds", pt.broken(), pt.runs.len())
        } else {
            String::new()
        };
        format!("**{}** ({b}{seeds})", short(pt.value))
    };
    let scan = |pts: &mut dyn Iterator<Item = &Point>| -> (Option<String>, Option<f64>) {
        let mut osc = None;
        for pt in pts {
            if pt.worst() == RunClass::BrokeDown {
                return (Some(describe(pt)), osc);
            }
            if pt.worst() == RunClass::Oscillatory && osc.is_none() {
                osc = Some(pt.value);
            }
        }
        (None, osc)
    };
    let osc_text = |osc: Option<f64>| {
        osc.map(|v| format!("; oscillatory from {}", short(v)))
            .unwrap_or_default()
    };
    if let Some(base_point) = points.iter().find(|p| p.base)
        && base_point.worst() == RunClass::BrokeDown
    {
        return format!("already at the base: {}", describe(base_point));
    }
    match sweep {
        Sweep::HOverDx => {
            let (down, osc_down) = scan(&mut points.iter().rev().filter(|p| p.value <= base));
            let (up, osc_up) = scan(&mut points.iter().filter(|p| p.value >= base));
            let part = |r: Option<String>, osc, dir: &str, end: f64| {
                format!(
                    "{dir}: {}{}",
                    r.unwrap_or_else(|| format!("none to {}", short(end))),
                    osc_text(osc)
                )
            };
            let lo = points.first().map(|p| p.value).unwrap_or(base);
            let hi = points.last().map(|p| p.value).unwrap_or(base);
            format!(
                "{}<br>{}",
                part(down, osc_down, "smaller h", lo),
                part(up, osc_up, "larger h", hi)
            )
        }
        _ => {
            let (b, osc) = scan(&mut points.iter());
            let hi = points.last().map(|p| p.value).unwrap_or(0.0);
            let at_first = points
                .first()
                .is_some_and(|p| p.worst() == RunClass::BrokeDown);
            match b {
                Some(text) if at_first => format!("{text}, already at the smallest value"),
                Some(text) => format!("{text}{}", osc_text(osc)),
                None => format!("none to {}{}", short(hi), osc_text(osc)),
            }
        }
    }
}

fn fraction(points: &[Point], f: impl Fn(&Outcome) -> bool) -> f64 {
    let all: Vec<&&Outcome> = points.iter().flat_map(|p| &p.runs).collect();
    if all.is_empty() {
        return 0.0;
    }
    all.iter().filter(|o| f(o)).count() as f64 / all.len() as f64
}

fn check_params(p: &Params) -> Result<(), StudyError> {
    let ascending = |name: &str, v: &[f64]| {
        if v.is_empty()
            || v.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            || v.iter().any(|x| !x.is_finite())
        {
            Err(StudyError::parameter(format!(
                "{name} must be a non-empty ascending list of finite numbers"
            )))
        } else {
            Ok(())
        }
    };
    ascending("cfl", &p.cfl)?;
    ascending("h_over_dx", &p.h_over_dx)?;
    ascending("disorder", &p.disorder)?;
    if p.cfl[0] <= 0.0 || p.h_over_dx[0] <= 0.0 {
        return Err(StudyError::parameter(
            "cfl and h_over_dx values must be positive",
        ));
    }
    if p.disorder[0] < 0.0 || *p.disorder.last().unwrap() >= MAX_FRACTION {
        return Err(StudyError::parameter(format!(
            "disorder fractions must be non-negative and below {MAX_FRACTION}"
        )));
    }
    if p.seeds.is_empty() {
        return Err(StudyError::parameter("seeds must not be empty"));
    }
    if !(p.tv_limit.is_finite() && p.tv_limit >= 0.0) {
        return Err(StudyError::parameter(
            "tv_limit must be a finite non-negative number",
        ));
    }
    if p.problems.is_empty() || p.families.is_empty() {
        return Err(StudyError::parameter(
            "problems and families must not be empty",
        ));
    }
    Ok(())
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

/// A scheme variant: its name, options and the index of its family.
type Variant = (String, Method, usize);

/// Per sweep, its points.
type Points<'a> = BTreeMap<Sweep, Vec<Point<'a>>>;

/// The values of a sweep.
fn sweep_values(p: &Params, sweep: Sweep) -> &[f64] {
    match sweep {
        Sweep::Cfl => &p.cfl,
        Sweep::HOverDx => &p.h_over_dx,
        Sweep::Disorder => &p.disorder,
    }
}

/// The seeds of a swept value: every seed for a disorder > 0, else one run.
fn seeds_of(p: &Params, sweep: Sweep, value: f64) -> Vec<u64> {
    if sweep == Sweep::Disorder && value > 0.0 {
        p.seeds.clone()
    } else {
        vec![0]
    }
}

/// Every family and its artificial-viscosity twin. Two families may share a twin (`sph` and
/// `sph+switch` both lose their viscosity to `sph-noav`): it is run once, for the first.
fn variants_of(p: &Params) -> Result<Vec<Variant>, StudyError> {
    let mut variants: Vec<Variant> = Vec::new();
    for (f, family) in p.families.iter().enumerate() {
        let [own, twin] = with_twin(*family);
        let seen = |name: &str, variants: &[Variant]| variants.iter().any(|(n, _, _)| n == name);
        if seen(&own.0, &variants) {
            return Err(StudyError::parameter(format!(
                "family '{}' appears twice (as a family or another's twin)",
                own.0
            )));
        }
        variants.push((own.0, own.1, f));
        if !seen(&twin.0, &variants) {
            variants.push((twin.0, twin.1, f));
        }
    }
    Ok(variants)
}

/// The problems, variants and the outcome of every run.
struct Study<'a> {
    p: &'a Params,
    problems: Vec<(String, Problem)>,
    variants: Vec<Variant>,
    results: BTreeMap<JobKey, Outcome>,
}

impl<'a> Study<'a> {
    /// Every point of every sweep, per problem and variant, run in parallel.
    fn run(p: &'a Params) -> Result<Self, StudyError> {
        let problems: Vec<(String, Problem)> = p
            .problems
            .iter()
            .map(|n| problem(n.name(), p.toro_per_unit).map(|pr| (n.name().to_string(), pr)))
            .collect::<Result<_, _>>()?;
        let variants = variants_of(p)?;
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
        let list: Vec<_> = jobs.into_iter().collect();
        let outcomes: Vec<Outcome> = list
            .par_iter()
            .map(|((pi, vi, _), s)| {
                let (_, options, family) = &variants[*vi];
                let divisor = p.step_divisors.of(&p.families[*family]);
                run_setting(&problems[*pi].1, *options, s, divisor, p.tv_limit)
            })
            .collect();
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

    /// Per problem and variant: the sweeps' points.
    fn points(&self) -> Vec<Vec<Points<'_>>> {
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
                    let points: Vec<Point> = sweep_values(p, sweep)
                        .iter()
                        .map(|&value| Point {
                            value,
                            runs: seeds_of(p, sweep, value)
                                .into_iter()
                                .map(|seed| {
                                    &self.results[&(pi, vi, pr.setting(sweep, value, seed).key())]
                                })
                                .collect(),
                            base: same(value, base_value),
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

    /// The TV excess of a variant's base run on the shock tube, as text.
    fn measured_tv(&self, variant: &str) -> String {
        let shock_tube = self.problems.iter().position(|(n, _)| n == "shock-tube");
        let found = shock_tube.zip(self.variants.iter().position(|(n, _, _)| n == variant));
        match found.map(|(pi, vi)| self.base(pi, vi)) {
            Some(o) => match o.class.tv_excess {
                Some(tv) => format!("{tv:+.3}"),
                None => "failed".into(),
            },
            None => "(not in this run)".into(),
        }
    }

    /// A table with a row per variant and a column per problem, after the variant's name.
    fn variant_rows(&self, cell: impl Fn(usize, usize, &Problem) -> String) -> Vec<Vec<String>> {
        self.variants
            .iter()
            .enumerate()
            .map(|(vi, (vname, _, _))| {
                std::iter::once(format!("`{vname}`"))
                    .chain(
                        self.problems
                            .iter()
                            .enumerate()
                            .map(|(pi, (_, pr))| cell(pi, vi, pr)),
                    )
                    .collect()
            })
            .collect()
    }
}

/// Run the study.
pub fn run(p: &Params) -> Result<StudyResult, StudyError> {
    let s = Study::run(p)?;
    let mut r = Report::new();
    let counts = run_counts(&mut r, &s.results);
    r.push(&intro(p, &s.problems, &s.variants, &|v| s.measured_tv(v)));
    let all_points = s.points();
    problem_metrics(&mut r, &s, &all_points);
    variant_metrics(&mut r, &s, &all_points);
    maps_section(&mut r, &s, &all_points);
    first_failing_section(&mut r, &s, &all_points);
    base_section(&mut r, &s);
    summary_section(&mut r, &s, counts);
    let nan = nan_tokens(&r.markdown) as f64;
    r.metric("report.nan_tokens", nan);
    Ok(r.finish())
}

/// How many runs there were, and how many were ok, oscillatory, broke down and panicked.
#[derive(Debug, Clone, Copy)]
struct Counts {
    total: usize,
    ok: usize,
    oscillatory: usize,
    broke_down: usize,
    panics: usize,
    /// Runs that reached t_end through local particle swaps.
    swapped: usize,
}

fn run_counts(r: &mut Report, results: &BTreeMap<JobKey, Outcome>) -> Counts {
    let count = |c: RunClass| results.values().filter(|o| o.class.class == c).count();
    let n = Counts {
        total: results.len(),
        ok: count(RunClass::Ok),
        oscillatory: count(RunClass::Oscillatory),
        broke_down: count(RunClass::BrokeDown),
        panics: results
            .values()
            .filter(|o| {
                o.class
                    .breakdown
                    .as_ref()
                    .is_some_and(|b| b.cause == crate::measure::stability::PANIC_CAUSE)
            })
            .count(),
        swapped: results
            .values()
            .filter(|o| o.class.class != RunClass::BrokeDown && o.swapped_steps > 0)
            .count(),
    };
    r.metric("runs", n.total as f64);
    r.metric("runs.ok", n.ok as f64);
    r.metric("runs.oscillatory", n.oscillatory as f64);
    r.metric("runs.broke_down", n.broke_down as f64);
    r.metric(
        "runs.unclassified",
        (n.total - n.ok - n.oscillatory - n.broke_down) as f64,
    );
    r.metric("runs.panicked", n.panics as f64);
    r.metric("runs.finished_with_local_swaps", n.swapped as f64);
    r.golden(
        "runs",
        serde_json::json!({"total": n.total, "ok": n.ok, "oscillatory": n.oscillatory, "broke_down": n.broke_down, "finished_with_local_swaps": n.swapped}),
    );
    n
}

/// Per problem and variant: the base run and each sweep's survival, in metrics and golden.
fn problem_metrics(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    let mut golden_runs = serde_json::Map::new();
    for (pi, (pname, _)) in s.problems.iter().enumerate() {
        let mut gp = serde_json::Map::new();
        for (vi, (vname, _, _)) in s.variants.iter().enumerate() {
            let gv = variant_sweeps(
                r,
                s.base(pi, vi),
                &format!("{pname}.{vname}"),
                &all_points[pi][vi],
            );
            gp.insert(vname.clone(), serde_json::Value::Object(gv));
        }
        golden_runs.insert(pname.clone(), serde_json::Value::Object(gp));
    }
    r.golden("problems", serde_json::Value::Object(golden_runs));
}

/// One variant on one problem: metrics under `prefix`, and its golden value.
fn variant_sweeps(
    r: &mut Report,
    base: &Outcome,
    prefix: &str,
    points: &Points,
) -> serde_json::Map<String, serde_json::Value> {
    r.metric(format!("{prefix}.base.class"), base.class.class.code());
    if let Some(tv) = base.class.tv_excess {
        r.metric(format!("{prefix}.base.tv_excess"), tv);
    }
    if let Some(l1) = base.l1_rho {
        r.metric(format!("{prefix}.base.l1_rho"), l1);
    }
    let mut gv = serde_json::Map::new();
    gv.insert(
        "base".into(),
        serde_json::json!({
            "class": Point { value: 0.0, runs: vec![base], base: true }.code(),
            "tv_excess": base.class.tv_excess.map(round6),
            "l1_rho": base.l1_rho.map(round6),
            "steps": base.steps,
        }),
    );
    for sweep in Sweep::ALL {
        let points = &points[&sweep];
        let key = format!("{prefix}.{}", sweep.key());
        r.metric(
            format!("{key}.survived"),
            fraction(points, |o| o.class.class != RunClass::BrokeDown),
        );
        r.metric(
            format!("{key}.ok_fraction"),
            fraction(points, |o| o.class.class == RunClass::Ok),
        );
        if sweep != Sweep::HOverDx
            && let Some(pt) = points.iter().find(|pt| pt.worst() == RunClass::BrokeDown)
        {
            r.metric(format!("{key}.first_breakdown"), pt.value);
        }
        gv.insert(
            sweep.key().into(),
            serde_json::Value::String(joined_by(points.iter().map(|pt| pt.code()), " ")),
        );
    }
    gv
}

fn joined_by(items: impl Iterator<Item = String>, sep: &str) -> String {
    items.collect::<Vec<_>>().join(sep)
}

/// Per variant: the problems whose base run broke down; GSPM's ok fractions against SPH's.
fn variant_metrics(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    for (vi, (vname, _, _)) in s.variants.iter().enumerate() {
        let broken = (0..s.problems.len())
            .filter(|&pi| s.base(pi, vi).class.class == RunClass::BrokeDown)
            .count();
        r.metric(format!("{vname}.base.broken_problems"), broken as f64);
    }
    // GSPM against SPH, where both are present
    let index = |name: &str| s.variants.iter().position(|(n, _, _)| n == name);
    if let (Some(g), Some(sph)) = (index("gspm"), index("sph")) {
        for (pi, (pname, _)) in s.problems.iter().enumerate() {
            for sweep in Sweep::ALL {
                let ok = |vi: usize| {
                    fraction(&all_points[pi][vi][&sweep], |o| {
                        o.class.class == RunClass::Ok
                    })
                };
                r.metric(
                    format!("{pname}.gspm_minus_sph.{}.ok_fraction", sweep.key()),
                    ok(g) - ok(sph),
                );
            }
        }
    }
}

/// One stability map per family.
fn maps_section(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    r.push("## Stability maps\n\n");
    let (factor, drift) = bound_words();
    r.push(&format!(
        "One map per scheme: a row per problem and viscosity setting, a column per swept value; \
         green ok, amber oscillatory (`~`), red broke down with the cause's letter (N non-finite, \
         D negative density, P negative pressure, T tangled particles (a particle passed two or more others), C vanishing CSPM \
         denominator, ! panic caught by the harness; a physically impossible state, beyond \
         {factor} times the exact solution's largest speed (V), internal energy (E) or pressure \
         (X), or a total energy drift beyond {drift} % (W)); `k/n` = k of the n seeds broke down \
         (the cell shows the worst seed). Outlined: the problem's base setting. Hover a cell for \
         the numbers.\n\n",
    ));
    for (f, family) in s.p.families.iter().map(Method::to_string).enumerate() {
        let family = family.as_str();
        let grid = family_grid(s, all_points, f, family);
        let file = format!("stability-{}.svg", file_stem(family));
        r.push(&format!(
            "### {family}\n\n![stability map of {family}]({file})\n\n"
        ));
        r.charts.push((file, render_grid(&grid)));
    }
}

fn family_grid(s: &Study, all_points: &[Vec<Points>], f: usize, family: &str) -> ClassGrid {
    let (p, variants) = (s.p, &s.variants);
    let members: Vec<usize> = (0..variants.len())
        .filter(|&vi| variants[vi].2 == f)
        .collect();
    ClassGrid {
        title: format!("Stability map: {family} (with and without artificial viscosity)"),
        subtitle: format!(
            "CFL sweep at the base h/dx; h/dx sweep at the base CFL; disorder sweep (seeds {}) at the base setting",
            p.seeds
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        columns: Sweep::ALL
            .iter()
            .map(|&sweep| ColumnGroup {
                label: sweep.label().into(),
                columns: sweep_values(p, sweep).iter().map(|v| short(*v)).collect(),
            })
            .collect(),
        rows: s
            .problems
            .iter()
            .enumerate()
            .map(|(pi, (pname, _))| RowGroup {
                label: pname.clone(),
                rows: members
                    .iter()
                    .map(|&vi| Row {
                        label: variants[vi].0.clone(),
                        cells: Sweep::ALL
                            .iter()
                            .flat_map(|sweep| {
                                all_points[pi][vi][sweep]
                                    .iter()
                                    .map(|pt| cell(*sweep, pt, &variants[vi].0, pname))
                            })
                            .collect(),
                    })
                    .collect(),
            })
            .collect(),
        legend: vec![
            "N non-finite · D negative density · P negative pressure · T tangled (a particle passed two or more others) · C vanishing CSPM denominator · ! panic".into(),
            {
                let (factor, drift) = bound_words();
                format!("physically impossible (beyond {factor} times the exact solution's largest value): V speed · E internal energy · X pressure · W energy drift beyond {drift} %")
            },
            format!("oscillatory: {TV_EXCESS_RHO} > {} (plus the disorder's own variation)", short(p.tv_limit)),
        ],
    }
}

/// The first failing setting per sweep, problem and variant.
fn first_failing_section(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    r.push("## First failing setting per sweep\n\n");
    r.push(
        "The first swept value at which the run broke down (any seed, for disorder), with its cause \
         and simulated time, scanning upwards from the smallest CFL number or disorder, and from the \
         base h/dx outwards in both directions; then the first value that was oscillatory, if \
         earlier. `none to X`: no breakdown up to the sweep's end X.\n\n",
    );
    for sweep in Sweep::ALL {
        r.push(&format!(
            "### {} (values {})\n\n",
            sweep.label(),
            joined_by(sweep_values(s.p, sweep).iter().map(|v| short(*v)), ", ")
        ));
        let header: Vec<String> = std::iter::once("variant".to_string())
            .chain(s.problems.iter().map(|(n, pr)| match sweep {
                Sweep::Cfl => format!("{n} (base C = {})", short(pr.base_cfl)),
                Sweep::HOverDx => format!("{n} (base {})", short(pr.base_h_over_dx)),
                Sweep::Disorder => n.clone(),
            }))
            .collect();
        let rows = s.variant_rows(|pi, vi, pr| {
            first_failing(sweep, &all_points[pi][vi][&sweep], pr.base_h_over_dx)
        });
        r.table_owned(&header, &rows);
        r.push("\n");
    }
}

/// Each problem's base run per variant.
fn base_section(r: &mut Report, s: &Study) {
    r.push("## Base settings\n\n");
    r.push(
        "Each problem at its own setting (the paper's for the shock tube): class, TV excess of rho \
         in the window and L1(rho) there (`failed` when the run broke down).\n\n",
    );
    let header: Vec<String> = std::iter::once("variant".to_string())
        .chain(s.problems.iter().map(|(n, _)| n.clone()))
        .collect();
    let rows = s.variant_rows(|pi, vi, _| {
        let o = s.base(pi, vi);
        match &o.class.breakdown {
            Some(b) => format!("broke down: {}", b.describe()),
            None => format!(
                "{}, TV {}, L1 {}",
                o.class.class.name(),
                o.class
                    .tv_excess
                    .map(short)
                    .unwrap_or_else(|| "failed".into()),
                o.l1_rho.map(short).unwrap_or_else(|| "failed".into())
            ),
        }
    });
    r.table_owned(&header, &rows);
    r.push("\n");
}

/// Per variant, over every run: the classes and the causes of breakdown; then the totals.
fn summary_section(r: &mut Report, s: &Study, n: Counts) {
    r.push("## Summary per variant\n\nOver every run of every sweep and problem.\n\n");
    let rows: Vec<Vec<String>> = (0..s.variants.len()).map(|vi| summary_row(s, vi)).collect();
    r.table(
        &[
            "variant",
            "base settings survived",
            "ok",
            "oscillatory",
            "broke down",
            "causes",
        ],
        &rows,
    );
    r.push("\n");
    r.push(&format!(
        "{} runs: {} ok, {} oscillatory, {} broke down{}. {} of the runs that reached t_end went \
         on through local particle swaps (a particle passing only its neighbour: counted, not a \
         breakdown; see the tangled-particle policy in `docs/conventions.md`).\n",
        n.total,
        n.ok,
        n.oscillatory,
        n.broke_down,
        if n.panics > 0 {
            format!(" ({} of them panicked and were caught)", n.panics)
        } else {
            String::new()
        },
        n.swapped,
    ));
}

fn summary_row(s: &Study, vi: usize) -> Vec<String> {
    let mine: Vec<&Outcome> = s
        .results
        .iter()
        .filter(|((_, v, _), _)| *v == vi)
        .map(|(_, o)| o)
        .collect();
    let n = |c: RunClass| mine.iter().filter(|o| o.class.class == c).count();
    let mut causes: BTreeMap<&str, usize> = BTreeMap::new();
    for o in &mine {
        if let Some(b) = &o.class.breakdown {
            *causes.entry(b.cause).or_default() += 1;
        }
    }
    let mut causes: Vec<(&str, usize)> = causes.into_iter().collect();
    causes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    let survived_base = s
        .problems
        .iter()
        .enumerate()
        .filter(|(pi, _)| s.base(*pi, vi).class.class != RunClass::BrokeDown)
        .map(|(_, (n, _))| n.as_str())
        .collect::<Vec<_>>();
    vec![
        format!("`{}`", s.variants[vi].0),
        format!(
            "{}/{}{}",
            survived_base.len(),
            s.problems.len(),
            if survived_base.is_empty() {
                String::new()
            } else {
                format!(" ({})", survived_base.join(", "))
            }
        ),
        format!("{}/{}", n(RunClass::Ok), mine.len()),
        n(RunClass::Oscillatory).to_string(),
        n(RunClass::BrokeDown).to_string(),
        joined_by(causes.iter().map(|(c, k)| format!("{c} {k}")), ", "),
    ]
}

fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn cell(sweep: Sweep, pt: &Point, variant: &str, problem: &str) -> Cell {
    let worst = pt.worst();
    let broken = pt.broken();
    let text = match worst {
        RunClass::Ok => String::new(),
        RunClass::Oscillatory => "~".into(),
        RunClass::BrokeDown => {
            let code = pt.first_breakdown().map(|b| b.code()).unwrap_or("?");
            if pt.runs.len() > 1 && broken < pt.runs.len() {
                format!("{code}{broken}/{}", pt.runs.len())
            } else {
                code.to_string()
            }
        }
    };
    let details: Vec<String> = pt
        .runs
        .iter()
        .map(|o| match &o.class.breakdown {
            Some(b) => format!("broke down: {}", b.describe()),
            None => format!(
                "{}: TV excess {} (limit {}), L1(rho) {}",
                o.class.class.name(),
                o.class
                    .tv_excess
                    .map(short)
                    .unwrap_or_else(|| "failed".into()),
                short(o.class.tv_limit),
                o.l1_rho.map(short).unwrap_or_else(|| "failed".into())
            ),
        })
        .collect();
    Cell {
        class: Some(worst),
        text,
        tooltip: format!(
            "{problem}, {variant}, {} = {}: {}",
            sweep.label(),
            short(pt.value),
            details.join("; ")
        ),
        highlight: pt.base,
    }
}

fn intro(
    p: &Params,
    problems: &[(String, Problem)],
    variants: &[(String, Method, usize)],
    measured_tv: &dyn Fn(&str) -> String,
) -> String {
    let mut md = format!(
        "Where each scheme fails and why. Every scheme variant runs with and without artificial \
         viscosity (Monaghan's, {}, as SPH's) on each problem over three \
         one-at-a-time sweeps around the problem's base setting:\n\n",
        super::prose::viscosity_coefficients()
    );
    md.push_str(&format!(
        "- **CFL number** C: dt = t_end / ceil(t_end c_max / (C h)), the largest step of Courant \
         number at most C that lands on t_end, with c_max = max |u| + c over the exact solution's \
         left, right and star states (no wave is faster). Taken at the base h.\n\
         - **h/dx**: h over the coarsest initial spacing (the shock tube's right side, {}, so \
         the paper's h = {} is {}; the even spacing of a Toro test, base {}), at the base CFL \
         number (dt scales with h).\n\
         - **Disorder** δ: each particle moves by δ s u, s its smaller initial gap, u uniform in \
         [{}, {}) from a SplitMix64 stream per seed (so the order is kept for δ < {}). Masses are \
         kept, so the densities follow the layout: rho_i is scaled by the change of the particle's \
         share of the line, (x_{{i+1}} - x_{{i-1}})/2, for every density form; v and e are kept, so p \
         carries the same relative noise. At the base C and h.\n\n",
        PAPER_SPACING.1,
        PAPER_H,
        round6(PAPER_H / PAPER_SPACING.1),
        TORO_H_RATIO,
        super::prose::fraction(OFFSET_RANGE.0),
        super::prose::fraction(OFFSET_RANGE.1),
        MAX_FRACTION,
    ));
    let (factor, drift) = bound_words();
    md.push_str(&format!(
        "**Classes.** *Broke down*: the run stopped with a classified failure (non-finite value, \
         negative density or pressure, tangled particles (a particle that has passed two or more \
         others; a swap with a neighbour alone is counted, not fatal), vanishing CSPM denominator, \
         a physically impossible state (a speed, internal energy or pressure beyond {factor} times \
         the exact solution's largest, the free ends' escape speed included, or a total energy \
         drift beyond {drift} %: `src/integrator/bounds.rs`); or a panic, \
         caught by the harness) — cause and simulated time from the failure. *Oscillatory*: it \
         reached t_end, but the total-variation excess of rho in the measurement window, \
         {TV_EXCESS_RHO}, exceeds **{}**, plus, for a disordered start, the variation the \
         disorder itself put into the initial densities (relative to the exact TV at t_end): a \
         scheme is not oscillatory for carrying the noise it was given, only for making more. \
         *Ok*: otherwise (ok says nothing about accuracy; L1 is shown beside it).\n\n\
         **Why {}.** Smearing creates no new extrema and so no extra variation: the paper's GSPM, \
         the most diffusive scheme here, measures {} on the shock tube. The wiggles the paper calls \
         SPH's 'non-physical fluctuations' on the uneven layout measure {}, and Liu & Liu's SPH at \
         the paper's setting is the reference run, which must count as ok. An excess of {} is, \
         for instance, a {:.0} % overshoot and a {:.0} % undershoot at every jump of the solution (each \
         adds twice its amplitude to the TV), or one spike of an eighth of the total variation: \
         more than a reader would accept as a captured wave. Smaller wiggles stay visible in the \
         TV column and the maps' tooltips but are not classed.\n\n",
        short(p.tv_limit),
        short(p.tv_limit),
        measured_tv("gspm"),
        measured_tv("sph"),
        short(p.tv_limit),
        // an overshoot and an undershoot of amplitude a at every jump add 4 a to TV / TV_exact
        100.0 * p.tv_limit / 4.0,
        100.0 * p.tv_limit / 4.0,
    ));
    md.push_str(&format!(
        "Variants: {}. Toro tests at {} particles per unit length.\n\n",
        variants
            .iter()
            .map(|(n, _, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", "),
        p.toro_per_unit
    ));
    if let Some(listed) = p.step_divisors.describe() {
        md.push_str(&format!(
            "Run at a divided step: {listed}, with their twins. Every setting of theirs, the base \
             included, runs at that setting's step divided by the factor (the same factor as in \
             the shock-tube study; `step_divisors` in verification/stability.toml): their C \
             columns give the nominal C, their Courant number is C over the factor.\n\n"
        ));
    }
    let rows: Vec<Vec<String>> = problems
        .iter()
        .map(|(n, pr)| {
            let w = pr.scene.window(pr.scene.t_end);
            vec![
                n.clone(),
                pr.scene.particle_count().to_string(),
                short(pr.scene.t_end),
                short(pr.c_max),
                short(pr.dx),
                short(pr.scene.h),
                short(pr.base_h_over_dx),
                short(pr.scene.dt),
                short(pr.base_cfl),
                format!("[{}, {}]", short(w.0), short(w.1)),
            ]
        })
        .collect();
    md.push_str(&table(
        &[
            "problem",
            "N",
            "t_end",
            "c_max",
            "dx",
            "base h",
            "base h/dx",
            "base dt",
            "base C",
            "window",
        ],
        &rows,
    ));
    md.push_str(
        "\nReproduce a base run: `gspm run <problem> --scheme <scheme> [options] --out DIR` (Toro \
         tests with `--particles <per unit>`); a swept one with `--dt` and `--h` as the table \
         implies. Disordered layouts exist only inside the study (`src/problems/disorder.rs`).\n\n",
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_base_setting_reproduces_the_scene() {
        let pr = problem("shock-tube", 100).unwrap();
        let scene = pr.scene(&pr.base());
        assert_eq!(scene, RiemannScene::paper(1));
        // a swept value equal to the base is the base run
        assert_eq!(pr.setting(Sweep::HOverDx, 2.0, 0).key(), pr.base().key());
        assert_eq!(pr.setting(Sweep::Disorder, 0.0, 5).key(), pr.base().key());
        // another CFL number changes only dt, landing on t_end
        let s = pr.scene(&pr.setting(Sweep::Cfl, 0.1, 0));
        assert_eq!(s.h, 0.015);
        let steps = (s.t_end / s.dt).round();
        assert!((steps * s.dt - s.t_end).abs() < 1e-12);
        assert!(s.dt * pr.c_max / s.h <= 0.1 + 1e-12);
    }

    #[test]
    fn nan_tokens_are_counted() {
        assert_eq!(nan_tokens("L1 NaN, inf | nan-ish |finance| 1e-3"), 3);
        assert_eq!(nan_tokens("failed, n/a"), 0);
    }

    #[test]
    fn twins_switch_the_viscosity() {
        let [a, b] = with_twin("sph".parse().unwrap());
        assert_eq!((a.0.as_str(), b.0.as_str()), ("sph", "sph-noav"));
        let [_, b] = with_twin("gspm-conservative+summation".parse().unwrap());
        assert_eq!(b.0, "gspm-conservative+av+summation");
    }

    #[test]
    fn a_shared_twin_runs_once_and_a_repeated_family_is_refused() {
        let params = |families: &[&str]| Params {
            families: families.iter().map(|f| f.parse().unwrap()).collect(),
            ..Params::default()
        };
        let names: Vec<String> = variants_of(&params(&["sph", "sph+switch"]))
            .unwrap()
            .into_iter()
            .map(|(n, _, _)| n)
            .collect();
        assert_eq!(names, ["sph", "sph-noav", "sph+switch"]);
        assert!(variants_of(&params(&["sph", "sph"])).is_err());
        assert!(variants_of(&params(&["sph", "sph-noav"])).is_err());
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
        let study = Study::run(&p).unwrap();
        let steps: Vec<(&str, usize)> = (0..study.variants.len())
            .map(|vi| (study.variants[vi].0.as_str(), study.base(0, vi).steps))
            .collect();
        // the scene's steps, four times over for sph and sph-noav only
        let base = study.problems[0].1.scene.t_end / study.problems[0].1.scene.dt;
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
            .install(|| run(&p).unwrap());
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| run(&p).unwrap());
        assert_eq!(one.golden, two.golden);
        assert_eq!(one.metrics, two.metrics);
        assert_eq!(one.metrics["runs.unclassified"], 0.0);
    }
}
