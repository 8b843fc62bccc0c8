//! The `gspm` command line, driven as a user would: exit codes, messages, files written (or not).
//!
//! Every test runs the built binary in a fresh folder under the system temp dir, removed
//! afterwards. All runs are small (a few milliseconds each).

use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU64, Ordering};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh, existing folder under the temp dir, removed on drop.
pub(crate) struct Scratch(PathBuf);

impl Scratch {
    pub(crate) fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "gspm-cli-{}-{}-{tag}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create scratch folder");
        Scratch(dir)
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    /// A not yet existing output folder inside the scratch folder.
    fn out(&self) -> PathBuf {
        self.0.join("out")
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Run `gspm` with `args` in `cwd`.
pub(crate) fn gspm_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gspm"))
        .args(args)
        .current_dir(cwd)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("spawn gspm")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn describe(args: &[&str], o: &Output) -> String {
    format!(
        "gspm {}\n exit: {:?}\n stdout: {}\n stderr: {}",
        args.join(" "),
        o.status.code(),
        stdout(o),
        stderr(o)
    )
}

/// Sorted names of a run's outputs in a folder: every entry but the run's manifest and the
/// folder's lock (`src/run/owned_dir.rs`).
fn outputs(dir: &Path) -> Vec<String> {
    let mut v = entries(dir);
    v.retain(|n| n != ".gspm-run.manifest.json" && n != ".gspm.lock");
    v
}

/// Sorted names in a folder.
pub(crate) fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("read {}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn read_json(path: &Path) -> Value {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("parse {}: {e}\n{text}", path.display()))
}

pub(crate) fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number {key} in {v}"))
}

/// Run `args` in a fresh folder: [`assert_bad_input`], and nothing written there.
pub(crate) fn assert_refused(tag: &str, args: &[&str], needles: &[&str]) {
    let s = Scratch::new(tag);
    let o = gspm_in(s.path(), args);
    assert_bad_input(args, &o, needles);
    assert!(
        entries(s.path()).is_empty(),
        "gspm {} wrote files",
        args.join(" ")
    );
}

/// Assert exit 2, every `needles` in stderr, no panic, nothing on stdout.
pub(crate) fn assert_bad_input(args: &[&str], o: &Output, needles: &[&str]) {
    let what = describe(args, o);
    assert_eq!(o.status.code(), Some(2), "expected exit 2\n{what}");
    let err = stderr(o);
    assert!(!err.contains("panicked"), "panicked\n{what}");
    assert!(stdout(o).trim().is_empty(), "stdout not empty\n{what}");
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}\n{what}");
    }
}

// ---------------------------------------------------------------------------------------------
// 1. gspm exact riemann
// ---------------------------------------------------------------------------------------------

const TORO1: [&str; 6] = [
    "exact",
    "riemann",
    "--left",
    "1,0,1",
    "--right",
    "0.125,0,0.1",
];

fn riemann_json(extra: &[&str]) -> Value {
    let s = Scratch::new("riemann");
    let args: Vec<&str> = TORO1.iter().copied().chain(extra.iter().copied()).collect();
    let o = gspm_in(s.path(), &args);
    let what = describe(&args, &o);
    assert_eq!(o.status.code(), Some(0), "{what}");
    assert!(!stderr(&o).contains("panicked"), "{what}");
    serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("stdout is not JSON: {e}\n{what}"))
}

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} ± {tol}"
    );
}

#[test]
fn exact_riemann_toro_test_1_star_state() {
    let v = riemann_json(&[]);
    assert_close(num(&v, "p_star"), 0.30313, 5e-6, "p_star");
    assert_close(num(&v, "u_star"), 0.92745, 5e-6, "u_star");
    assert_close(num(&v, "rho_star_left"), 0.42632, 5e-6, "rho_star_left");
    assert_close(num(&v, "rho_star_right"), 0.26557, 5e-6, "rho_star_right");
    assert!(v.get("samples").is_none(), "no samples without --t: {v}");
}

