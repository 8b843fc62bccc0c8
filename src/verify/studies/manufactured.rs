//! Manufactured solutions for the time-dependent solver: observed orders of rho, v, e for each
//! scheme under refinement, beside what theory predicts; for SPH, the dependence on how h
//! scales with dx.

use super::{StudyError, StudyResult, StudyRuns};
use crate::evaluation::order;
use crate::integrator::TimeStep;
use crate::integrator::run::{RunSpec, run_forced};
use crate::material::GasMaterial;
use crate::measure::norms::error_norms;
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::pipeline::{PlannedRun, RunOf};
use crate::problems::manufactured::reference::Manufactured as Solution;
use crate::problems::manufactured::{DOMAIN, ManufacturedScene};
use crate::report::{Report, joined, round6, sci};
use serde::Deserialize;

/// One refinement series: a variant and how h follows dx.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Series {
    /// Scheme variant (as `gspm run` names it).
    pub variant: Method,
    /// How h follows dx.
    pub h_rule: HRule,
    /// What theory predicts for the order, and why (shown in the report).
    pub theory: String,
    /// The predicted order, if a number.
    pub predicted: Option<f64>,
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Interior particle counts.
    pub resolutions: Vec<usize>,
    /// `h / dx` (at the coarsest resolution for the sqrt rule).
    pub h_ratio: f64,
    /// Courant number of the fixed step.
    pub cfl: f64,
    /// End time.
    pub t_end: f64,
    /// The series.
    pub series: Vec<Series>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            resolutions: vec![40, 80, 160, 320],
            h_ratio: 1.5,
            cfl: 0.2,
            t_end: 0.5,
            series: Vec::new(),
        }
    }
}

/// How the smoothing length follows the spacing in a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HRule {
    /// `h = h_ratio dx`.
    Fixed,
    /// `h = h_ratio sqrt(dx0 dx)` with `dx0` the coarsest spacing.
    Sqrt,
}

impl std::fmt::Display for HRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            HRule::Fixed => "fixed",
            HRule::Sqrt => "sqrt",
        })
    }
}

/// The study of kind `manufactured`.
pub struct Manufactured;

inventory::submit! { super::Kind::of::<Manufactured>() }

impl super::Study for Manufactured {
    const KIND: &'static str = "manufactured";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("resolutions", p.resolutions.len())
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        Ok(jobs(p)
            .into_iter()
            .map(|(s, n)| planned(&p.series[s], n, p))
            .collect())
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        for series in &p.series {
            for q in QUANTITIES {
                m.order(&order_key(series, q), p.resolutions.len());
            }
        }
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        evaluate(p, runs)
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        render(p, results)
    }
}

/// What the study finds: per series (in the parameters' order) its observed orders.
#[derive(Debug, Clone)]
pub struct Results {
    /// The manufactured flow's figures the introduction quotes.
    flow: Flow,
    /// Per series of the parameters.
    series: Vec<SeriesResult>,
}

/// The manufactured flow as the introduction describes it.
#[derive(Debug, Clone, Copy)]
struct Flow {
    /// The largest strain, in %.
    strain_percent: f64,
    /// The variation of the internal energy, in %.
    energy_percent: f64,
    gamma: f64,
    /// The reference pressure.
    pressure: f64,
}

/// One series over its resolutions.
#[derive(Debug, Clone)]
struct SeriesResult {
    /// `(N, why)` of each run that broke down.
    failures: Vec<(usize, String)>,
    /// Per quantity of [`QUANTITIES`].
    quantities: [Quantity; 3],
}

/// One quantity of a series: its L1 errors over the runs that did not break down, and their
/// observed order.
#[derive(Debug, Clone)]
struct Quantity {
    errors: Vec<f64>,
    fit: Result<OrderFit, OrderError>,
}

const QUANTITIES: [&str; 3] = ["rho", "v", "e"];

/// The metric of the observed order of quantity `q` in `series`.
fn order_key(series: &Series, q: &str) -> String {
    format!("{}.{}.order.{q}", series.variant, series.h_rule)
}

