//! `gspm run tnt-slab` refuses a burn model it does not know, beta-burn volumes that are not
//! positive or do not compress (`V_cj >= V0`) and a front slower than the JWL set's `D_cj`:
//! exit 2, a message naming the value, and nothing written (issue 14, bad input).

use crate::cli::gspm_in;
use std::path::Path;

/// Run `gspm run tnt-slab` with `extra` in a fresh folder; the exit code, stderr, and whether
/// the output folder exists afterwards.
fn run(extra: &[&str]) -> (i32, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["run", "tnt-slab", "--particles", "100", "--quiet"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", "o"]);
    let o = gspm_in(dir.path(), &args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{extra:?}: {err}");
    (
        o.status.code().unwrap_or(-1),
        err,
        Path::exists(&dir.path().join("o")),
    )
}

fn refused(extra: &[&str], names: &[&str]) {
    let (code, err, written) = run(extra);
    assert_eq!(code, 2, "{extra:?}: {err}");
    assert!(!written, "{extra:?} wrote its folder");
    for n in names {
        assert!(err.contains(n), "{extra:?}: '{n}' not in {err}");
    }
}

#[test]
fn an_unknown_burn_model_is_refused() {
    refused(
        &["--burn-model", "gamma"],
        &["gamma", "--burn-model", "beta"],
    );
}

#[test]
fn an_unknown_burn_model_in_a_scene_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "scene = \"tnt-slab\"\nparticles = 100\n[detonation]\nburn_model = \"arrhenius\"\n",
    )
    .unwrap();
    let o = gspm_in(dir.path(), &["run", "--config", "s.toml", "--out", "o"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("arrhenius"), "{err}");
    assert!(!dir.path().join("o").exists());
}

#[test]
fn beta_volumes_that_are_not_positive_or_do_not_compress_are_refused() {
    for (flag, value) in [
        ("--beta-v0", "0"),
        ("--beta-v0", "-0.0006"),
        ("--beta-v-cj", "0"),
        ("--beta-v-cj", "-0.0001"),
    ] {
        let arg = format!("{flag}={value}");
        refused(&["--burn-model", "beta", &arg], &[flag, value]);
    }
    // V_cj >= V0 = 1/1630 m^3/kg: no compression completes the burn
    refused(
        &["--burn-model", "beta", "--beta-v-cj", "0.0007"],
        &["--beta-v-cj", "0.0007", "V0"],
    );
    refused(
        &["--burn-model", "beta", "--beta-v0", "0.0004"],
        &["--beta-v-cj", "V0 = 0.0004"],
    );
    // volumes without the beta burn
    refused(
        &["--beta-v-cj", "4.5e-4"],
        &["--beta-v-cj", "--burn-model beta"],
    );
}

#[test]
fn a_front_slower_than_d_cj_is_refused() {
    // D_cj of the LLNL set is 6928.8 m/s
    for d in ["6928", "6000", "3000"] {
        refused(
            &["--detonation-speed", d],
            &["--detonation-speed", d, "D_cj"],
        );
    }
}

#[test]
fn the_beta_burn_runs_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm_in(
        dir.path(),
        &[
            "run",
            "tnt-slab",
            "--particles",
            "100",
            "--t-end",
            "4e-6",
            "--burn-model",
            "beta",
            "--quiet",
            "--out",
            "o",
        ],
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("o/summary.json")).unwrap())
            .unwrap();
    let model = &s["details"]["burn"]["model"];
    assert_eq!(model["model"], "beta", "{model}");
    let v_cj = model["v_cj"].as_f64().unwrap();
    assert!((1.0 / v_cj - 2227.7).abs() < 0.1, "rho_cj = {}", 1.0 / v_cj);
}

/// The harness has one kernel, the cubic spline of eq. (4) (`src/kernel.rs`): a kernel asked
/// for by flag or in a scene file is not one the scene knows, and is refused like any other
/// unknown input, naming it.
#[test]
fn a_kernel_the_scene_does_not_know_is_refused() {
    refused(&["--kernel", "wendland-c2"], &["--kernel"]);
    let dir = tempfile::tempdir().unwrap();
    for (table, line) in [("", 3), ("[detonation]\n", 4)] {
        std::fs::write(
            dir.path().join("s.toml"),
            format!("scene = \"tnt-slab\"\nparticles = 100\n{table}kernel = \"quintic\"\n"),
        )
        .unwrap();
        let o = gspm_in(dir.path(), &["run", "--config", "s.toml", "--out", "o"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("kernel"), "{err}");
        assert!(
            err.contains(&format!("line {line}")),
            "line {line} not named: {err}"
        );
        assert!(!dir.path().join("o").exists());
    }
}
