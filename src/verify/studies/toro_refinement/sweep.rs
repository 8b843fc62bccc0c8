//! A sweep of one setting on Toro's tests (issue 29, item 4): a choice made on another
//! problem validated on a second one. The adaptive-h variants' `eta` was chosen with the
//! shock-tube study's eta table, on the shock tube it is scored on; the TNT candidate's
//! `h0 = 2 dx` was chosen on the TNT slab. Each [`Setting`] is swept at several values and
//! resolutions; on each test, each other value is compared with the one under test by the
//! ratio of their L1(rho) at the resolutions where both completed ([`PairedRatio`]); "the
//! value under test is the choice" holds on a test when its L1(rho) is the lower against
//! every other value by the whole interval, fails when some other value is lower by the whole
//! interval, and is otherwise not established ([`Verdict::at_every`]).

use super::params::Params;
use super::refinement::outcome;
use super::results::RunOutcome;
pub(super) use super::setting::Setting;
use crate::evaluation::paired::PairedRatio;
use crate::evaluation::verdict::Verdict;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::TORO_H_RATIO;
use crate::report::{Report, joined, round6, sci};
use crate::verify::studies::riemann_case::{case, planned_case};
use crate::verify::studies::{MetricNames, StudyError, StudyRuns};

/// The run of `variant` at `value` of `s` on Toro `test` at `per_unit`, at the variant's step.
fn planned(
    p: &Params,
    s: Setting,
    variant: &Method,
    value: f64,
    test: usize,
    per_unit: usize,
) -> PlannedRun {
    planned_case(
        &s.method(variant, value),
        &s.scene(test, per_unit, value),
        p.step_divisors.of(variant),
    )
}

/// Refuse a sweep of `s` that cannot check the choice: a variant the setting does not fit, a
/// value that is not a positive finite number or repeats, a list without the value under
/// test (for h/dx, also without the Toro scene's own 1.5), fewer than two resolutions or
/// resolutions not increasing from the study's floor.
pub(super) fn validate(p: &Params, s: Setting) -> Result<(), StudyError> {
    let variants = s.variants(p);
    if variants.is_empty() {
        return Ok(());
    }
    if let Some(why) = variants.iter().find_map(|v| s.unfit(v)) {
        return Err(StudyError::parameter(format!(
            "{}: {why}",
            s.catalog_key("variants")
        )));
    }
    let values = s.values(p);
    let bad = |e: &f64| !(*e > 0.0 && e.is_finite());
    let repeated = values
        .iter()
        .enumerate()
        .any(|(i, e)| values[..i].contains(e));
    if values.iter().any(bad) || repeated {
        return Err(StudyError::parameter(format!(
            "{}: positive, finite and distinct, got {values:?}",
            s.catalog_key("values")
        )));
    }
    if s == Setting::HOverDx {
        validate_h_ratio_choice(p)?;
    }
    if let Some(v) = variants.iter().find(|v| !values.contains(&s.choice(p, v))) {
        return Err(StudyError::parameter(format!(
            "{} {values:?} must hold '{v}''s own {}, {}",
            s.catalog_key("values"),
            s.name(),
            s.choice(p, v)
        )));
    }
    super::resolutions(&s.catalog_key("per_unit"), s.per_unit(p))
}

/// The h/dx sweep needs its value under test, and the Toro scene's own h/dx to compare it
/// with.
fn validate_h_ratio_choice(p: &Params) -> Result<(), StudyError> {
    match p.h_ratio_choice {
        Some(c) if c > 0.0 && c.is_finite() => {}
        other => {
            return Err(StudyError::parameter(format!(
                "h_ratio_choice: a positive finite h/dx is needed with h_ratio_variants, got {other:?}"
            )));
        }
    }
    if !p.h_ratio_values.contains(&TORO_H_RATIO) {
        return Err(StudyError::parameter(format!(
            "h_ratio_values {:?} must hold the Toro scene's own h/dx, {TORO_H_RATIO}",
            p.h_ratio_values
        )));
    }
    Ok(())
}

/// Every run of every sweep: setting, variant, test, value, resolution.
pub(super) fn sweep_planned(p: &Params) -> Vec<PlannedRun> {
    let mut all = Vec::new();
    for s in Setting::ALL {
        for v in s.variants(p) {
            for &test in &p.tests {
                for &value in s.values(p) {
                    for &n in s.per_unit(p) {
                        all.push(planned(p, s, v, value, test, n));
                    }
                }
            }
        }
    }
    all
}