#[test]
fn exact_riemann_toro_test_1_samples() {
    let v = riemann_json(&["--t", "0.25", "--x0", "0.5", "--x", "0.1,0.5,0.9"]);
    assert_close(num(&v, "p_star"), 0.30313, 5e-6, "p_star");
    let samples = v["samples"].as_array().expect("samples array");
    assert_eq!(samples.len(), 3, "{v}");
    for (s, x) in samples.iter().zip([0.1, 0.5, 0.9]) {
        for key in ["x", "rho", "u", "p"] {
            assert!(s.get(key).and_then(Value::as_f64).is_some(), "{key} in {s}");
        }
        assert_close(num(s, "x"), x, 1e-15, "sample x");
    }
    // x = 0.1 at t = 0.25 lies left of the rarefaction head (0.5 - 0.25 * 1.183 = 0.204).
    assert_close(num(&samples[0], "rho"), 1.0, 1e-12, "left rho");
    assert_close(num(&samples[0], "u"), 0.0, 1e-12, "left u");
    assert_close(num(&samples[0], "p"), 1.0, 1e-12, "left p");
    // x = 0.5 and 0.9 lie in the star region, left and right of the contact.
    assert_close(num(&samples[1], "p"), 0.30313, 5e-6, "star p at 0.5");
    assert_close(
        num(&samples[1], "rho"),
        0.42632,
        5e-6,
        "star rho left at 0.5",
    );
    assert_close(
        num(&samples[2], "rho"),
        0.26557,
        5e-6,
        "star rho right at 0.9",
    );
}

/// Bad input to `gspm exact riemann`: exit 2, a message naming the value, nothing on stdout.
macro_rules! bad_riemann {
    ($name:ident, [$($arg:expr),* $(,)?], [$($needle:expr),* $(,)?]) => {
        #[test]
        fn $name() {
            assert_refused(stringify!($name), &["exact", "riemann", $($arg),*], &[$($needle),*]);
        }
    };
}

bad_riemann!(
    exact_riemann_negative_density,
    ["--left", "-1,0,1", "--right", "0.125,0,0.1"],
    ["--left", "RHO", "-1"]
);
bad_riemann!(
    exact_riemann_negative_density_right,
    ["--left", "1,0,1", "--right", "-0.125,0,0.1"],
    ["--right", "RHO", "-0.125"]
);
bad_riemann!(
    exact_riemann_zero_pressure,
    ["--left", "1,0,0", "--right", "0.125,0,0.1"],
    ["--left", "P = 0"]
);
bad_riemann!(
    exact_riemann_gamma_one,
    [
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--gamma",
        "1.0"
    ],
    ["--gamma", "= 1"]
);
bad_riemann!(
    exact_riemann_gamma_half,
    [
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--gamma",
        "0.5"
    ],
    ["--gamma", "0.5"]
);
bad_riemann!(
    exact_riemann_malformed_number,
    ["--left", "abc,0,1", "--right", "0.125,0,0.1"],
    ["--left", "'abc'"]
);
bad_riemann!(
    exact_riemann_two_values,
    ["--left", "1,0", "--right", "0.125,0,0.1"],
    ["--left", "2 value", "'1,0'"]
);
bad_riemann!(
    exact_riemann_four_values,
    ["--left", "1,0,1", "--right", "0.125,0,0.1,7"],
    ["--right", "4 value", "'0.125,0,0.1,7'"]
);
bad_riemann!(
    exact_riemann_nan,
    ["--left", "nan,0,1", "--right", "0.125,0,0.1"],
    ["--left", "'nan'"]
);
bad_riemann!(
    exact_riemann_inf,
    ["--left", "1,inf,1", "--right", "0.125,0,0.1"],
    ["--left", "'inf'"]
);
bad_riemann!(
    exact_riemann_nan_pressure_right,
    ["--left", "1,0,1", "--right", "0.125,0,NaN"],
    ["--right", "'NaN'"]
);
bad_riemann!(
    exact_riemann_x_without_t,
    ["--left", "1,0,1", "--right", "0.125,0,0.1", "--x", "0.1"],
    ["--x", "--t"]
);
bad_riemann!(
    exact_riemann_t_zero,
    [
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--t",
        "0",
        "--x",
        "0.1"
    ],
    ["--t = 0"]
);
bad_riemann!(
    exact_riemann_t_negative,
    [
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--t",
        "-0.5",
        "--x",
        "0.1"
    ],
    ["--t = -0.5"]
);
bad_riemann!(
    exact_riemann_t_nan,
    ["--left", "1,0,1", "--right", "0.125,0,0.1", "--t", "nan"],
    ["--t", "'nan'"]
);
bad_riemann!(
    exact_riemann_x_inf,
    [
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--t",
        "0.1",
        "--x",
        "0.1,inf"
    ],
    ["--x", "'inf'"]
);

