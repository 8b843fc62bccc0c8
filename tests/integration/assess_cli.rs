//! `gspm assess` driven as a user would: a run's own `final.csv` assessed reproduces that
//! run's measurements exactly (shock tube, TNT slab, function scene), the book's split
//! Fortran files are read, and every bad input of issue 15 exits 2 naming the file, line and
//! column, with nothing written.

use crate::cli::{Scratch, gspm_in};
use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

fn text(o: &Output) -> String {
    format!(
        "exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

pub(crate) fn ok(cwd: &Path, args: &[&str]) {
    let o = gspm_in(cwd, args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "gspm {}\n{}",
        args.join(" "),
        text(&o)
    );
}

/// `gspm assess shock-tube` of a run's final state `st/final.csv` into `a`.
pub(crate) const ASSESS_ST_FINAL: [&str; 6] = [
    "assess",
    "shock-tube",
    "--input",
    "st/final.csv",
    "--out",
    "a",
];

pub(crate) fn json(path: &Path) -> Value {
    let t = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&t).unwrap()
}

/// Run `scene` with `run_args`, assess its `final.csv`, and compare the measurements.
fn assess_reproduces_run(scene: &str, run_args: &[&str], keys: &[&str]) {
    let s = Scratch::new(scene);
    let mut args = vec!["run", scene, "--out", "run"];
    args.extend(run_args);
    ok(s.path(), &args);
    ok(
        s.path(),
        &[
            "assess",
            scene,
            "--input",
            "run/final.csv",
            "--out",
            "assessed",
        ],
    );
    let run = json(&s.path().join("run/summary.json"));
    let assessed = json(&s.path().join("assessed/summary.json"));
    assert_eq!(run["errors"], assessed["errors"], "{scene}: errors");
    assert!(run["errors"].as_object().is_some_and(|e| !e.is_empty()));
    for k in keys {
        assert_eq!(
            run["details"][k], assessed["details"][k],
            "{scene}: details.{k}"
        );
        assert!(
            !run["details"][k].is_null(),
            "{scene}: run has no details.{k}"
        );
    }
    // a particle state carries its h (the function scene's samples do not: assess reports
    // that scene's coverage with its nominal h)
    if scene != "discontinuous-function" {
        assert_eq!(
            run["details"]["region_coverage"], assessed["details"]["region_coverage"],
            "{scene}: details.region_coverage"
        );
    }
    assert_eq!(run["scene"], assessed["scene"]);
    assert_eq!(run["particles"], assessed["particles"]);
    let source = &assessed["source"];
    assert_eq!(source["files"][0]["file"], "run/final.csv");
    assert_eq!(
        source["files"][0]["sha256"].as_str().map(str::len),
        Some(64)
    );
    assert!(s.path().join("assessed/report.md").is_file());
}

#[test]
fn assessing_a_runs_final_csv_reproduces_its_measurements_bit_for_bit() {
    assess_reproduces_run(
        "shock-tube",
        &["--variant", "sph+book-c"],
        &["metrics", "window", "h", "waves_inside_window"],
    );
    assess_reproduces_run(
        "shock-tube",
        &["--scheme", "gspm", "--particles", "800"],
        &["metrics", "window"],
    );
    assess_reproduces_run(
        "tnt-slab",
        &["--scheme", "sph", "--particles", "200"],
        &["metrics", "reference", "regions", "burn"],
    );
    assess_reproduces_run(
        "discontinuous-function",
        &["--scheme", "cspm"],
        &["h", "dx", "field"],
    );
}

/// The state's own smoothing length (a `--h`, a `--h-ratio`, adaptive `h`) never enters the
/// error regions: the regions are the scene's, so `assess`, which knows only the scene,
/// reproduces every measurement of the run (issue 27: `--h-ratio 100` on the slab once cut
/// its own region to 180 of 1000 particles and scored 22 times better, while `assess` on the
/// same file found 73 times worse).
#[test]
fn run_and_assess_agree_whatever_h_the_run_was_given() {
    let regions = &["metrics", "window", "h0"];
    assess_reproduces_run("shock-tube", &["--scheme", "sph", "--h", "0.03"], regions);
    assess_reproduces_run(
        "shock-tube",
        &["--variant", "sph+grad-h", "--dt", "0.000625"],
        regions,
    );
    assess_reproduces_run("toro-1", &["--scheme", "gspm", "--h", "0.02"], regions);
    let slab = &["metrics", "regions", "nominal_h0"];
    for h in [["--h-ratio", "6"], ["--h", "0.004"]] {
        let mut args = vec!["--scheme", "sph", "--particles", "200"];
        args.extend(h);
        assess_reproduces_run("tnt-slab", &args, slab);
    }
    assess_reproduces_run(
        "discontinuous-function",
        &["--scheme", "sph", "--h-ratio", "3"],
        &["dx", "field", "h0", "jump_region", "interior_region"],
    );
}

/// A run whose own `h` reaches into the scene's region says so (stderr and
/// `details.region_coverage`) and is scored over the whole region: at `--h-ratio 6` on
/// `N = 200` (`dx = 1 mm`, `h0 = 1.5 mm`, own `h` about 6 mm), the region behind the front
/// at 14.4 us is `|x| <= 0.0998 - 0.006` m with the scene's `h0` (188 particles at rest
/// spacing: `2 * 0.0938 / 0.001`, give or take the Taylor wave's compression) and loses four
/// own supports' worth (about `2 * 4 * (6 - 1.5) = 36` particles) with the state's own `h`.
#[test]
fn a_run_whose_own_h_reaches_into_the_region_is_reported_and_scored_over_all_of_it() {
    let s = Scratch::new("coverage");
    let args = [
        "run",
        "tnt-slab",
        "--scheme",
        "sph",
        "--particles",
        "200",
        "--h-ratio",
        "6",
        "--out",
        "run",
    ];
    let o = gspm_in(s.path(), &args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("note: errors: the state's own h"),
        "{}",
        text(&o)
    );
    let c = &json(&s.path().join("run/summary.json"))["details"]["region_coverage"]["errors"];
    assert_eq!(c["narrower"], true, "{c}");
    let (scene, own) = (
        c["scene_particles"].as_u64().unwrap(),
        c["state_h_particles"].as_u64().unwrap(),
    );
    assert!((180..=196).contains(&scene), "{c}");
    assert!(own + 30 <= scene, "{c}");
    assert_eq!(c["h0"], 0.0015);
}

fn peer_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/peers/liu-book-fortran/n400")
}

