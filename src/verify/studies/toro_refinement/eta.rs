//! The adaptive-h variants' `eta` (of `rho h = eta m`, eq. 26 of `src/methods/grad_h.rs`)
//! validated on a second problem (issue 29, item 4). The catalog's value, the default of
//! [`crate::methods::AdaptiveSmoothing`], was chosen with the shock-tube study's eta table, on
//! the shock tube it is scored on; here the same values are swept on Toro's tests at several
//! resolutions. On each test, each other `eta` is compared with the catalog's by the ratio of
//! their L1(rho) at the resolutions where both completed ([`PairedRatio`]); "the catalog's eta
//! is the choice" holds on a test when its L1(rho) is the lower against every other value by
//! the whole interval, fails when some other value is lower by the whole interval, and is
//! otherwise not established ([`Verdict::at_every`]).

use super::jobs::toro_scene;
use super::params::Params;
use super::refinement::outcome;
use super::results::RunOutcome;
use crate::evaluation::paired::PairedRatio;
use crate::evaluation::verdict::Verdict;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::report::{Report, joined, round6, sci};
use crate::verify::studies::riemann_case::{case, planned_case};
use crate::verify::studies::{MetricNames, StudyError, StudyRuns};

/// `variant` at `eta` (validated: an adaptive-h variant).
fn at_eta(variant: &Method, eta: f64) -> Method {
    let mut m = *variant;
    m.adaptive_h.as_mut().expect("validated: adaptive h").eta = eta;
    m
}

/// The catalog's `eta` of `variant` (its own, the default of `src/methods/grad_h.rs`).
pub(super) fn catalog_eta(variant: &Method) -> f64 {
    variant.adaptive_h.map_or(f64::NAN, |a| a.eta)
}

/// The run of `variant` at `eta` on Toro `test` at `per_unit`, at the variant's step.
fn planned(p: &Params, variant: &Method, eta: f64, test: usize, per_unit: usize) -> PlannedRun {
    planned_case(
        &at_eta(variant, eta),
        &toro_scene(test, per_unit),
        p.step_divisors.of(variant),
    )
}

/// Refuse a sweep that cannot check the choice: a variant without adaptive h, an eta that is
/// not a positive finite number or repeats, a list without the variant's own eta, fewer than
/// two resolutions or resolutions not increasing from the study's floor.
pub(super) fn validate(p: &Params) -> Result<(), StudyError> {
    if p.eta_variants.is_empty() {
        return Ok(());
    }
    if let Some(v) = p.eta_variants.iter().find(|v| v.adaptive_h.is_none()) {
        return Err(StudyError::parameter(format!(
            "eta_variants: '{v}' has no adaptive h, so no eta"
        )));
    }
    let bad = |e: &f64| !(*e > 0.0 && e.is_finite());
    let repeated = p
        .eta_values
        .iter()
        .enumerate()
        .any(|(i, e)| p.eta_values[..i].contains(e));
    if p.eta_values.iter().any(bad) || repeated {
        return Err(StudyError::parameter(format!(
            "eta_values: positive, finite and distinct, got {:?}",
            p.eta_values
        )));
    }
    if let Some(v) = p
        .eta_variants
        .iter()
        .find(|v| !p.eta_values.contains(&catalog_eta(v)))
    {
        return Err(StudyError::parameter(format!(
            "eta_values {:?} must hold '{v}''s own eta, {}",
            p.eta_values,
            catalog_eta(v)
        )));
    }
    super::resolutions("eta_per_unit", &p.eta_per_unit)
}

/// Every run of the sweep: variant, test, eta, resolution.
pub(super) fn eta_planned(p: &Params) -> Vec<PlannedRun> {
    let mut all = Vec::new();
    for v in &p.eta_variants {
        for &test in &p.tests {
            for &eta in &p.eta_values {
                for &n in &p.eta_per_unit {
                    all.push(planned(p, v, eta, test, n));
                }
            }
        }
    }
    all
}

/// One `eta` of one variant on one test: its runs, coarse to fine.
pub(super) struct EtaRuns {
    pub(super) eta: f64,
    pub(super) runs: Vec<RunOutcome>,
}

/// Another `eta` against the catalog's on one test.
pub(super) struct EtaComparison {
    pub(super) eta: f64,
    /// `L1(rho; eta) / L1(rho; catalog's eta)` over the resolutions where both completed.
    pub(super) ratio: PairedRatio,
    /// Those resolutions.
    pub(super) paired: Vec<usize>,
    /// Whether the catalog's eta has the lower L1(rho) ([`PairedRatio::incumbent_lower`]).
    pub(super) verdict: Verdict,
}

/// One variant's sweep on one test.
pub(super) struct EtaOnTest {
    pub(super) test: usize,
    pub(super) name: &'static str,
    /// Every eta's runs, in the catalog's order.
    pub(super) etas: Vec<EtaRuns>,
    /// Every other eta against the catalog's.
    pub(super) comparisons: Vec<EtaComparison>,
    /// "The catalog's eta is the choice on this test" ([`Verdict::at_every`] over
    /// `comparisons`).
    pub(super) catalog_is_choice: Verdict,
}