/// One value of one variant on one test: its runs, coarse to fine.
pub(super) struct ValueRuns {
    pub(super) value: f64,
    pub(super) runs: Vec<RunOutcome>,
}

/// Another value against the one under test on one test.
pub(super) struct Comparison {
    pub(super) value: f64,
    /// `L1(rho; value) / L1(rho; value under test)` over the resolutions where both
    /// completed.
    pub(super) ratio: PairedRatio,
    /// Those resolutions.
    pub(super) paired: Vec<usize>,
    /// Whether the value under test has the lower L1(rho) ([`PairedRatio::incumbent_lower`]).
    pub(super) verdict: Verdict,
}

/// One variant's sweep on one test.
pub(super) struct SweepOnTest {
    pub(super) test: usize,
    pub(super) name: &'static str,
    /// Every value's runs, in the catalog's order.
    pub(super) values: Vec<ValueRuns>,
    /// Every other value against the one under test.
    pub(super) comparisons: Vec<Comparison>,
    /// "The value under test is the choice on this test" ([`Verdict::at_every`] over
    /// `comparisons`).
    pub(super) choice_holds: Verdict,
}

/// One variant's sweep of one setting on every test.
pub(super) struct SettingSweep {
    pub(super) setting: Setting,
    pub(super) variant: String,
    /// The value under test.
    pub(super) choice: f64,
    pub(super) tests: Vec<SweepOnTest>,
}

impl SettingSweep {
    /// The tests on which "the value under test is the choice" came out `v`.
    pub(super) fn tests_where(&self, v: Verdict) -> Vec<usize> {
        self.tests
            .iter()
            .filter(|t| t.choice_holds == v)
            .map(|t| t.test)
            .collect()
    }
}

/// The sweep of `s` for every listed variant.
pub(super) fn sweeps(
    p: &Params,
    s: Setting,
    runs: &StudyRuns,
) -> Result<Vec<SettingSweep>, StudyError> {
    s.variants(p)
        .iter()
        .map(|v| {
            let tests = p
                .tests
                .iter()
                .map(|&test| on_test(p, s, v, test, runs))
                .collect::<Result<_, StudyError>>()?;
            Ok(SettingSweep {
                setting: s,
                variant: v.to_string(),
                choice: s.choice(p, v),
                tests,
            })
        })
        .collect()
}

fn on_test(
    p: &Params,
    s: Setting,
    v: &Method,
    test: usize,
    runs: &StudyRuns,
) -> Result<SweepOnTest, StudyError> {
    let values: Vec<ValueRuns> = s
        .values(p)
        .iter()
        .map(|&value| {
            let outcomes = s
                .per_unit(p)
                .iter()
                .map(|&n| {
                    let scene = s.scene(test, n, value);
                    let c = case(&s.method(v, value), &scene, p.step_divisors.of(v), runs)?;
                    Ok(outcome(p, n, scene.particle_count(), c))
                })
                .collect::<Result<_, StudyError>>()?;
            Ok(ValueRuns {
                value,
                runs: outcomes,
            })
        })
        .collect::<Result<_, StudyError>>()?;
    let own = s.choice(p, v);
    let incumbent = values.iter().find(|e| e.value == own).expect("validated");
    let comparisons: Vec<Comparison> = values
        .iter()
        .filter(|e| e.value != own)
        .map(|e| compare(incumbent, e))
        .collect();
    Ok(SweepOnTest {
        test,
        name: s.scene(test, s.per_unit(p)[0], own).name,
        choice_holds: Verdict::at_every(comparisons.iter().map(|c| c.verdict)),
        values,
        comparisons,
    })
}

/// L1(rho) of a run that completed.
fn l1_rho(o: &RunOutcome) -> Option<f64> {
    o.metrics.as_ref().map(|m| m.errors["rho"].l1)
}

fn compare(incumbent: &ValueRuns, other: &ValueRuns) -> Comparison {
    let pairs: Vec<(usize, f64, f64)> = incumbent
        .runs
        .iter()
        .zip(&other.runs)
        .filter_map(|(a, b)| Some((a.per_unit, l1_rho(a)?, l1_rho(b)?)))
        .collect();
    let ratio = PairedRatio::of(&pairs.iter().map(|&(_, a, b)| (a, b)).collect::<Vec<_>>());
    Comparison {
        value: other.value,
        verdict: ratio.incumbent_lower(),
        paired: pairs.iter().map(|p| p.0).collect(),
        ratio,
    }
}

