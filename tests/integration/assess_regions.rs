//! `gspm assess`'s L1 split by region (issue 30, item 4): the regions partition the window in
//! order, the parts sum to the whole L1 on a run's own final state, they are all at round-off
//! on an exact state, and the report shows the split and an error chart per field.

use super::assess_any::{TORO1, exact_toro1};
use super::assess_cli::{ASSESS_ST_FINAL, json, ok};
use crate::cli::Scratch;
use serde_json::Value;
use std::fs;

const REGIONS: [&str; 7] = [
    "left",
    "left rarefaction",
    "left star",
    "contact",
    "right star",
    "right shock",
    "right",
];

/// Each field's regions are the seven of a rarefaction-contact-shock problem, in order, and
/// partition the window; returns, per field, `(sum of the parts, particles counted)`.
fn parts(summary: &Value) -> Vec<(String, f64, u64)> {
    let (lo, hi) = (
        summary["window"]["lo"].as_f64(),
        summary["window"]["hi"].as_f64(),
    );
    let fields = summary["regions"]["fields"].as_object().unwrap();
    assert_eq!(fields.len(), 4, "{fields:?}");
    fields
        .iter()
        .map(|(q, regions)| {
            let regions = regions.as_array().unwrap();
            let names: Vec<&str> = regions
                .iter()
                .map(|r| r["region"].as_str().unwrap())
                .collect();
            assert_eq!(names, REGIONS, "{q}");
            assert_eq!(regions[0]["lo"].as_f64(), lo, "{q}");
            assert_eq!(regions[6]["hi"].as_f64(), hi, "{q}");
            for w in regions.windows(2) {
                assert_eq!(w[0]["hi"], w[1]["lo"], "{q}: {w:?}");
            }
            let sum = regions.iter().map(|r| r["l1"].as_f64().unwrap()).sum();
            let n = regions
                .iter()
                .map(|r| r["particles"].as_u64().unwrap())
                .sum();
            (q.clone(), sum, n)
        })
        .collect()
}

#[test]
fn a_run_s_final_state_splits_its_l1_into_parts_that_sum_to_it() {
    let s = Scratch::new("regions-run");
    ok(
        s.path(),
        &[
            "run",
            "shock-tube",
            "--variant",
            "sph",
            "--particles",
            "400",
            "--out",
            "st",
        ],
    );
    ok(s.path(), &ASSESS_ST_FINAL);
    let j = json(&s.path().join("a/summary.json"));
    let in_window = j["details"]["metrics"]["window_particles"]
        .as_u64()
        .unwrap();
    for (q, sum, n) in parts(&j) {
        let l1 = j["errors"][&q]["l1"].as_f64().unwrap();
        assert!(l1 > 1e-4, "{q}: L1 {l1}");
        assert!(
            (sum - l1).abs() <= 1e-12 * l1,
            "{q}: parts {sum} against L1 {l1}"
        );
        assert_eq!(n, in_window, "{q}");
    }
    // the waves' bands hold particles: the split says something
    let rho = j["regions"]["fields"]["rho"].as_array().unwrap();
    for k in [1, 3, 5] {
        assert!(rho[k]["particles"].as_u64().unwrap() > 0, "{}", rho[k]);
        assert!(rho[k]["l1"].as_f64().unwrap() > 0.0, "{}", rho[k]);
    }
    let report = fs::read_to_string(s.path().join("a/report.md")).unwrap();
    assert!(report.contains("## Where the error lives"), "{report}");
    assert!(report.contains("within 4 lengths"), "{report}");
    for q in ["rho", "v", "p", "e"] {
        let svg = fs::read_to_string(s.path().join(format!("a/error-{q}.svg"))).unwrap();
        assert!(
            svg.contains("right shock"),
            "error-{q}.svg has no shock band"
        );
    }
}

#[test]
fn an_exact_state_has_every_part_at_round_off() {
    let s = Scratch::new("regions-exact");
    let f = exact_toro1(s.path(), 200, "toro1.csv");
    let mut args = vec!["assess", "riemann", "--input", &f, "--out", "a"];
    args.extend(TORO1);
    ok(s.path(), &args);
    let j = json(&s.path().join("a/summary.json"));
    for (q, sum, n) in parts(&j) {
        assert!(sum < 1e-15, "{q}: {sum}");
        assert!(n > 100, "{q}: {n} particles");
    }
    for r in j["regions"]["fields"]["rho"].as_array().unwrap() {
        assert!(r["l1"].as_f64().unwrap() < 1e-15, "{r}");
    }
}
