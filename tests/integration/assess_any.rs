//! `gspm assess` on the user's own Riemann problem, at any N and on any domain (issue 30,
//! items 1 and 2): the exact Toro-1 state on [0, 1] scores L1 at round-off, a state of a count
//! the harness does not lay out is accepted and measured as the run measures its own, a series
//! of the book's Fortran states gives the orders an independent least-squares fit gives, and
//! every bad input exits 2 naming the input, with nothing written.

use super::assess_cli::{json, ok, refused};
use crate::cli::{Scratch, gspm_in};
use serde_json::Value;
use std::fs;
use std::path::Path;

/// Toro's test 1 sampled exactly at `t = 0.25` at `n` cell centres of [0, 1] (`x0 = 0.5`,
/// gamma = 1.4), written by `gspm exact riemann` and turned into a CSV state here.
pub(crate) fn exact_toro1(cwd: &Path, n: usize, name: &str) -> String {
    let xs: Vec<String> = (0..n)
        .map(|i| format!("{}", (i as f64 + 0.5) / n as f64))
        .collect();
    let o = gspm_in(
        cwd,
        &[
            "exact",
            "riemann",
            "--left",
            "1,0,1",
            "--right",
            "0.125,0,0.1",
            "--t",
            "0.25",
            "--x0",
            "0.5",
            "--x",
            &xs.join(","),
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut csv = String::from("x,rho,v,p,e\n");
    for s in v["samples"].as_array().unwrap() {
        let (rho, p) = (s["rho"].as_f64().unwrap(), s["p"].as_f64().unwrap());
        csv += &format!("{},{rho},{},{p},{}\n", s["x"], s["u"], p / (0.4 * rho));
    }
    fs::write(cwd.join(name), csv).unwrap();
    name.into()
}

pub(crate) const TORO1: [&str; 8] = [
    "--left",
    "1,0,1",
    "--right",
    "0.125,0,0.1",
    "--x0",
    "0.5",
    "--t",
    "0.25",
];

#[test]
fn the_exact_toro_1_state_on_the_unit_interval_scores_round_off() {
    let s = Scratch::new("toro1-exact");
    let f = exact_toro1(s.path(), 100, "toro1.csv");
    let mut args = vec!["assess", "riemann", "--input", &f, "--out", "given"];
    args.extend(TORO1);
    ok(s.path(), &args);
    ok(
        s.path(),
        &["assess", "toro-1", "--input", &f, "--out", "scene"],
    );
    for out in ["given", "scene"] {
        let j = json(&s.path().join(out).join("summary.json"));
        for q in ["rho", "v", "p", "e"] {
            let l1 = j["errors"][q]["l1"].as_f64().unwrap();
            assert!(l1 < 1e-15, "{out}: L1({q}) = {l1}");
        }
        // the window: the waves' span widened by 2 spacings (0.01), clear of the ends
        let (lo, hi) = (
            j["window"]["lo"].as_f64().unwrap(),
            j["window"]["hi"].as_f64().unwrap(),
        );
        let (head, shock) = (0.5 - 0.25 * 1.4f64.sqrt(), 0.5 + 0.25 * 1.7522);
        assert!((lo - (head - 0.02)).abs() < 1e-12, "{out}: lo = {lo}");
        assert!(hi > shock && hi < 0.995 - 0.02 + 1e-12, "{out}: hi = {hi}");
        assert!(
            j["window"]["rule"]
                .as_str()
                .unwrap()
                .contains("widened by 2 lengths")
        );
    }
    let report = fs::read_to_string(s.path().join("given/report.md")).unwrap();
    assert!(report.contains("## Where it is measured"), "{report}");
}

/// A shock-tube state of 300 particles (a 400-particle run's final state less its 100
/// leftmost particles) is accepted; in the run's own window it scores the run's errors
/// exactly (the same particles, the same sums), and in the rule's window it is scored too.
#[test]
fn a_300_particle_shock_tube_state_is_accepted_and_scored() {
    let s = Scratch::new("st300");
    ok(
        s.path(),
        &["run", "shock-tube", "--scheme", "sph", "--out", "run"],
    );
    let full = fs::read_to_string(s.path().join("run/final.csv")).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    let cut = [&lines[..1], &lines[101..]].concat().join("\n") + "\n";
    fs::write(s.path().join("st300.csv"), cut).unwrap();
    let run = json(&s.path().join("run/summary.json"));
    let w = &run["details"]["window"];
    let window = format!("{},{}", w[0], w[1]);
    ok(
        s.path(),
        &[
            "assess",
            "shock-tube",
            "--input",
            "st300.csv",
            "--window",
            &window,
            "--out",
            "a",
        ],
    );
    let a = json(&s.path().join("a/summary.json"));
    assert_eq!(a["particles"], 300);
    assert_eq!(a["errors"], run["errors"]);
    ok(
        s.path(),
        &["assess", "shock-tube", "--input", "st300.csv", "--out", "b"],
    );
    let b = json(&s.path().join("b/summary.json"));
    assert_eq!(b["particles"], 300);
    let l1 = b["errors"]["rho"]["l1"].as_f64().unwrap();
    assert!(l1 > 0.0 && l1 < 0.1, "L1(rho) = {l1}");
    assert!(
        b["window"]["rule"]
            .as_str()
            .unwrap()
            .contains("smoothing length h")
    );
}

/// The book-Fortran states at N = 400 ... 6400 as one series: the orders of `summary.json`
/// against a least-squares fit written here (closed-form slope, residual standard error,
/// the tabulated t quantile for 3 degrees of freedom).
#[test]
fn a_series_of_the_books_states_gives_the_independent_fits_orders() {
    let s = Scratch::new("book-series");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/peers/liu-book-fortran");
    let counts = [400usize, 800, 1600, 3200, 6400];
    let inputs: Vec<String> = counts
        .iter()
        .map(|n| {
            ["f_xv.dat", "f_state.dat", "f_other.dat"]
                .map(|f| dir.join(format!("n{n}")).join(f).display().to_string())
                .join(",")
        })
        .collect();
    let mut args = vec!["assess", "shock-tube"];
    // given fine to coarse: the series is put in order of N
    for i in inputs.iter().rev() {
        args.extend(["--input", i.as_str()]);
    }
    args.extend([
        "--columns",
        super::assess_cli::BOOK_COLUMNS,
        "--out",
        "series",
    ]);
    ok(s.path(), &args);
    let j = json(&s.path().join("series/summary.json"));
    assert_eq!(j["particles"], serde_json::json!(counts));
    let x: Vec<f64> = counts.iter().map(|&n| (1.0 / n as f64).ln()).collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    for q in ["rho", "v", "p", "e"] {
        let y: Vec<f64> = j["states"]
            .as_array()
            .unwrap()
            .iter()
            .map(|st| st["errors"][q]["l1"].as_f64().unwrap().ln())
            .collect();
        let (mx, my) = (mean(&x), mean(&y));
        let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
        let slope = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - mx) * (b - my))
            .sum::<f64>()
            / sxx;
        let ssr: f64 = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (b - my - slope * (a - mx)).powi(2))
            .sum();
        let half = 3.182_446_305_284_263 * (ssr / 3.0 / sxx).sqrt();
        let o = &j["orders"][q];
        let got = |k: &str| o[k].as_f64().unwrap();
        assert!((got("value") - slope).abs() < 1e-12, "{q}: {o} vs {slope}");
        assert!((got("ci_low") - (slope - half)).abs() < 1e-10, "{q}: {o}");
        assert!((got("ci_high") - (slope + half)).abs() < 1e-10, "{q}: {o}");
        let pairwise = o["pairwise"].as_array().unwrap();
        for (k, p) in pairwise.iter().enumerate() {
            let by_hand = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
            assert!((p.as_f64().unwrap() - by_hand).abs() < 1e-12, "{q}: {o}");
        }
        assert_eq!(pairwise.len(), 4);
    }
    let report = fs::read_to_string(s.path().join("series/report.md")).unwrap();
    assert!(report.contains("## Observed orders of L1"), "{report}");
}