pub(crate) const BOOK_COLUMNS: &str = "index=1,x=f_xv.dat:2,v=f_xv.dat:3,m=f_state.dat:2,rho=f_state.dat:3,p=f_state.dat:4,e=f_state.dat:5,h=f_other.dat:3";

/// `gspm assess shock-tube` over the shipped book-Fortran states at `ns`, one `--input` each,
/// written to `series`.
pub(crate) fn book_series_args(ns: &[usize]) -> Vec<&'static str> {
    let peers = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/peers/liu-book-fortran");
    let mut args = vec!["assess", "shock-tube"];
    for n in ns {
        let dir = peers.join(format!("n{n}"));
        let files = ["f_xv.dat", "f_state.dat", "f_other.dat"]
            .map(|f| dir.join(f).display().to_string())
            .join(",");
        args.extend(["--input", Box::leak(files.into_boxed_str())]);
    }
    args.extend([
        "--columns",
        BOOK_COLUMNS,
        "--format",
        "whitespace",
        "--t",
        "0.2",
        "--out",
        "series",
    ]);
    args
}

#[test]
fn the_books_split_fortran_files_are_read_and_measured() {
    let s = Scratch::new("book");
    let dir = peer_dir();
    let inputs = ["f_xv.dat", "f_state.dat", "f_other.dat"]
        .map(|f| dir.join(f).display().to_string())
        .join(",");
    ok(
        s.path(),
        &[
            "assess",
            "shock-tube",
            "--input",
            &inputs,
            "--columns",
            BOOK_COLUMNS,
            "--out",
            "book",
        ],
    );
    let j = json(&s.path().join("book/summary.json"));
    assert_eq!(j["particles"], 400);
    assert_eq!(j["source"]["files"].as_array().map(Vec::len), Some(3));
    assert_eq!(
        j["source"]["columns"]["rho"],
        format!("{} column 3", dir.join("f_state.dat").display())
    );
    // the window and its particle count are the scene's, as for a run at N = 400
    let l1 = j["errors"]["rho"]["l1"].as_f64().unwrap();
    assert!(l1 > 0.0 && l1 < 0.05, "L1(rho) = {l1}");
}