/// The metric of "the value under test is the choice" for `variant` on `test`
/// (`eta.V.T.catalog_is_choice`, `h_ratio.V.T.candidate_is_choice`).
fn choice_key(s: Setting, variant: &str, test: &str) -> String {
    format!(
        "{}.{variant}.{test}.{}_is_choice",
        s.key(),
        s.chooser_word()
    )
}

/// The metric of the ratio of L1(rho) at `value` to the value under test's.
fn ratio_key(s: Setting, variant: &str, test: &str, value: f64) -> String {
    format!("{0}.{variant}.{test}.{0}{value}.ratio", s.key())
}

/// The sweeps' metrics.
pub(super) fn sweep_metrics(m: &mut MetricNames, p: &Params) {
    for s in Setting::ALL {
        for v in s.variants(p) {
            let own = s.choice(p, v);
            for &test in &p.tests {
                let t = super::jobs::toro_scene(test, MIN_SCENE).name;
                m.extend(Verdict::names(&choice_key(s, &v.to_string(), t)));
                m.extend_measured(
                    s.values(p)
                        .iter()
                        .filter(|&&e| e != own)
                        .map(|&e| ratio_key(s, &v.to_string(), t, e)),
                );
            }
        }
    }
}

/// Any resolution: only the scene's name is read.
const MIN_SCENE: usize = 100;

/// The sections, one per setting swept: per variant a table of every value's L1(rho) on
/// every test with the ratios to the value under test, then one sentence per variant.
pub(super) fn sweep_sections(r: &mut Report, p: &Params, all: &[SettingSweep]) {
    for s in Setting::ALL {
        let of: Vec<&SettingSweep> = all.iter().filter(|w| w.setting == s).collect();
        if of.is_empty() {
            continue;
        }
        r.push(&section_intro(p, s));
        for w in &of {
            variant_table(r, p, w);
        }
        r.push("\n");
        for w in &of {
            r.push(&sentence(p, w));
        }
    }
}

/// The section's heading and what it runs and how it judges.
fn section_intro(p: &Params, s: Setting) -> String {
    let runs = format!(
        "Toro {} at {} particles per unit length",
        joined(&p.tests, |t| t.to_string()),
        joined(s.per_unit(p), |n| n.to_string()),
    );
    let ratio = "as the geometric mean with a 95 % interval (Student t on the logarithms over those resolutions: the spread of the ratio with N, not a noise of the runs)";
    match s {
        Setting::Eta => format!(
            "\n## Eta validated on Toro's tests\n\nThe adaptive-h variants use the `eta` of `rho h = eta m` that is the default of `src/methods/grad_h.rs` (each variant's value is in its sentence below). That value was chosen with the shock-tube study's eta table on the shock tube it is scored on (reports/shock-tube.md, \"Sensitivity to eta\"); this section is its check on a second problem. Each variant runs at eta = {} on {runs}, at its step. Ratio: L1(rho) at that eta over L1(rho) at the catalog's eta, at the resolutions where both completed (a run that broke down is shown and left out of the ratio), {ratio}. The catalog's eta is \"lower\" than another when the whole interval is above one, and \"the choice\" on a test when it is lower than every other eta; one other eta lower by the whole interval refutes it; anything else is not established.\n",
            joined(s.values(p), |e| e.to_string()),
        ),
        Setting::HOverDx => format!(
            "\n## The TNT candidate's h/dx validated on Toro's tests\n\nThe TNT slab's candidate schemes (verification/scenes/tnt-slab-gcs-h2-w3.toml) use h0 = {choice} dx, a value chosen by looking at the TNT slab's own results (reports/tnt-slab.md), the problem it is scored on; this section is its check on a second problem. The value under test is the candidate's h/dx = {choice}; Toro's scenes use h/dx = {TORO_H_RATIO}. Each variant runs at h/dx = {} (`gspm run toro-N --particles P --h R/P`) on {runs}, at the Toro scene's own step, the same at every h/dx: dt = t_end / ceil(t_end / (0.2 (1.5 dx) / c_max)), fixed from h = 1.5 dx (`RiemannScene::toro`), so its Courant number with respect to h falls as h/dx grows, and the error window is built from the scene's nominal 1.5 dx at every h/dx. Ratio: L1(rho) at that h/dx over L1(rho) at h/dx = {choice}, at the resolutions where both completed (a run that broke down is shown and left out of the ratio), {ratio}. The candidate's h/dx is \"lower\" than another when the whole interval is above one, and \"the choice\" on a test when it is lower than every other h/dx; one other h/dx lower by the whole interval refutes it; anything else is not established.\n",
            joined(s.values(p), |e| e.to_string()),
            choice = p.h_ratio_choice.unwrap_or(f64::NAN),
        ),
    }
}

