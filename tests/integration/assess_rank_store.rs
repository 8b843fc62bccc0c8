//! `gspm assess --rank` with a results store, and the ranking and region split of a series
//! (issue 30, items 3 and 4): every state of a series ranked at its own N, its L1(rho) split by
//! region in the report; the built-in rows run and saved into `--store` the first time and read
//! back from it the next, with the same bits; a store that is not one refused with exit 2 and
//! nothing written.

use super::assess_cli::{book_series_args, json, ok, refused};
use crate::cli::Scratch;
use serde_json::Value;
use std::fs;

/// The built-in rows of a ranking (not the assessed state, not the peers).
fn builtin(ranking: &Value) -> Vec<&Value> {
    ranking
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["source"] != "external" && r["source"] != "peer")
        .collect()
}

fn with(args: &[&'static str], extra: &[&'static str], out: &'static str) -> Vec<&'static str> {
    let mut v: Vec<&str> = args
        .iter()
        .map(|a| if *a == "series" { out } else { a })
        .collect();
    v.extend(extra);
    v
}

#[test]
fn a_series_is_ranked_at_each_n_and_a_store_serves_its_rows_the_second_time() {
    let s = Scratch::new("rank-store");
    let p = s.path();
    let series = book_series_args(&[400, 800]);
    ok(p, &with(&series, &["--rank", "--store", "st"], "a"));
    ok(p, &with(&series, &["--rank", "--store", "st"], "b"));
    let (a, b) = (
        json(&p.join("a/summary.json")),
        json(&p.join("b/summary.json")),
    );
    for (k, n) in [400, 800].iter().enumerate() {
        let (first, again) = (&a["states"][k]["ranking"], &b["states"][k]["ranking"]);
        let rho = |r: &Value| r["l1"]["rho"].as_f64().unwrap();
        let rows = first.as_array().unwrap();
        assert!(rows.windows(2).all(|w| rho(&w[0]) <= rho(&w[1])), "N = {n}");
        assert_eq!(rows.iter().filter(|r| r["source"] == "external").count(), 1);
        let (computed, stored) = (builtin(first), builtin(again));
        assert!(computed.len() > 5, "N = {n}: {first}");
        assert!(
            computed.iter().all(|r| r["source"] == "computed"),
            "{first}"
        );
        assert!(stored.iter().all(|r| r["source"] == "stored"), "{again}");
        let l1 = |rows: &[&Value]| -> Vec<(String, String)> {
            rows.iter()
                .map(|r| (r["name"].to_string(), r["l1"].to_string()))
                .collect()
        };
        assert_eq!(
            l1(&computed),
            l1(&stored),
            "N = {n}: the store changed a row"
        );
        // each state's L1(rho) is split by region, the parts summing to it
        let st = &a["states"][k];
        let parts: f64 = st["regions"]["fields"]["rho"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["l1"].as_f64().unwrap())
            .sum();
        let whole = st["errors"]["rho"]["l1"].as_f64().unwrap();
        assert!(
            (parts - whole).abs() <= 1e-12 * whole,
            "N = {n}: {parts} vs {whole}"
        );
    }
    let report = fs::read_to_string(p.join("b/report.md")).unwrap();
    for needle in [
        "## Ranking at N = 400",
        "## Ranking at N = 800",
        "## Where the error lives: L1(rho) by region",
        "read from the results store (st), source `stored`, and 0 run now",
    ] {
        assert!(report.contains(needle), "report lacks {needle:?}\n{report}");
    }
    // not asked: a series is not ranked
    ok(p, &with(&series, &[], "c"));
    assert!(
        json(&p.join("c/summary.json"))["states"][0]
            .get("ranking")
            .is_none()
    );
}

#[test]
fn a_folder_that_is_not_a_store_is_refused_and_nothing_is_written() {
    let s = Scratch::new("rank-store-bad");
    let p = s.path();
    fs::create_dir(p.join("notes")).unwrap();
    fs::write(p.join("notes/todo.txt"), "mine\n").unwrap();
    let series = book_series_args(&[400, 800]);
    refused(
        p,
        &with(&series, &["--rank", "--store", "notes"], "out"),
        &["results store", "notes"],
    );
    assert_eq!(
        fs::read_to_string(p.join("notes/todo.txt")).unwrap(),
        "mine\n"
    );
    assert_eq!(fs::read_dir(p.join("notes")).unwrap().count(), 1);
    refused(
        p,
        &with(&series, &["--no-rank", "--store", "st"], "out"),
        &["--store", "--no-rank"],
    );
    assert!(!p.join("st").exists());
}