/// Negative sample positions are valid input; `--x -0.5,0.5` is how a user writes them.
#[test]
fn exact_riemann_negative_sample_positions() {
    let v = riemann_json(&["--t", "0.1", "--x", "-0.5,0.5"]);
    let samples = v["samples"].as_array().expect("samples array");
    assert_eq!(samples.len(), 2, "{v}");
    assert_close(num(&samples[0], "x"), -0.5, 1e-15, "x");
    assert_close(num(&samples[0], "rho"), 1.0, 1e-12, "left rho");
}

/// `gspm exact riemann ARGS`: exit 0 and its JSON, in which no value is null (a NaN or an
/// infinity would print as null).
fn riemann_of(args: &[&str]) -> Value {
    let s = Scratch::new("riemann-extreme");
    let full: Vec<&str> = ["exact", "riemann"]
        .into_iter()
        .chain(args.iter().copied())
        .collect();
    let o = gspm_in(s.path(), &full);
    let what = describe(&full, &o);
    assert_eq!(o.status.code(), Some(0), "{what}");
    let text = stdout(&o);
    assert!(!text.contains("null"), "a null in the answer\n{what}");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("stdout is not JSON: {e}\n{what}"))
}

fn assert_relative(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol * want.abs(),
        "{what}: got {got:e}, want {want:e} (relative {tol:e})"
    );
}

/// Issue 12 item 4: this gave u* = 2.958 and rho*L = 0. The left fan runs almost to vacuum, so
/// u* = 2 c_L / (gamma - 1) = 2 sqrt(1.4) / 0.4; the right shock at that speed into (r, 0, r)
/// has p* / r = 22 + sqrt(490) (from u*^2 = 35 = (pi - 1)^2 / (1.2 (pi + 1/6)), Toro eq. 4.6),
/// and rho*L = 1e300 (p* / 1e300)^(1 / 1.4) (eq. 4.53).
#[test]
fn exact_riemann_dense_gas_into_near_vacuum() {
    let v = riemann_of(&["--left", "1e300,0,1e300", "--right", "1e-300,0,1e-300"]);
    let pi = 22.0 + 490f64.sqrt();
    assert_relative(
        num(&v, "u_star"),
        2.0 * 1.4f64.sqrt() / 0.4,
        1e-15,
        "u_star",
    );
    assert_relative(num(&v, "p_star"), pi * 1e-300, 1e-14, "p_star");
    let ln_rho = 300.0 * 10f64.ln() + ((pi * 1e-300).ln() - 300.0 * 10f64.ln()) / 1.4;
    assert_relative(
        num(&v, "rho_star_left").ln(),
        ln_rho,
        1e-14,
        "ln rho_star_left",
    );
}

/// Issue 12 item 4: this gave rho_star_right: null, and rho = 0, u = 1e200 ahead of the shock.
/// With p_R / p* near 1e-600 the shock is strong: rho*R = rho_R (gamma + 1) / (gamma - 1) = 6.
#[test]
fn exact_riemann_strong_shock_into_cold_gas() {
    let v = riemann_of(&[
        "--left",
        "1,0,1e300",
        "--right",
        "1,0,1e-300",
        "--t",
        "1",
        "--x",
        "1e151,1e200",
    ]);
    assert_relative(num(&v, "rho_star_right"), 6.0, 1e-15, "rho_star_right");
    for sample in v["samples"].as_array().expect("samples") {
        let state = [num(sample, "rho"), num(sample, "u"), num(sample, "p")];
        assert_eq!(state, [1.0, 0.0, 1e-300], "ahead of the shock: {sample}");
    }
}