/// One variant's sweep on every test.
pub(super) struct EtaValidation {
    pub(super) variant: String,
    pub(super) catalog_eta: f64,
    pub(super) tests: Vec<EtaOnTest>,
}

impl EtaValidation {
    /// The tests on which "the catalog's eta is the choice" came out `v`.
    pub(super) fn tests_where(&self, v: Verdict) -> Vec<usize> {
        self.tests
            .iter()
            .filter(|t| t.catalog_is_choice == v)
            .map(|t| t.test)
            .collect()
    }
}

/// The sweep of every listed variant.
pub(super) fn eta_validations(
    p: &Params,
    runs: &StudyRuns,
) -> Result<Vec<EtaValidation>, StudyError> {
    p.eta_variants
        .iter()
        .map(|v| {
            let tests = p
                .tests
                .iter()
                .map(|&test| on_test(p, v, test, runs))
                .collect::<Result<_, StudyError>>()?;
            Ok(EtaValidation {
                variant: v.to_string(),
                catalog_eta: catalog_eta(v),
                tests,
            })
        })
        .collect()
}

fn on_test(p: &Params, v: &Method, test: usize, runs: &StudyRuns) -> Result<EtaOnTest, StudyError> {
    let etas: Vec<EtaRuns> = p
        .eta_values
        .iter()
        .map(|&eta| {
            let outcomes = p
                .eta_per_unit
                .iter()
                .map(|&n| {
                    let scene = toro_scene(test, n);
                    let c = case(&at_eta(v, eta), &scene, p.step_divisors.of(v), runs)?;
                    Ok(outcome(p, n, scene.particle_count(), c))
                })
                .collect::<Result<_, StudyError>>()?;
            Ok(EtaRuns {
                eta,
                runs: outcomes,
            })
        })
        .collect::<Result<_, StudyError>>()?;
    let own = catalog_eta(v);
    let incumbent = etas.iter().find(|e| e.eta == own).expect("validated");
    let comparisons: Vec<EtaComparison> = etas
        .iter()
        .filter(|e| e.eta != own)
        .map(|e| compare(incumbent, e))
        .collect();
    Ok(EtaOnTest {
        test,
        name: toro_scene(test, p.eta_per_unit[0]).name,
        catalog_is_choice: Verdict::at_every(comparisons.iter().map(|c| c.verdict)),
        etas,
        comparisons,
    })
}

/// L1(rho) of a run that completed.
fn l1_rho(o: &RunOutcome) -> Option<f64> {
    o.metrics.as_ref().map(|m| m.errors["rho"].l1)
}

fn compare(incumbent: &EtaRuns, other: &EtaRuns) -> EtaComparison {
    let pairs: Vec<(usize, f64, f64)> = incumbent
        .runs
        .iter()
        .zip(&other.runs)
        .filter_map(|(a, b)| Some((a.per_unit, l1_rho(a)?, l1_rho(b)?)))
        .collect();
    let ratio = PairedRatio::of(&pairs.iter().map(|&(_, a, b)| (a, b)).collect::<Vec<_>>());
    EtaComparison {
        eta: other.eta,
        verdict: ratio.incumbent_lower(),
        paired: pairs.iter().map(|p| p.0).collect(),
        ratio,
    }
}

/// The metric of "the catalog's eta is the choice" for `variant` on `test`.
fn choice_key(variant: &str, test: &str) -> String {
    format!("eta.{variant}.{test}.catalog_is_choice")
}

/// The metric of the ratio of L1(rho) at `eta` to the catalog's.
fn ratio_key(variant: &str, test: &str, eta: f64) -> String {
    format!("eta.{variant}.{test}.eta{eta}.ratio")
}

/// The sweep's metrics.
pub(super) fn eta_metrics(m: &mut MetricNames, p: &Params) {
    for v in &p.eta_variants {
        let own = catalog_eta(v);
        for &test in &p.tests {
            let t = toro_scene(test, MIN_SCENE).name;
            m.extend(Verdict::names(&choice_key(&v.to_string(), t)));
            m.extend_measured(
                p.eta_values
                    .iter()
                    .filter(|&&e| e != own)
                    .map(|&e| ratio_key(&v.to_string(), t, e)),
            );
        }
    }
}

/// Any resolution: only the scene's name is read.
const MIN_SCENE: usize = 100;