#[test]
fn every_bad_input_of_the_users_problem_and_of_a_series_exits_2_and_writes_nothing() {
    let s = Scratch::new("any-bad");
    let p = s.path();
    let f = exact_toro1(p, 100, "toro1.csv");
    let coarse = exact_toro1(p, 50, "toro1-50.csv");
    let given = |extra: &[&str], needles: &[&str]| {
        let mut args = vec!["assess", "riemann", "--input", &f, "--out", "out"];
        args.extend(extra);
        refused(p, &args, needles);
    };
    let with = |replace: &[(&str, &str)]| {
        let mut a: Vec<String> = TORO1.iter().map(|s| s.to_string()).collect();
        for (option, value) in replace {
            let i = a.iter().position(|x| x == option).unwrap();
            a[i + 1] = value.to_string();
        }
        a
    };
    let run = |replace: &[(&str, &str)], extra: &[&str], needles: &[&str]| {
        let a = with(replace);
        let mut args: Vec<&str> = a.iter().map(String::as_str).collect();
        args.extend(extra);
        given(&args, needles);
    };
    // a window outside the state, and one that is no interval
    run(
        &[],
        &["--window", "-0.5,0.9"],
        &["--window -0.5,0.9", "outside the state"],
    );
    run(
        &[],
        &["--window", "0.9,0.2"],
        &["--window 0.9,0.2", "LO < HI"],
    );
    // states that are no gas, and a gamma of no gas
    run(&[("--left", "0,0,1")], &[], &["--left 0,0,1", "density"]);
    run(
        &[("--right", "0.125,0,-0.1")],
        &[],
        &["--right 0.125,0,-0.1", "pressure"],
    );
    run(&[("--left", "1,0")], &[], &["--left 1,0", "3 numbers"]);
    run(&[], &["--gamma", "1"], &["--gamma 1", "> 1"]);
    // a time before the waves have left the discontinuity by one spacing (0.01)
    run(
        &[("--t", "0.001")],
        &[],
        &["--t 0.001", "have not separated"],
    );
    // the problem's options are the given problem's, and it needs its time and x0
    refused(
        p,
        &[
            "assess", "toro-1", "--input", &f, "--left", "1,0,1", "--out", "out",
        ],
        &["--left", "this option is for `gspm assess riemann`"],
    );
    for (missing, needle) in [("--t", "needs the state's time"), ("--x0", "position")] {
        let i = TORO1.iter().position(|o| *o == missing).unwrap();
        let rest = [&TORO1[..i], &TORO1[i + 2..]].concat();
        let mut args = vec!["assess", "riemann", "--input", &f, "--out", "out"];
        args.extend(rest);
        refused(p, &args, &[missing, needle]);
    }
    // two states of a series at the same N
    given(
        &[TORO1.as_slice(), &["--input", &f]].concat(),
        &["--input toro1.csv", "must differ in N"],
    );
    // a series mixing problems: the coarse state's density tripled
    let tripled: String = fs::read_to_string(p.join(&coarse))
        .unwrap()
        .lines()
        .enumerate()
        .map(|(k, l)| {
            let mut c: Vec<String> = l.split(',').map(str::to_string).collect();
            if k > 0 {
                c[1] = (3.0 * c[1].parse::<f64>().unwrap()).to_string();
            }
            c.join(",") + "\n"
        })
        .collect();
    fs::write(p.join("other.csv"), tripled).unwrap();
    given(
        &[TORO1.as_slice(), &["--input", "other.csv"]].concat(),
        &["--input other.csv", "states of one problem"],
    );
    // the TNT slab has its own regions
    refused(
        p,
        &[
            "assess", "tnt-slab", "--input", &f, "--window", "0.1,0.2", "--out", "out",
        ],
        &["--window 0.1,0.2", "applies to Riemann problems"],
    );
}

