//! Each Toro test's refinement: every refined method's runs classified (ok, oscillatory,
//! broke down, [`crate::evaluation::classification`]), the observed order of L1(rho, v, p)
//! fitted over the runs that completed ([`crate::evaluation::order`]) and judged by the one
//! interval rule, and the tables that show them.

use super::jobs::{ToroJob, toro_jobs, toro_scene};
use super::params::Params;
use super::results::{JudgedOrder, MethodRefinement, RunOutcome, TestRefinement};
use crate::evaluation::classification::classify;
use crate::evaluation::order::{self, OrderCells, OrderTarget, order_verdict};
use crate::evaluation::verdict::Verdict;
use crate::measure::stability::RunClass;
use crate::problems::riemann_tube::measure::ShockMetrics;
use crate::report::{Report, joined, sci};
use crate::verify::studies::riemann_case::{Case, case, l1_orders};
use crate::verify::studies::{MetricNames, StudyError, StudyRuns};

/// The quantities whose L1 order is fitted.
pub(super) const FITTED: [&str; 3] = ["rho", "v", "p"];

/// The metric of the observed order of L1(`q`) of `method` on `test`.
pub(super) fn order_key(test: &str, method: &str, q: &str) -> String {
    format!("{test}.{method}.order.{q}")
}

/// The metric of the verdict "L1(`q`) converges" (1 holds, 0 fails, 0.5 not established),
/// written with the interval of [`Verdict::interval`] so that a claim on it is judged as the
/// verdict was.
pub(super) fn verdict_key(test: &str, method: &str, q: &str) -> String {
    format!("{test}.{method}.converges.{q}")
}

/// The metric of the count of runs of `method` on `test` that broke down.
pub(super) fn breakdowns_key(test: &str, method: &str) -> String {
    format!("{test}.{method}.broke_down")
}

/// The metrics of every test and method.
pub(super) fn refinement_metrics(m: &mut MetricNames, p: &Params) {
    for &test in &p.tests {
        let t = toro_scene(test, p.per_unit[0]).name;
        for method in p.refined_methods().iter().map(ToString::to_string) {
            m.add(breakdowns_key(t, &method));
            for q in FITTED {
                m.order(&order_key(t, &method, q), p.per_unit.len());
                for name in Verdict::names(&verdict_key(t, &method, q)) {
                    m.add(name);
                }
            }
        }
    }
}

/// Every test's refinement.
pub(super) fn refinements(p: &Params, runs: &StudyRuns) -> Result<Vec<TestRefinement>, StudyError> {
    let jobs = toro_jobs(p);
    p.tests
        .iter()
        .map(|&test| {
            let scene = toro_scene(test, p.per_unit[0]);
            let methods = p
                .refined_methods()
                .iter()
                .map(|method| {
                    let mine: Vec<&ToroJob> = jobs
                        .iter()
                        .filter(|j| j.test == test && j.method == *method)
                        .collect();
                    method_refinement(p, &mine, runs)
                })
                .collect::<Result<_, StudyError>>()?;
            Ok(TestRefinement {
                test,
                name: scene.name,
                t_end: scene.t_end,
                methods,
            })
        })
        .collect()
}

/// One method's runs on one test (`jobs`, coarse to fine), classified, and its fits.
fn method_refinement(
    p: &Params,
    jobs: &[&ToroJob],
    runs: &StudyRuns,
) -> Result<MethodRefinement, StudyError> {
    let outcomes: Vec<RunOutcome> = jobs
        .iter()
        .map(|j| {
            let scene = toro_scene(j.test, j.per_unit);
            let c = case(&j.method, &scene, p.step_divisors.of(&j.method), runs)?;
            Ok(outcome(p, j.per_unit, scene.particle_count(), c))
        })
        .collect::<Result<_, StudyError>>()?;
    let completed: Vec<(usize, &ShockMetrics)> = outcomes
        .iter()
        .filter_map(|o| o.metrics.as_ref().map(|m| (o.per_unit, m)))
        .collect();
    let measured: Vec<(f64, &ShockMetrics)> = completed
        .iter()
        .map(|(n, m)| (1.0 / *n as f64, *m))
        .collect();
    let fitted: Vec<usize> = completed.iter().map(|(n, _)| *n).collect();
    let target = OrderTarget {
        order: p.converges_at_least,
        refinements: p.min_refinements,
    };
    let orders = l1_orders(&measured, &FITTED)
        .into_iter()
        .map(|o| JudgedOrder {
            verdict: converges(&o.fit, &fitted, &target),
            fitted: fitted.clone(),
            leaves_out: fitted.len() < outcomes.len(),
            order: o,
        })
        .collect();
    Ok(MethodRefinement {
        method: jobs
            .first()
            .map(|j| j.method.to_string())
            .unwrap_or_default(),
        broke_down: outcomes
            .iter()
            .filter(|o| o.class.class == RunClass::BrokeDown)
            .count(),
        runs: outcomes,
        orders,
    })
}