/// Issue 12 item 4: gamma = 1e308 gave p* = 0.1007. In the limit gamma -> infinity,
/// sqrt(gamma) f is 2 (sqrt(p) - 1) on the left fan and (p - 0.1) sqrt(2 / (0.125 (p + 0.1)))
/// across the right shock (eqs. 4.6-4.7 with z = 1/2, beta = 1): its root, by bisection here,
/// is p*, and u* = 2 (1 - sqrt(p*)) / sqrt(gamma).
#[test]
fn exact_riemann_gamma_near_the_largest_f64() {
    let v = riemann_of(&[
        "--left",
        "1,0,1",
        "--right",
        "0.125,0,0.1",
        "--gamma",
        "1e308",
    ]);
    let f = |p: f64| 2.0 * (p.sqrt() - 1.0) + (p - 0.1) * (2.0 / (0.125 * (p + 0.1))).sqrt();
    let (mut lo, mut hi) = (0.1_f64, 1.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        *(if f(mid) > 0.0 { &mut hi } else { &mut lo }) = mid;
    }
    assert_relative(num(&v, "p_star"), lo, 1e-14, "p_star");
    assert_relative(
        num(&v, "u_star"),
        2.0 * (1.0 - lo.sqrt()) / 1e154,
        1e-14,
        "u_star",
    );
}

/// Issue 12 item 4: the first was refused ("did not converge", exit 2) while its scaled twin
/// solved. Densities and pressures times 1e200 must give p* times 1e200, the same u*.
#[test]
fn exact_riemann_scaled_twins_both_solve() {
    let small = riemann_of(&["--left", "1,0,1", "--right", "1e-200,0,1e-200"]);
    let large = riemann_of(&["--left", "1e200,0,1e200", "--right", "1,0,1"]);
    assert_relative(
        num(&small, "p_star") * 1e200,
        num(&large, "p_star"),
        1e-15,
        "p_star",
    );
    assert_relative(
        num(&small, "u_star"),
        num(&large, "u_star"),
        1e-15,
        "u_star",
    );
    assert_relative(num(&large, "p_star"), 22.0 + 490f64.sqrt(), 1e-15, "p_star");
}

/// Two fans that leave p* = 1e-300 (0.04)^7 = 1.6e-310 (the two-rarefaction formula, Toro
/// eq. 4.46, exact here): below the normal range of f64, so refused, not answered.
#[test]
fn exact_riemann_unrepresentable_star_pressure_is_refused() {
    let s = Scratch::new("riemann-unrepresentable");
    let u = 0.96 * 2.0 * (1.4e-300f64).sqrt() / 0.4;
    let (left, right) = (format!("1,{},1e-300", -u), format!("1,{u},1e-300"));
    let args = ["exact", "riemann", "--left", &left, "--right", &right];
    let o = gspm_in(s.path(), &args);
    assert_bad_input(
        &args,
        &o,
        &["star pressure p*", "outside the normal range of f64"],
    );
}

// ---------------------------------------------------------------------------------------------
// 2. gspm run: bad input
// ---------------------------------------------------------------------------------------------

/// Run `gspm run ARGS --out <scratch>/out`; assert exit 2, the message, and that nothing was
/// written: the out folder does not exist and the scratch folder is still empty.
fn check_bad_run(tag: &str, args: &[&str], needles: &[&str]) {
    let s = Scratch::new(tag);
    let out = s.out();
    let out_text = out.to_string_lossy().into_owned();
    let mut full = vec!["run"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["--out", &out_text]);
    let o = gspm_in(s.path(), &full);
    assert_bad_input(&full, &o, needles);
    assert!(
        !out.exists(),
        "out folder left behind\n{}",
        describe(&full, &o)
    );
    assert!(
        entries(s.path()).is_empty(),
        "files left behind: {:?}",
        entries(s.path())
    );
}