/// The sentence on one variant's sweep, built from its verdicts.
fn sentence(p: &Params, w: &SettingSweep) -> String {
    let s = w.setting;
    format!(
        "- `{}` (its runs at {name} = {} on Toro {} at {} per unit, each at its step): {name} = {} is the choice on {}; another {name} is established lower on {}; not established on {}.{}\n",
        w.variant,
        joined(s.values(p), |e| e.to_string()),
        joined(&p.tests, |t| t.to_string()),
        joined(s.per_unit(p), |n| n.to_string()),
        w.choice,
        super::conclusions::tests_text(&w.tests_where(Verdict::Pass)),
        refuted_text(w),
        super::conclusions::tests_text(&w.tests_where(Verdict::NotEstablished)),
        breakdowns_text(w),
        name = s.name(),
    )
}

/// `Toro 3 (eta 1.2, 2)` for the tests where another value is established lower.
fn refuted_text(w: &SettingSweep) -> String {
    let refuted: Vec<String> = w
        .tests
        .iter()
        .filter(|t| t.choice_holds == Verdict::Fail)
        .map(|t| {
            let lower = t
                .comparisons
                .iter()
                .filter(|c| c.verdict == Verdict::Fail)
                .map(|c| c.value);
            format!(
                "Toro {} ({} {})",
                t.test,
                w.setting.name(),
                joined(lower, |e| e.to_string())
            )
        })
        .collect();
    if refuted.is_empty() {
        "none".into()
    } else {
        refuted.join(", ")
    }
}

/// ` Runs that broke down: ...` or nothing.
fn breakdowns_text(w: &SettingSweep) -> String {
    let name = w.setting.name();
    let broke: Vec<String> = w
        .tests
        .iter()
        .flat_map(|t| {
            t.values.iter().flat_map(move |e| {
                e.runs.iter().filter_map(move |o| {
                    o.class.breakdown.as_ref().map(|b| {
                        format!(
                            "Toro {} at {name} = {}, {} per unit ({})",
                            t.test,
                            e.value,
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

fn variant_table(r: &mut Report, p: &Params, w: &SettingSweep) {
    let s = w.setting;
    r.push(&format!("\n### `{}`\n\n", w.variant));
    let mut rows = Vec::new();
    for t in &w.tests {
        let key = choice_key(s, &w.variant, t.name);
        t.choice_holds.record(r, &key);
        r.golden(key, serde_json::json!(t.choice_holds));
        for e in &t.values {
            let mut row = vec![format!("Toro {}", t.test), e.value.to_string()];
            row.extend(
                e.runs
                    .iter()
                    .map(|o| match (&o.class.breakdown, l1_rho(o)) {
                        (Some(b), _) => format!("broke down: {}", b.describe()),
                        (None, Some(l1)) => sci(l1),
                        (None, None) => "-".into(),
                    }),
            );
            match t.comparisons.iter().find(|c| c.value == e.value) {
                Some(c) => {
                    let key = ratio_key(s, &w.variant, t.name, c.value);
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
                    format!("(the {})", s.chooser()),
                    String::new(),
                    String::new(),
                    format!("the choice: {}", t.choice_holds.property_text()),
                ]),
            }
            rows.push(row);
        }
    }
    let mut header = vec!["test".to_string(), s.name().to_string()];
    header.extend(
        s.per_unit(p)
            .iter()
            .map(|n| format!("L1(rho) at {n} per unit")),
    );
    header.extend([
        format!("ratio to the {} {}", s.chooser(), s.name()),
        "95 % CI".to_string(),
        "paired at (per unit)".to_string(),
        format!("{} {} lower", s.chooser(), s.name()),
    ]);
    r.table(&header, &rows);
}