/// A run's class; its measurements are kept only when it did not break down.
pub(super) fn outcome(p: &Params, per_unit: usize, particles: usize, c: Case) -> RunOutcome {
    let class = classify(
        &c.record,
        c.metrics.as_ref().map(|m| m.tv_excess_rho),
        p.tv_limit,
    );
    RunOutcome {
        per_unit,
        particles,
        steps: c.record.steps,
        metrics: c.metrics.filter(|_| class.class != RunClass::BrokeDown),
        class,
    }
}

/// "L1 converges" by the interval rule over the refinements the fit spans (halvings of dx
/// between its coarsest and finest resolution); no fit is not established.
fn converges(
    fit: &Result<crate::measure::order::OrderFit, crate::measure::order::OrderError>,
    fitted: &[usize],
    target: &OrderTarget,
) -> Verdict {
    let Ok(fit) = fit else {
        return Verdict::NotEstablished;
    };
    let (lo, hi) = fit.ci95.unwrap_or((f64::NAN, f64::NAN));
    let refinements = match (fitted.first(), fitted.last()) {
        (Some(&a), Some(&b)) => ((b as f64 / a as f64).log2() + 1e-9).floor() as usize,
        _ => 0,
    };
    order_verdict((fit.slope, lo, hi), refinements, target)
}

/// A test's section: each method's runs, then its orders with their verdicts.
pub(super) fn test_section(r: &mut Report, p: &Params, t: &TestRefinement) {
    r.push(&format!(
        "\n### Toro {} (`{}`, t_end = {})\n\n",
        t.test, t.name, t.t_end
    ));
    let run_rows: Vec<Vec<String>> = t
        .methods
        .iter()
        .flat_map(|m| m.runs.iter().map(move |o| run_row(&m.method, o)))
        .collect();
    r.table(
        &[
            "method", "per unit", "N", "steps", "class", "L1 rho", "L1 v", "L1 p",
        ],
        &run_rows,
    );
    r.push("\n");
    let mut rows = Vec::new();
    for m in &t.methods {
        r.metric(breakdowns_key(t.name, &m.method), m.broke_down as f64);
        r.golden(
            breakdowns_key(t.name, &m.method),
            serde_json::json!(m.broke_down),
        );
        for j in &m.orders {
            let key = verdict_key(t.name, &m.method, j.order.q);
            j.verdict.record(r, &key);
            rows.push(order::fitted_row(
                r,
                order_key(t.name, &m.method, j.order.q),
                &j.order.fit,
                OrderCells::WithPairwise,
                vec![format!("`{}`", m.method), j.order.q.into(), fitted_text(j)],
                vec![j.verdict.property_text().into()],
            ));
        }
    }
    r.table(
        &[
            "method",
            "q",
            "fitted over (per unit)",
            "order",
            "95 % CI",
            "pairwise",
            &format!("converges (order >= {})", p.converges_at_least),
        ],
        &rows,
    );
}

/// The resolutions a fit used, and that it leaves out the runs that broke down.
fn fitted_text(j: &JudgedOrder) -> String {
    let list = joined(&j.fitted, |n| n.to_string());
    if j.leaves_out {
        format!("{list} (completed runs only)")
    } else {
        list
    }
}

fn run_row(method: &str, o: &RunOutcome) -> Vec<String> {
    let l1 = |q: &str| {
        o.metrics
            .as_ref()
            .map_or_else(|| "-".to_string(), |m| sci(m.errors[q].l1))
    };
    let class = match &o.class.breakdown {
        Some(b) => format!("broke down: {}", b.describe()),
        None => o.class.class.name().to_string(),
    };
    vec![
        format!("`{method}`"),
        o.per_unit.to_string(),
        o.particles.to_string(),
        o.steps.to_string(),
        class,
        l1("rho"),
        l1("v"),
        l1("p"),
    ]
}