/// `--rank` (the default for a scene's state on the harness's layout): the state among the
/// built-in variants run now and the book's peer state, sorted by L1(rho); a run's own state
/// sits beside its variant's row with the same errors, and a state the built-in methods cannot
/// run beside is refused when `--rank` is asked for.
#[test]
fn a_scenes_state_is_ranked_among_the_variants_and_the_peers() {
    let s = Scratch::new("rank");
    let p = s.path();
    ok(
        p,
        &["run", "shock-tube", "--variant", "gspm", "--out", "run"],
    );
    ok(
        p,
        &[
            "assess",
            "shock-tube",
            "--input",
            "run/final.csv",
            "--label",
            "mine",
            "--out",
            "a",
        ],
    );
    let j = json(&p.join("a/summary.json"));
    let rows = j["ranking"].as_array().unwrap();
    let rho = |r: &Value| r["l1"]["rho"].as_f64().unwrap();
    assert!(rows.windows(2).all(|w| rho(&w[0]) <= rho(&w[1])));
    let find = |name: &str| rows.iter().find(|r| r["name"] == name).unwrap();
    assert_eq!(find("mine")["source"], "external");
    assert_eq!(find("mine")["l1"], find("gspm")["l1"]);
    assert_eq!(find("gspm")["source"], "computed");
    assert_eq!(find("liu-book-fortran")["source"], "peer");
    assert_eq!(
        rho(find("mine")),
        j["errors"]["rho"]["l1"].as_f64().unwrap()
    );
    let report = fs::read_to_string(p.join("a/report.md")).unwrap();
    assert!(report.contains("By L1(rho), `mine` ("), "{report}");
    ok(
        p,
        &[
            "assess",
            "shock-tube",
            "--input",
            "run/final.csv",
            "--no-rank",
            "--out",
            "b",
        ],
    );
    assert!(json(&p.join("b/summary.json")).get("ranking").is_none());
    let f = exact_toro1(p, 100, "toro1.csv");
    let mut args = vec!["assess", "riemann", "--input", &f, "--rank", "--out", "out"];
    args.extend(TORO1);
    refused(p, &args, &["--rank", "cannot be ranked"]);
}