/// The section: per variant a table of every eta's L1(rho) on every test with the ratios to
/// the catalog's eta, then one sentence per variant.
pub(super) fn eta_section(r: &mut Report, p: &Params, all: &[EtaValidation]) {
    if all.is_empty() {
        return;
    }
    r.push(&format!(
        "\n## Eta validated on Toro's tests\n\nThe adaptive-h variants use the `eta` of `rho h = eta m` that is the default of `src/methods/grad_h.rs` (each variant's value is in its sentence below). That value was chosen with the shock-tube study's eta table on the shock tube it is scored on (reports/shock-tube.md, \"Sensitivity to eta\"); this section is its check on a second problem. Each variant runs at eta = {} on Toro {} at {} particles per unit length, at its step. Ratio: L1(rho) at that eta over L1(rho) at the catalog's eta, at the resolutions where both completed (a run that broke down is shown and left out of the ratio), as the geometric mean with a 95 % interval (Student t on the logarithms over those resolutions: the spread of the ratio with N, not a noise of the runs). The catalog's eta is \"lower\" than another when the whole interval is above one, and \"the choice\" on a test when it is lower than every other eta; one other eta lower by the whole interval refutes it; anything else is not established.\n",
        joined(&p.eta_values, |e| e.to_string()),
        joined(&p.tests, |t| t.to_string()),
        joined(&p.eta_per_unit, |n| n.to_string()),
    ));
    for v in all {
        variant_table(r, p, v);
    }
    r.push("\n");
    for v in all {
        r.push(&format!(
            "- `{}` (its runs at eta = {} on Toro {} at {} per unit, each at its step): eta = {} is the choice on {}; another eta is established lower on {}; not established on {}.{}\n",
            v.variant,
            joined(&p.eta_values, |e| e.to_string()),
            joined(&p.tests, |t| t.to_string()),
            joined(&p.eta_per_unit, |n| n.to_string()),
            v.catalog_eta,
            super::conclusions::tests_text(&v.tests_where(Verdict::Pass)),
            refuted_text(v),
            super::conclusions::tests_text(&v.tests_where(Verdict::NotEstablished)),
            breakdowns_text(v),
        ));
    }
}

/// `Toro 3 (eta 1.2, 2)` for the tests where another eta is established lower.
fn refuted_text(v: &EtaValidation) -> String {
    let refuted: Vec<String> = v
        .tests
        .iter()
        .filter(|t| t.catalog_is_choice == Verdict::Fail)
        .map(|t| {
            let lower = t
                .comparisons
                .iter()
                .filter(|c| c.verdict == Verdict::Fail)
                .map(|c| c.eta);
            format!("Toro {} (eta {})", t.test, joined(lower, |e| e.to_string()))
        })
        .collect();
    if refuted.is_empty() {
        "none".into()
    } else {
        refuted.join(", ")
    }
}

/// ` Runs that broke down: ...` or nothing.
fn breakdowns_text(v: &EtaValidation) -> String {
    let broke: Vec<String> = v
        .tests
        .iter()
        .flat_map(|t| {
            t.etas.iter().flat_map(move |e| {
                e.runs.iter().filter_map(move |o| {
                    o.class.breakdown.as_ref().map(|b| {
                        format!(
                            "Toro {} at eta = {}, {} per unit ({})",
                            t.test,
                            e.eta,
                            o.per_unit,
                            b.describe()
                        )
                    })
                })
            })
        })
        .collect();
    if broke.is_empty() {
        " No run of the sweep broke down.".into()
    } else {
        format!(" Runs that broke down: {}.", broke.join("; "))
    }
}

fn variant_table(r: &mut Report, p: &Params, v: &EtaValidation) {
    r.push(&format!("\n### `{}`\n\n", v.variant));
    let mut rows = Vec::new();
    for t in &v.tests {
        let key = choice_key(&v.variant, t.name);
        t.catalog_is_choice.record(r, &key);
        r.golden(key, serde_json::json!(t.catalog_is_choice));
        for e in &t.etas {
            let mut row = vec![format!("Toro {}", t.test), e.eta.to_string()];
            row.extend(
                e.runs
                    .iter()
                    .map(|o| match (&o.class.breakdown, l1_rho(o)) {
                        (Some(b), _) => format!("broke down: {}", b.describe()),
                        (None, Some(l1)) => sci(l1),
                        (None, None) => "-".into(),
                    }),
            );
            match t.comparisons.iter().find(|c| c.eta == e.eta) {
                Some(c) => {
                    let key = ratio_key(&v.variant, t.name, c.eta);
                    let (lo, hi) = c.ratio.ci95;
                    if c.ratio.ratio.is_finite() {
                        r.metric(key.clone(), c.ratio.ratio);
                        r.golden(
                            key,
                            serde_json::json!([round6(c.ratio.ratio), round6(lo), round6(hi)]),
                        );
                    }
                    row.push(format!("{:.3}", c.ratio.ratio));
                    row.push(format!("[{lo:.3}, {hi:.3}]"));
                    row.push(joined(&c.paired, |n| n.to_string()));
                    row.push(c.verdict.property_text().into());
                }
                None => row.extend([
                    "(the catalog's)".into(),
                    String::new(),
                    String::new(),
                    format!("the choice: {}", t.catalog_is_choice.property_text()),
                ]),
            }
            rows.push(row);
        }
    }
    let mut header = vec!["test".to_string(), "eta".to_string()];
    header.extend(
        p.eta_per_unit
            .iter()
            .map(|n| format!("L1(rho) at {n} per unit")),
    );
    header.extend([
        "ratio to the catalog's eta".to_string(),
        "95 % CI".to_string(),
        "paired at (per unit)".to_string(),
        "catalog's eta lower".to_string(),
    ]);
    r.table_owned(&header, &rows);
}