/// Exit 2, every needle in stderr, no panic, and no output folder.
pub(crate) fn refused(cwd: &Path, args: &[&str], needles: &[&str]) {
    let o = gspm_in(cwd, args);
    let what = format!("gspm {}\n{}", args.join(" "), text(&o));
    assert_eq!(o.status.code(), Some(2), "{what}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{what}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}\n{what}");
    }
    assert!(!cwd.join("out").exists(), "output written\n{what}");
}

/// `final.csv` of a shock-tube run with line `line` (1-based, header = 1) edited by `edit`.
fn edited(s: &Scratch, name: &str, edit: impl Fn(usize, &str) -> Option<String>) -> String {
    let src = fs::read_to_string(s.path().join("run/final.csv")).unwrap();
    let out: Vec<String> = src
        .lines()
        .enumerate()
        .filter_map(|(k, l)| edit(k + 1, l))
        .collect();
    fs::write(s.path().join(name), out.join("\n") + "\n").unwrap();
    name.to_string()
}

fn cells(l: &str) -> Vec<String> {
    l.split(',').map(str::to_string).collect()
}

/// `final.csv` of the run with cell `column` (0-based) of line `line` set to `value`.
fn with_cell(s: &Scratch, name: &str, line: usize, column: usize, value: &str) -> String {
    edited(s, name, |k, l| {
        let mut c = cells(l);
        if k == line {
            c[column] = value.into();
        }
        Some(c.join(","))
    })
}