/// The scene of `series` at `n` interior particles.
fn scene_of(series: &Series, n: usize, p: &Params) -> ManufacturedScene {
    let dx = 1.0 / n as f64;
    let dx0 = 1.0 / p.resolutions.iter().copied().min().unwrap_or(n) as f64;
    let h = if series.h_rule == HRule::Sqrt {
        p.h_ratio * (dx0 * dx).sqrt()
    } else {
        p.h_ratio * dx
    };
    ManufacturedScene::new(n, h, p.cfl, p.t_end)
}

/// The forced run of `series` at `n` interior particles.
fn planned(series: &Series, n: usize, p: &Params) -> PlannedRun {
    let scene = scene_of(series, n, p);
    let (initial, _) = scene.setup();
    let spec = RunSpec {
        initial,
        options: series.variant,
        time_step: TimeStep::Fixed(scene.dt),
        t_end: p.t_end,
        snapshots: vec![],
        search: SearchMethod::Sorted,
        record_budgets: false,
        bounds: None,
    };
    let of = RunOf {
        runner: "forced",
        problem: "manufactured",
        settings: format!("{scene:?}"),
    };
    PlannedRun::integrator(
        of,
        spec,
        move || (GasMaterial(scene.gas()), Some(scene.setup().1)),
        |spec, material, forcing| run_forced(spec, material, forcing),
    )
}

/// Every run: each series at each resolution, in that order.
fn jobs(p: &Params) -> Vec<(usize, usize)> {
    (0..p.series.len())
        .flat_map(|s| p.resolutions.iter().map(move |&n| (s, n)))
        .collect()
}

/// Errors `[rho, v, e]` of one run, or why it broke down (a result the report shows).
fn run_one(
    series: &Series,
    n: usize,
    p: &Params,
    runs: &StudyRuns,
) -> Result<Result<[f64; 3], String>, StudyError> {
    let scene = scene_of(series, n, p);
    let (_, forcing) = scene.setup();
    let record = runs.record(&planned(series, n, p))?;
    let Some(state) = &record.final_state else {
        return Ok(Err(record
            .failure
            .as_ref()
            .map(|f| format!("{} at t = {:.3}", f.cause.name(), f.time))
            .unwrap_or_default()));
    };
    let interior = |i: usize| !forcing.ghost[i];
    let exact: Vec<_> = forcing
        .labels
        .iter()
        .map(|&l| scene.solution.state(l, p.t_end))
        .collect();
    let volume: Vec<f64> = (0..state.len()).map(|i| state.volume(i)).collect();
    let mut out = [f64::NAN; 3];
    for (k, q) in QUANTITIES.iter().enumerate() {
        let (num, ex): (Vec<f64>, Vec<f64>) = match *q {
            "rho" => (state.rho.clone(), exact.iter().map(|s| s.rho).collect()),
            "v" => (state.v.clone(), exact.iter().map(|s| s.v).collect()),
            _ => (state.e.clone(), exact.iter().map(|s| s.e).collect()),
        };
        out[k] = error_norms(&num, &ex, &volume, interior)
            .map(|n| n.l1)
            .unwrap_or(f64::NAN);
    }
    Ok(Ok(out))
}

/// Every series' errors and observed orders, from its runs.
fn evaluate(p: &Params, runs: &StudyRuns) -> Result<Results, StudyError> {
    let m = Solution::default();
    let flow = Flow {
        strain_percent: 100.0 * 2.0 * std::f64::consts::PI * m.a,
        energy_percent: 100.0 * m.b,
        gamma: m.gamma,
        pressure: (m.gamma - 1.0) * m.rho0 * m.e0,
    };
    let jobs = jobs(p);
    let results: Vec<Result<[f64; 3], String>> = jobs
        .iter()
        .map(|&(s, n)| run_one(&p.series[s], n, p, runs))
        .collect::<Result<_, _>>()?;
    let series = (0..p.series.len())
        .map(|si| {
            let runs = jobs.iter().zip(&results).filter(|((s, _), _)| *s == si);
            series_result(runs.map(|((_, n), res)| (*n, res)))
        })
        .collect();
    Ok(Results { flow, series })
}

