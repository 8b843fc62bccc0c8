//! The conclusion for each refined method, over every test and resolution of the study: the
//! tests on which its L1(rho) is established to converge, established not to, or neither, by
//! the interval rule, and every run that broke down with its cause and time.

use super::params::Params;
use super::results::{MethodConclusion, TestRefinement};
use crate::evaluation::verdict::Verdict;
use crate::measure::stability::RunClass;
use crate::report::{Report, joined};

/// Each refined method's conclusion, from the tests' judged orders of L1(rho).
pub(super) fn conclusions(tests: &[TestRefinement]) -> Vec<MethodConclusion> {
    let Some(first) = tests.first() else {
        return vec![];
    };
    first
        .methods
        .iter()
        .map(|m| {
            let mut c = MethodConclusion {
                method: m.method.clone(),
                converges: vec![],
                does_not: vec![],
                not_established: vec![],
                no_interval: vec![],
                breakdowns: vec![],
                oscillatory: vec![],
            };
            for t in tests {
                let Some(mr) = t.methods.iter().find(|x| x.method == m.method) else {
                    continue;
                };
                let rho = mr.orders.iter().find(|o| o.order.q == "rho");
                let has_interval = rho
                    .and_then(|o| o.order.fit.as_ref().ok())
                    .is_some_and(|f| f.ci95.is_some());
                match rho.map(|o| o.verdict) {
                    Some(Verdict::Pass) => c.converges.push(t.test),
                    Some(Verdict::Fail) => c.does_not.push(t.test),
                    _ if has_interval => c.not_established.push(t.test),
                    _ => c.no_interval.push(t.test),
                }
                c.breakdowns.extend(mr.runs.iter().filter_map(|o| {
                    (o.class.class == RunClass::BrokeDown)
                        .then(|| o.class.breakdown.clone())
                        .flatten()
                        .map(|b| (t.test, o.per_unit, b))
                }));
                c.oscillatory.extend(
                    mr.runs
                        .iter()
                        .filter(|o| o.class.class == RunClass::Oscillatory)
                        .map(|o| (t.test, o.per_unit)),
                );
            }
            c
        })
        .collect()
}

/// `Toro 1, 3` or `none`.
pub(super) fn tests_text(tests: &[usize]) -> String {
    if tests.is_empty() {
        "none".into()
    } else {
        format!("Toro {}", joined(tests, |t| t.to_string()))
    }
}

/// One sentence per method, naming the runs it covers.
pub(super) fn conclusions_section(r: &mut Report, p: &Params, all: &[MethodConclusion]) {
    let steps = p
        .step_divisors
        .describe()
        .map_or(String::new(), |d| format!("; {d}"));
    r.push(&format!(
        "\n## Conclusions\n\nEach sentence covers the method's runs on Toro {} at {} particles per unit length, at each test's t_end and the scene's step{steps}; \"converges\" means the whole 95 % interval of the observed order of L1(rho), fitted over the runs that completed, is at or above {} (the one interval rule), over at least {} refinements.\n\n",
        joined(&p.tests, |t| t.to_string()),
        joined(&p.per_unit, |n| n.to_string()),
        p.converges_at_least,
        p.min_refinements,
    ));
    for c in all {
        let broke = runs_text(
            "no run broke down",
            "broke down",
            c.breakdowns
                .iter()
                .map(|(t, n, b)| format!("Toro {t} at {n} per unit ({})", b.describe())),
        );
        let oscillatory = runs_text(
            "none finished oscillatory",
            "finished oscillatory",
            c.oscillatory
                .iter()
                .map(|(t, n)| format!("Toro {t} at {n}")),
        );
        r.push(&format!(
            "- `{}`: L1(rho) converges on {}; established not to converge on {}; not established on {} (the interval straddles the threshold, or spans too few refinements) and on {} (fewer than three runs completed: no interval); {broke}; {oscillatory}.\n",
            c.method,
            tests_text(&c.converges),
            tests_text(&c.does_not),
            tests_text(&c.not_established),
            tests_text(&c.no_interval),
        ));
    }
}

/// `none` when `runs` is empty, else `<what> in <count> run(s): <runs>`.
fn runs_text(none: &str, what: &str, runs: impl Iterator<Item = String>) -> String {
    let runs: Vec<String> = runs.collect();
    if runs.is_empty() {
        none.to_string()
    } else {
        format!("{what} in {} run(s): {}", runs.len(), runs.join(", "))
    }
}