macro_rules! bad_run {
    ($name:ident, [$($arg:expr),* $(,)?], [$($needle:expr),* $(,)?]) => {
        #[test]
        fn $name() {
            check_bad_run(stringify!($name), &[$($arg),*], &[$($needle),*]);
        }
    };
}

bad_run!(
    run_unknown_scene,
    ["bogus"],
    ["'bogus'", "discontinuous-function", "shock-tube"]
);
bad_run!(
    run_unknown_scheme,
    ["shock-tube", "--scheme", "foo"],
    ["'foo'", "sph", "cspm", "gspm"]
);
bad_run!(
    run_unknown_neighbors,
    ["shock-tube", "--neighbors", "foo"],
    ["'foo'", "sorted", "all-pairs"]
);
bad_run!(
    run_shock_tube_particles_401,
    ["shock-tube", "--particles", "401"],
    ["--particles = 401", "multiple of 400"]
);
bad_run!(
    run_shock_tube_particles_0,
    ["shock-tube", "--particles", "0"],
    ["--particles = 0"]
);
bad_run!(
    run_shock_tube_particles_negative,
    ["shock-tube", "--particles", "-400"],
    ["--particles = -400"]
);
bad_run!(
    run_particles_not_integer,
    ["shock-tube", "--particles", "abc"],
    ["'abc'", "--particles"]
);
bad_run!(
    run_t_end_zero,
    ["shock-tube", "--t-end", "0"],
    ["--t-end = 0"]
);
bad_run!(
    run_t_end_negative,
    ["shock-tube", "--t-end", "-1"],
    ["--t-end = -1"]
);
bad_run!(
    run_t_end_nan,
    ["shock-tube", "--t-end", "nan"],
    ["--t-end", "'nan'"]
);
bad_run!(
    run_t_end_inf,
    ["shock-tube", "--t-end", "inf"],
    ["--t-end", "'inf'"]
);
bad_run!(
    run_snapshot_after_t_end,
    ["shock-tube", "--snapshots", "0.3"],
    ["--snapshots = 0.3", "t_end = 0.2"]
);
bad_run!(
    run_snapshot_after_t_end_in_list,
    ["shock-tube", "--snapshots", "0.1,0.3"],
    ["--snapshots = 0.3"]
);
bad_run!(
    run_snapshot_negative,
    ["shock-tube", "--snapshots", "-0.1"],
    ["--snapshots = -0.1"]
);
bad_run!(
    run_snapshot_malformed,
    ["shock-tube", "--snapshots", "abc"],
    ["--snapshots", "'abc'"]
);
bad_run!(
    run_snapshot_malformed_in_list,
    ["shock-tube", "--snapshots", "0.1,abc"],
    ["--snapshots", "'abc'"]
);
bad_run!(
    run_snapshot_nan,
    ["shock-tube", "--snapshots", "nan"],
    ["--snapshots", "'nan'"]
);
bad_run!(run_dt_zero, ["shock-tube", "--dt", "0"], ["--dt = 0"]);
bad_run!(
    run_dt_beyond_t_end,
    ["shock-tube", "--dt", "1"],
    ["--dt = 1", "t_end"]
);
bad_run!(run_h_negative, ["shock-tube", "--h", "-1"], ["--h = -1"]);
bad_run!(
    run_h_ratio_on_shock_tube,
    ["shock-tube", "--h-ratio", "1"],
    ["--h-ratio", "does not apply", "shock-tube"]
);
bad_run!(
    run_function_particles_0,
    ["discontinuous-function", "--particles", "0"],
    ["--particles = 0"]
);
bad_run!(
    run_function_particles_2,
    ["discontinuous-function", "--particles", "2"],
    ["--particles = 2"]
);
bad_run!(
    run_function_t_end_not_applicable,
    ["discontinuous-function", "--t-end", "1"],
    ["--t-end", "does not apply", "discontinuous-function"]
);
bad_run!(
    run_function_snapshots_not_applicable,
    ["discontinuous-function", "--snapshots", "0.1"],
    ["--snapshots", "does not apply"]
);
bad_run!(
    run_function_h_ratio_zero,
    ["discontinuous-function", "--h-ratio", "0"],
    ["--h-ratio = 0"]
);
bad_run!(
    run_config_missing_file,
    ["shock-tube", "--config", "no-such-scene.toml"],
    ["scene file", "no-such-scene.toml"]
);

