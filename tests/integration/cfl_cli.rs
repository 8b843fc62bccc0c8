//! `gspm run --cfl C`: the adaptive step on the command line and in scene files, its refusals
//! (exit 2, nothing written) and its accounting (steps, snapshots on the requested times).

use crate::cli::{Scratch, gspm_in};
use serde_json::Value;
use std::fs;

fn run(s: &Scratch, args: &[&str]) -> (Option<i32>, String) {
    let out = s.path().join("out");
    let out_text = out.to_string_lossy().into_owned();
    let mut full = vec!["run"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["--out", &out_text]);
    let o = gspm_in(s.path(), &full);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_courant_numbers_and_a_second_step_are_refused_with_exit_2_and_no_output() {
    for (args, needle) in [
        (vec!["shock-tube", "--cfl", "0"], "--cfl"),
        (vec!["shock-tube", "--cfl", "-0.5"], "--cfl"),
        (vec!["shock-tube", "--cfl", "1.5"], "(0, 1]"),
        (vec!["shock-tube", "--cfl", "nan"], "--cfl"),
        (vec!["shock-tube", "--cfl", "0.3", "--dt", "0.001"], "--dt"),
        (vec!["tnt-slab", "--cfl", "0.3"], "--cfl"),
        (vec!["discontinuous-function", "--cfl", "0.3"], "--cfl"),
    ] {
        let s = Scratch::new("cfl-bad");
        let (code, err) = run(&s, &args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!s.path().join("out").exists(), "{args:?} wrote output");
    }
}

#[test]
fn a_scene_file_with_both_steps_is_refused() {
    let s = Scratch::new("cfl-scene");
    let file = s.path().join("scene.toml");
    fs::write(&file, "scene = \"shock-tube\"\ndt = 0.005\ncfl = 0.3\n").unwrap();
    let (code, err) = run(&s, &["--config", &file.to_string_lossy()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--cfl") && err.contains("not both"), "{err}");
}

/// The adaptive step at C = 0.3 takes more, smaller steps than the paper's fixed one, lands a
/// snapshot on the time asked for, counts every step's pairs, and reports its rule.
#[test]
fn the_adaptive_step_lands_snapshots_and_counts_its_steps() {
    let s = Scratch::new("cfl-ok");
    let (code, err) = run(
        &s,
        &[
            "shock-tube",
            "--variant",
            "gsph-hllc",
            "--cfl",
            "0.3",
            "--snapshots",
            "0.1",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let out = s.path().join("out");
    let j: Value = serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap())
        .expect("summary.json");
    assert!(out.join("t_0.1.csv").exists());
    let steps = j["steps"].as_u64().unwrap();
    // the paper's step is 40 x 0.005; C = 0.3 of h / (c + |v|) is below 0.005 everywhere
    // (h = 0.015, c >= 1 on the left), so more steps are taken
    assert!(steps > 40, "{steps} steps");
    let details = &j["details"]["time_step"];
    assert_eq!(details["cfl"], 0.3, "{j}");
    assert_eq!(details["steps"].as_u64(), Some(steps));
    let pairs = j["pair_interactions"].as_u64().unwrap();
    // every step evaluates every pair of its band once (the summation density adds one more
    // evaluation per synchronised output): at least 400 pairs per step
    assert!(pairs >= 400 * steps, "{pairs} pairs for {steps} steps");
    let snapshot = fs::read_to_string(out.join("t_0.1.csv")).unwrap();
    assert!(snapshot.lines().count() > 400);
    assert_eq!(j["outcome"]["status"], "ok", "{j}");
    assert_eq!(j["t_end"], 0.2);
}

/// The step cap counts the Courant steps, not the fixed step's: at C = 0.01 the paper's tube
/// takes over a thousand steps (the fixed step would take 40), so a cap of 100 refuses it.
#[test]
fn the_step_cap_counts_courant_steps() {
    let s = Scratch::new("cfl-cap");
    let (code, err) = run(&s, &["shock-tube", "--cfl", "0.01", "--max-steps", "100"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("t_end / dt0"), "{err}");
    assert!(!s.path().join("out").exists(), "wrote output");
    // the same cap lets the fixed step's 40 through
    let fixed = Scratch::new("cfl-cap-fixed");
    let (code, err) = run(&fixed, &["shock-tube", "--max-steps", "100"]);
    assert_eq!(code, Some(0), "{err}");
}

/// Issue 27: every GSPH variant on `toro-1 --cfl 1` (a Courant number the CLI accepts) ended
/// "ok" with `e` 40 to 65 times the exact value near the contact. The exact solution's
/// largest `e` is the right star state's `p* / (0.4 rho*_R) = 0.30313 / (0.4 * 0.26557) =
/// 2.8536` (Toro's table 4.2), so the bound is `2 * 2.8536 = 5.707`; the run now stops with
/// the class `unphysical-internal-energy`, exit 1, `last_good.csv`, and its cause in
/// `summary.json`.
#[test]
fn gsph_at_courant_number_1_on_toro_1_stops_as_physically_impossible() {
    for variant in ["gsph", "gsph-muscl", "gsph-hllc"] {
        let s = Scratch::new("unphysical");
        let (code, err) = run(&s, &["toro-1", "--variant", variant, "--cfl", "1"]);
        assert_eq!(code, Some(1), "{variant}: {err}");
        assert!(
            err.contains("unphysical-internal-energy"),
            "{variant}: {err}"
        );
        let j: Value =
            serde_json::from_str(&fs::read_to_string(s.path().join("out/summary.json")).unwrap())
                .unwrap();
        assert_eq!(j["outcome"]["status"], "failed", "{variant}");
        assert_eq!(
            j["outcome"]["cause"], "unphysical-internal-energy",
            "{variant}"
        );
        let value = j["details"]["failure"]["value"].as_f64().unwrap();
        assert!(value > 2.0 * 2.8536, "{variant}: e = {value}");
        assert!(s.path().join("out/last_good.csv").is_file(), "{variant}");
        assert!(!s.path().join("out/final.csv").exists(), "{variant}");
    }
}