#[test]
fn every_bad_input_exits_2_naming_file_line_and_column_and_writes_nothing() {
    let s = Scratch::new("bad");
    ok(
        s.path(),
        &["run", "shock-tube", "--scheme", "sph", "--out", "run"],
    );
    let p = s.path();
    let assess = |input: &str, extra: &[&str], needles: &[&str]| {
        let mut args = vec!["assess", "shock-tube", "--input", input, "--out", "out"];
        args.extend(extra);
        refused(p, &args, needles);
    };
    // a missing column
    let f = edited(&s, "missing.csv", |_, l| {
        let c = cells(l);
        Some([&c[..2], &c[3..]].concat().join(","))
    });
    assess(
        &f,
        &[],
        &["missing.csv line 1 column rho", "missing column 'rho'"],
    );
    let f = edited(&s, "no-e.csv", |_, l| {
        let c = cells(l);
        Some([&c[..5], &c[6..]].concat().join(","))
    });
    assess(&f, &[], &["no-e.csv line 1 column e", "missing column 'e'"]);
    // a duplicate column mapping: one field twice, or two fields on one column
    assess(
        "run/final.csv",
        &["--columns", "rho=3,rho=4"],
        &["--columns", "duplicate column mapping"],
    );
    assess(
        "run/final.csv",
        &["--columns", "v=rho"],
        &[
            "run/final.csv line 1 column 3 (rho)",
            "duplicate column mapping: 'rho' and 'v'",
        ],
    );
    // NaN or non-numeric text
    let f = with_cell(&s, "nan.csv", 10, 4, "NaN");
    assess(
        &f,
        &[],
        &["nan.csv line 10 column 5 (p)", "'NaN' is not a number"],
    );
    let f = with_cell(&s, "text.csv", 17, 3, "fast");
    assess(
        &f,
        &[],
        &["text.csv line 17 column 4 (v)", "'fast' is not a number"],
    );
    // an empty file, and a header without rows
    fs::write(p.join("empty.csv"), "").unwrap();
    assess("empty.csv", &[], &["empty.csv line 1", "empty"]);
    let f = edited(&s, "header.csv", |k, l| (k == 1).then(|| l.to_string()));
    assess(&f, &[], &["header.csv line 2", "no particle rows"]);
    // duplicate x values (unsortable: two particles at one position)
    let line11 = fs::read_to_string(p.join("run/final.csv"))
        .unwrap()
        .lines()
        .nth(10)
        .unwrap()
        .to_string();
    let f = with_cell(&s, "dupx.csv", 30, 0, &cells(&line11)[0].clone());
    assess(
        &f,
        &[],
        &["dupx.csv line 30 column 1 (x)", "repeats line 11"],
    );
    // an infinite position cannot be sorted either
    let f = with_cell(&s, "infx.csv", 5, 0, "1e999");
    assess(
        &f,
        &[],
        &["infx.csv line 5 column 1 (x)", "not a finite number"],
    );
    // files of a split state that disagree on the particle count
    let dir = peer_dir();
    fs::copy(dir.join("f_xv.dat"), p.join("f_xv.dat")).unwrap();
    fs::copy(dir.join("f_other.dat"), p.join("f_other.dat")).unwrap();
    let state = fs::read_to_string(dir.join("f_state.dat")).unwrap();
    let short: Vec<&str> = state.lines().take(399).collect();
    fs::write(p.join("f_state.dat"), short.join("\n") + "\n").unwrap();
    refused(
        p,
        &[
            "assess",
            "shock-tube",
            "--input",
            "f_xv.dat,f_state.dat,f_other.dat",
            "--columns",
            BOOK_COLUMNS,
            "--out",
            "out",
        ],
        &[
            "f_state.dat line 399",
            "399 particle rows where f_xv.dat has 400",
        ],
    );
    // a state that does not cover the window (the particles squeezed towards the middle): it
    // spans no window of the harness's layout, and its right end falls short of the window the
    // exact waves need (issue 30's rule, src/assess/window.rs)
    let f = edited(&s, "narrow.csv", |k, l| {
        let mut c = cells(l);
        if k > 1 {
            c[0] = (0.25 * c[0].parse::<f64>().unwrap()).to_string();
        }
        Some(c.join(","))
    });
    assess(
        &f,
        &[],
        &[
            "narrow.csv line 401 column 1 (x)",
            "does not reach",
            "the window the waves need",
        ],
    );
    // a --t the exact solution cannot be evaluated at
    assess(
        "run/final.csv",
        &["--t", "0.5"],
        &["--t 0.5", "waves stay inside the window"],
    );
    assess(
        "run/final.csv",
        &["--t=-0.1"],
        &["--t -0.1", "a finite time > 0"],
    );
    assess(
        "run/final.csv",
        &["--t", "nan"],
        &["--t NaN", "a finite time > 0"],
    );
    // and a negative density, a particle count the scene does not lay out
    let f = with_cell(&s, "negrho.csv", 8, 2, "-1");
    assess(
        &f,
        &[],
        &["negrho.csv line 8 column 3 (rho)", "must be positive"],
    );
    let f = edited(&s, "count.csv", |k, l| (k <= 100).then(|| l.to_string()));
    // a count without the harness's layout is measured on its own extent (issue 30): these
    // 99 particles end at x = -0.416, short of the waves
    assess(
        &f,
        &[],
        &[
            "count.csv line 100 column 1 (x)",
            "does not reach",
            "the waves need",
        ],
    );
}