/// A list whose first snapshot is negative must be reported like a single negative one.
#[test]
fn run_snapshot_negative_in_list() {
    check_bad_run(
        "snapneglist",
        &["shock-tube", "--snapshots", "-0.1,0.1"],
        &["--snapshots", "-0.1"],
    );
}

/// Absurd particle counts are bad input, not a crash.
#[test]
fn run_function_particles_huge() {
    check_bad_run(
        "fnhuge",
        &[
            "discontinuous-function",
            "--particles",
            "9223372036854775807",
        ],
        &["--particles"],
    );
}

#[test]
fn run_shock_tube_particles_huge() {
    check_bad_run(
        "sthuge",
        &["shock-tube", "--particles", "9223372036854775600"],
        &["--particles"],
    );
}

#[test]
fn run_out_under_regular_file() {
    let s = Scratch::new("underfile");
    let file = s.path().join("plain");
    fs::write(&file, b"not a folder").unwrap();
    for out in [
        file.join("sub"),
        file.join("sub").join("deeper"),
        file.clone(),
    ] {
        let out_text = out.to_string_lossy().into_owned();
        let args = [
            "run",
            "discontinuous-function",
            "--scheme",
            "sph",
            "--out",
            &out_text,
        ];
        let o = gspm_in(s.path(), &args);
        assert_bad_input(&args, &o, &["cannot be written", &out_text]);
        assert_eq!(
            entries(s.path()),
            vec!["plain".to_string()],
            "{}",
            describe(&args, &o)
        );
        assert_eq!(fs::read(&file).unwrap(), b"not a folder");
    }
}

/// Bad input leaves an existing output folder exactly as it was.
#[test]
fn run_bad_input_leaves_existing_out_untouched() {
    let s = Scratch::new("existing");
    let out = s.out();
    fs::create_dir(&out).unwrap();
    fs::write(out.join("final.csv"), b"old").unwrap();
    let out_text = out.to_string_lossy().into_owned();
    let args = [
        "run",
        "shock-tube",
        "--particles",
        "401",
        "--out",
        &out_text,
    ];
    let o = gspm_in(s.path(), &args);
    assert_bad_input(&args, &o, &["--particles = 401"]);
    assert_eq!(entries(&out), vec!["final.csv".to_string()]);
    assert_eq!(fs::read(out.join("final.csv")).unwrap(), b"old");
}

// ---------------------------------------------------------------------------------------------
// 3. gspm run: success
// ---------------------------------------------------------------------------------------------

/// Run `gspm run ARGS --out <scratch>/out`, expecting `code`; the output folder.
fn run_ok(s: &Scratch, args: &[&str], code: i32) -> PathBuf {
    let out = s.out();
    let out_text = out.to_string_lossy().into_owned();
    let mut full = vec!["run"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["--out", &out_text]);
    let o = gspm_in(s.path(), &full);
    let what = describe(&full, &o);
    assert_eq!(o.status.code(), Some(code), "{what}");
    assert!(!stderr(&o).contains("panicked"), "{what}");
    assert!(out.is_dir(), "no out folder\n{what}");
    for name in outputs(&out) {
        assert!(
            !name.starts_with('.'),
            "leftover temporary file {name}\n{what}"
        );
    }
    out
}

fn assert_norms(errors: &Value, quantities: &[&str]) {
    for q in quantities {
        let n = errors
            .get(q)
            .unwrap_or_else(|| panic!("no errors.{q} in {errors}"));
        for k in ["l1", "linf"] {
            let v = num(n, k);
            assert!(v.is_finite() && v >= 0.0, "errors.{q}.{k} = {v}");
        }
    }
}