/// The observed orders of one series from its runs `(N, errors or failure)`.
fn series_result<'a>(
    runs: impl Iterator<Item = (usize, &'a Result<[f64; 3], String>)>,
) -> SeriesResult {
    let mut hs = Vec::new();
    let mut errs: [Vec<f64>; 3] = Default::default();
    let mut failures = Vec::new();
    for (n, res) in runs {
        match res {
            Ok(e) => {
                hs.push(1.0 / n as f64);
                for k in 0..3 {
                    errs[k].push(e[k]);
                }
            }
            Err(cause) => failures.push((n, cause.clone())),
        }
    }
    SeriesResult {
        failures,
        quantities: errs.map(|errors| Quantity {
            fit: observed_order(&hs, &errors),
            errors,
        }),
    }
}

/// The report: the set-up, a row per series and quantity, what theory predicts.
fn render(p: &Params, results: &Results) -> StudyResult {
    let f = &results.flow;
    let mut r = Report::starting_with(format!(
        "The smooth manufactured flow of `src/problems/manufactured/reference.rs` ({} % strain, {} % energy variation, \
         gamma = {}, p ~ {}) with its momentum and energy sources added to every interior particle, on [{}, {}] with \
         ghost particles beyond both ends that carry the exact solution (re-imposed before every rate \
         evaluation). Continuity holds exactly, so fixed masses and summation density are consistent with it. \
         t_end = {}, fixed dt = {} dx / c_max, N = {:?} interior particles, h = {} dx unless the series says \
         sqrt (h = {} sqrt(dx0 dx), dx0 the coarsest spacing). L1 over the interior particles against the exact \
         values at their labels; order = least-squares slope of log L1 against log dx with its 95 % interval.\n\n",
        round6(f.strain_percent),
        round6(f.energy_percent),
        f.gamma,
        round6(f.pressure),
        DOMAIN.0,
        DOMAIN.1,
        p.t_end,
        p.cfl,
        p.resolutions,
        p.h_ratio,
        p.h_ratio
    ));
    let mut rows = Vec::new();
    for (series, found) in p.series.iter().zip(&results.series) {
        series_rows(&mut r, series, found, &mut rows);
    }
    r.table(
        &[
            "variant",
            "h rule",
            "q",
            "observed order",
            "95 % CI",
            "theory",
            "L1 per resolution",
            "failures",
        ],
        &rows,
    );
    r.push("\n## What theory predicts\n\n");
    for s in &p.series {
        r.push(&format!("- `{}` ({}): {}\n", s.variant, s.h_rule, s.theory));
    }
    r.finish()
}

/// One row per quantity of `series`, its fits recorded in `r`.
fn series_rows(r: &mut Report, series: &Series, found: &SeriesResult, rows: &mut Vec<Vec<String>>) {
    let failures: Vec<String> = found
        .failures
        .iter()
        .map(|(n, cause)| format!("N = {n}: {cause}"))
        .collect();
    for (q, quantity) in QUANTITIES.iter().zip(&found.quantities) {
        let (order, ci) = match &quantity.fit {
            Ok(fit) => {
                let (lo, hi) = order::record(r, order_key(series, q), fit);
                (format!("{:.2}", fit.slope), format!("[{lo:.2}, {hi:.2}]"))
            }
            Err(e) => (format!("no fit ({e})"), String::new()),
        };
        rows.push(vec![
            format!("`{}`", series.variant),
            series.h_rule.to_string(),
            (*q).into(),
            order,
            ci,
            series
                .predicted
                .map(|o| format!("{o}"))
                .unwrap_or_else(|| "-".into()),
            joined(&quantity.errors, |e| sci(*e)),
            failures.join("; "),
        ]);
    }
}