#[test]
fn the_tnt_slab_and_the_function_scene_refuse_times_they_cannot_compare_at() {
    let s = Scratch::new("times");
    ok(
        s.path(),
        &[
            "run",
            "discontinuous-function",
            "--scheme",
            "sph",
            "--out",
            "run",
        ],
    );
    refused(
        s.path(),
        &[
            "assess",
            "discontinuous-function",
            "--input",
            "run/final.csv",
            "--t",
            "0.1",
            "--out",
            "out",
        ],
        &["--t 0.1", "static"],
    );
    ok(
        s.path(),
        &[
            "run",
            "tnt-slab",
            "--scheme",
            "sph",
            "--particles",
            "100",
            "--t-end",
            "3e-6",
            "--out",
            "tnt",
        ],
    );
    refused(
        s.path(),
        &[
            "assess",
            "tnt-slab",
            "--input",
            "tnt/final.csv",
            "--t",
            "20e-6",
            "--out",
            "out",
        ],
        &["--t 0.00002", "fronts reach the ends"],
    );
    ok(
        s.path(),
        &[
            "assess",
            "tnt-slab",
            "--input",
            "tnt/final.csv",
            "--t",
            "3e-6",
            "--out",
            "tnt-assessed",
        ],
    );
}

/// Values each finite on their own that make a measure non-finite are refused, the row
/// named (issue 27): two masses of 1e308 (`sum m/rho` and `|e| m/rho` overflow: `L1` was 0 in
/// all four fields), a density of 1e-320 (`m/rho = inf`: `L1` was NaN with exit 0), a speed
/// of 1e200 (`m v^2 / 2 = inf`: the energy budget). Exit 2, nothing written.
#[test]
fn values_that_make_a_measure_non_finite_are_refused_with_their_row() {
    let s = Scratch::new("measurable");
    ok(
        s.path(),
        &["run", "shock-tube", "--scheme", "sph", "--out", "run"],
    );
    let p = s.path();
    let assess = |input: &str, needles: &[&str]| {
        refused(
            p,
            &["assess", "shock-tube", "--input", input, "--out", "out"],
            needles,
        );
    };
    let masses = edited(&s, "masses.csv", |k, l| {
        let mut c = cells(l);
        if k == 101 || k == 102 {
            c[1] = "1e308".into();
        }
        Some(c.join(","))
    });
    assess(&masses, &["masses.csv line 101", "m = 1e308", "= inf"]);
    let f = with_cell(&s, "tiny.csv", 101, 2, "1e-320");
    assess(
        &f,
        &[
            "tiny.csv line 101 column 3 (rho)",
            "rho = 1e-320",
            "m/rho = inf",
        ],
    );
    let f = with_cell(&s, "fast.csv", 50, 3, "1e200");
    assess(
        &f,
        &[
            "fast.csv line 50 column 4 (v)",
            "v = 1e200",
            "m v^2 / 2 = inf",
        ],
    );
}

/// A field `assess` cannot measure (its region holds no particle) makes it exit 1 naming the
/// field, as `run` does: at `--t 1e-7` the slab's region behind the front is
/// `|x| <= D t - 4 h0 = 0.69 mm - 6 mm < 0`, empty (by hand, `N = 200`, `h0 = 1.5 mm`).
#[test]
fn an_unmeasured_field_makes_assess_exit_1_naming_it() {
    let s = Scratch::new("unmeasured");
    ok(
        s.path(),
        &[
            "run",
            "tnt-slab",
            "--scheme",
            "sph",
            "--particles",
            "200",
            "--t-end",
            "2e-6",
            "--out",
            "run",
        ],
    );
    let o = gspm_in(
        s.path(),
        &[
            "assess",
            "tnt-slab",
            "--input",
            "run/final.csv",
            "--t",
            "1e-7",
            "--out",
            "a",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    for q in ["p", "rho", "v", "e"] {
        assert!(
            err.contains(&format!("error: the error of {q} could not be measured")),
            "{q}: {}",
            text(&o)
        );
    }
    let summary = json(&s.path().join("a/summary.json"));
    assert!(
        summary["unmeasured"]["v"]
            .as_str()
            .unwrap()
            .contains("behind the front")
    );
    assert!(summary["errors"]["v"].is_null());
}