fn data_rows(csv: &str) -> Vec<&str> {
    csv.lines().skip(1).filter(|l| !l.is_empty()).collect()
}

#[test]
fn run_discontinuous_function_sph() {
    let s = Scratch::new("fn");
    let out = run_ok(&s, &["discontinuous-function", "--scheme", "sph"], 0);
    assert_eq!(outputs(&out), vec!["final.csv", "summary.json"]);
    let csv = fs::read_to_string(out.join("final.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("x,f,fx,f_exact,fx_exact"));
    let rows = data_rows(&csv);
    assert_eq!(rows.len(), 40);
    for r in &rows {
        let cells: Vec<f64> = r.split(',').map(|c| c.parse().expect("number")).collect();
        assert_eq!(cells.len(), 5, "{r}");
        assert!(cells.iter().all(|c| c.is_finite()), "{r}");
    }
    let j = read_json(&out.join("summary.json"));
    for key in [
        "scene",
        "scheme",
        "particles",
        "steps",
        "t_end",
        "wall_seconds",
        "pair_interactions",
        "errors",
        "outcome",
    ] {
        assert!(j.get(key).is_some(), "no {key} in summary: {j}");
    }
    assert_eq!(j["scene"], "discontinuous-function");
    assert_eq!(j["scheme"], "sph");
    assert_eq!(j["particles"], 40);
    assert_norms(&j["errors"], &["f", "fx"]);
    assert_eq!(j["outcome"]["status"], "ok", "{j}");
}

#[test]
fn run_shock_tube_sph_with_snapshot() {
    let s = Scratch::new("st");
    let out = run_ok(
        &s,
        &["shock-tube", "--scheme", "sph", "--snapshots", "0.1"],
        0,
    );
    assert_eq!(
        outputs(&out),
        vec!["final.csv", "summary.json", "t_0.1.csv"]
    );
    for name in ["final.csv", "t_0.1.csv"] {
        let csv = fs::read_to_string(out.join(name)).unwrap();
        assert_eq!(csv.lines().next(), Some("x,m,rho,v,p,e,h"), "{name}");
        let rows = data_rows(&csv);
        assert_eq!(rows.len(), 400, "{name}");
        for r in &rows {
            let cells: Vec<f64> = r.split(',').map(|c| c.parse().expect("number")).collect();
            assert_eq!(cells.len(), 7, "{name}: {r}");
            assert!(cells.iter().all(|c| c.is_finite()), "{name}: {r}");
        }
    }
    assert_ne!(
        fs::read(out.join("final.csv")).unwrap(),
        fs::read(out.join("t_0.1.csv")).unwrap(),
        "the snapshot must differ from the final state"
    );
    let j = read_json(&out.join("summary.json"));
    assert_eq!(j["scene"], "shock-tube");
    assert_eq!(j["scheme"], "sph");
    assert_eq!(j["particles"], 400);
    assert_eq!(j["steps"], 40);
    assert_close(num(&j, "t_end"), 0.2, 1e-12, "t_end");
    assert!(num(&j, "wall_seconds") >= 0.0);
    assert!(num(&j, "pair_interactions") > 0.0);
    assert_norms(&j["errors"], &["rho", "v", "p", "e"]);
    let energy = &j["energy"];
    for k in ["initial", "final", "max_relative_drift"] {
        assert!(num(energy, k).is_finite(), "energy.{k} in {energy}");
    }
    assert!(num(energy, "initial") > 0.0);
    assert_eq!(j["outcome"]["status"], "ok", "{j}");
}

#[test]
fn run_shock_tube_all_pairs_matches_sorted() {
    let a = Scratch::new("allpairs");
    let b = Scratch::new("sorted");
    let out_a = run_ok(
        &a,
        &["shock-tube", "--scheme", "sph", "--neighbors", "all-pairs"],
        0,
    );
    let out_b = run_ok(
        &b,
        &["shock-tube", "--scheme", "sph", "--neighbors", "sorted"],
        0,
    );
    let fa = fs::read(out_a.join("final.csv")).unwrap();
    let fb = fs::read(out_b.join("final.csv")).unwrap();
    assert!(fa == fb, "all-pairs and sorted final.csv differ");
}

// ---------------------------------------------------------------------------------------------
// 4. A run that breaks down
// ---------------------------------------------------------------------------------------------

#[test]
fn run_shock_tube_cspm_breaks_down() {
    let s = Scratch::new("cspm");
    let out = run_ok(&s, &["shock-tube", "--scheme", "cspm"], 1);
    assert!(
        !out.join("final.csv").exists(),
        "a failed run must not write final.csv"
    );
    // the last healthy state is kept for diagnosis
    assert_eq!(outputs(&out), vec!["last_good.csv", "summary.json"]);
    let last = fs::read_to_string(out.join("last_good.csv")).unwrap();
    assert!(last.starts_with("x,m,rho,v,p,e,h\n") && last.lines().count() == 401);
    let j = read_json(&out.join("summary.json"));
    assert!(
        j["details"]["last_good_time"].as_f64().unwrap() < j["outcome"]["time"].as_f64().unwrap()
    );
    let outcome = &j["outcome"];
    assert_eq!(outcome["status"], "failed", "{j}");
    let cause = outcome["cause"].as_str().expect("cause string");
    assert!(!cause.is_empty());
    let t = num(outcome, "time");
    assert!(t > 0.0 && t < 0.2, "failure time {t}");
}

// ---------------------------------------------------------------------------------------------
// 5. Help
// ---------------------------------------------------------------------------------------------

#[test]
fn help_texts_have_examples() {
    let s = Scratch::new("help");
    for args in [
        &["--help"][..],
        &["run", "--help"][..],
        &["exact", "riemann", "--help"][..],
    ] {
        let o = gspm_in(s.path(), args);
        let what = describe(args, &o);
        assert_eq!(o.status.code(), Some(0), "{what}");
        assert!(stdout(&o).contains("Example"), "{what}");
    }
}

// ---------------------------------------------------------------------------------------------
// 6. Determinism
// ---------------------------------------------------------------------------------------------

#[test]
fn run_shock_tube_gspm_is_deterministic() {
    let a = Scratch::new("det-a");
    let b = Scratch::new("det-b");
    let out_a = run_ok(&a, &["shock-tube", "--scheme", "gspm"], 0);
    let out_b = run_ok(&b, &["shock-tube", "--scheme", "gspm"], 0);
    let fa = fs::read(out_a.join("final.csv")).unwrap();
    let fb = fs::read(out_b.join("final.csv")).unwrap();
    assert!(fa == fb, "two identical gspm runs gave different final.csv");
}

// ---------------------------------------------------------------------------------------------
// Documented usage
// ---------------------------------------------------------------------------------------------

/// The README runs `gspm run toro-3 ...`, and summary.json calls the scene `toro-1`.
#[test]
fn run_toro_scene_by_documented_name() {
    let s = Scratch::new("toro");
    let out = run_ok(&s, &["toro-1", "--scheme", "sph"], 0);
    let j = read_json(&out.join("summary.json"));
    assert_eq!(j["scene"], "toro-1");
    assert_eq!(j["outcome"]["status"], "ok");
}

/// A reader that closes stdout early (`gspm exact riemann ... | head`) ends the command
/// quietly with 0: no panic of a failed print.
#[test]
fn a_closed_stdout_is_not_a_panic() {
    use std::io::Read as _;
    use std::process::Stdio;
    // about 0.5 MB of JSON, far beyond a pipe's buffer
    let xs: Vec<String> = (0..5000)
        .map(|i| format!("{}", i as f64 / 5000.0))
        .collect();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .args([
            "exact",
            "riemann",
            "--left",
            "1,0,1",
            "--right",
            "0.125,0,0.1",
        ])
        .args(["--x0", "0.5", "--t", "0.25", "--x", &xs.join(",")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // the read end is dropped here: the rest of the writes meet a closed pipe
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}
