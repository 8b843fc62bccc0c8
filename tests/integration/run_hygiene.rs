//! `gspm run` against the defects of issue 12: measurements over nothing, scene files that do
//! not mean what the flags mean, outputs that are not the run's own, unbounded requests and
//! unclear messages. Each test drives the built binary in a fresh temporary folder.

use crate::cli::gspm_in;
use serde_json::Value;
use std::fs;
use std::path::Path;
use std::process::Output;

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn gspm(cwd: &Path, args: &[&str]) -> Output {
    let o = gspm_in(cwd, args);
    assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    o
}

/// Issue 12, item 3: a detonation at the slab's end leaves no particle behind the front clear
/// of the ends; that is an unmeasured error (exit 1), never L1 = 0.
#[test]
fn a_norm_over_no_particle_is_unmeasured_not_zero() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &[
            "run",
            "tnt-slab",
            "--particles",
            "100",
            "--detonation-point",
            "0.1",
            "--quiet",
            "--out",
            "o",
        ],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("could not be measured"),
        "{}",
        stderr(&o)
    );
    let s = summary(&dir.path().join("o"));
    for q in ["p", "rho", "v", "e"] {
        assert!(
            s["errors"].get(q).is_none(),
            "{q} has a norm: {}",
            s["errors"]
        );
        let why = s["unmeasured"][q].as_str().unwrap();
        assert!(why.contains("no particle lies behind the front"), "{why}");
    }
}

/// The function scene's jump region is the scene's (`2 h0` with `h0 = 1.5 dx`), so a run's own
/// small `h` cannot empty it (issue 27): at `--h-ratio 0.2` (`2h = 0.4 dx`, below half the
/// spacing, which once left the region empty and unmeasured) the particles within
/// `2 h0 = 3 dx = 0.15` of `x = 0.5` are measured. By hand, `dx = 0.05`: the cell centres at
/// 0.375, 0.425, 0.475, 0.525, 0.575, 0.625 lie within 0.15, so `f.jump` has six particles.
#[test]
fn a_small_h_cannot_empty_the_scenes_jump_region() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &[
            "run",
            "discontinuous-function",
            "--scheme",
            "sph",
            "--h-ratio",
            "0.2",
            "--out",
            "o",
        ],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let s = summary(&dir.path().join("o"));
    assert!(s["unmeasured"].is_null(), "{s}");
    assert!(s["errors"]["f.jump"]["l1"].as_f64().unwrap().is_finite());
    assert!(
        s["details"]["jump_region"]
            .as_str()
            .unwrap()
            .contains("within 2 h0 of the jump")
    );
}

/// Issue 12, item 10: a failed evaluation names its cause.
#[test]
fn a_failure_message_is_never_empty() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &[
            "run",
            "discontinuous-function",
            "--scheme",
            "cspm",
            "--h-ratio",
            "0.1",
            "--out",
            "o",
        ],
    );
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("simulation failed:"))
        .unwrap();
    assert!(line.contains("vanishing CSPM denominator"), "{err}");
}

/// Issue 12, item 7: a state is three numbers, never a longer list cut to three.
#[test]
fn a_gas_state_with_four_values_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (side, list) in [("left", "[1.0, 0.0, 1.0, 5.0]"), ("right", "[0.25, 0.0]")] {
        let file = dir.path().join(format!("{side}.toml"));
        fs::write(
            &file,
            format!("scene = \"shock-tube\"\n[gas]\n{side} = {list}\n"),
        )
        .unwrap();
        let o = gspm(
            dir.path(),
            &["run", "--config", file.to_str().unwrap(), "--out", "o"],
        );
        assert_eq!(code(&o), 2, "{side}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("three numbers [rho, v, p]"),
            "{}",
            stderr(&o)
        );
        assert!(!dir.path().join("o").exists());
    }
}

fn l1_rho(dir: &Path, args: &[&str]) -> Value {
    let mut full = vec!["run"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["--quiet", "--out", "o"]);
    let _ = fs::remove_dir_all(dir.join("o"));
    let o = gspm(dir, &full);
    assert_eq!(code(&o), 0, "{full:?}: {}", stderr(&o));
    summary(&dir.join("o"))
}

/// Issue 12, item 7: `--particles` beside the shipped scene file refines exactly as the flags
/// do; a pinned h says the run is not a refinement.
#[test]
fn a_scene_file_refines_as_the_flags_do() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/scenes/shock-tube.toml");
    let file = file.to_str().unwrap();
    let from_file = l1_rho(dir.path(), &["--config", file, "--particles", "800"]);
    let from_flags = l1_rho(dir.path(), &["shock-tube", "--particles", "800"]);
    assert_eq!(from_file["errors"], from_flags["errors"]);
    assert!(from_flags["details"].get("refinement").is_none());
    let pinned = l1_rho(
        dir.path(),
        &["shock-tube", "--particles", "800", "--h", "0.015"],
    );
    let note = pinned["details"]["refinement"].as_str().unwrap();
    assert!(
        note.starts_with("not a refinement") && note.contains("h = 0.015"),
        "{note}"
    );
}

/// Issue 12, item 7: a snapshot's file is named the same from a scene file as from the flag.
#[test]
fn snapshot_files_are_named_as_written_in_a_file_too() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    fs::write(&file, "scene = \"shock-tube\"\nsnapshots = [5e-2, 0.1]\n").unwrap();
    let o = gspm(
        dir.path(),
        &["run", "--config", "s.toml", "--quiet", "--out", "a"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = gspm(
        dir.path(),
        &[
            "run",
            "shock-tube",
            "--snapshots",
            "5e-2,0.1",
            "--quiet",
            "--out",
            "b",
        ],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for name in ["t_5e-2.csv", "t_0.1.csv"] {
        let a = fs::read(dir.path().join("a").join(name)).unwrap();
        let b = fs::read(dir.path().join("b").join(name)).unwrap();
        assert_eq!(a, b, "{name}");
    }
}

/// Issue 12, item 8: snapshots never change the trajectory. A time between two steps is taken
/// at the next step boundary (the summary gives that time), and final.csv is bit-identical
/// with and without snapshots.
#[test]
fn snapshots_do_not_change_the_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec!["run", "shock-tube", "--quiet", "--out", out];
        args.extend_from_slice(extra);
        let o = gspm(dir.path(), &args);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        fs::read(dir.path().join(out).join("final.csv")).unwrap()
    };
    for variant in ["gspm", "gspm-conservative-muscl+summation"] {
        let plain = run("p", &["--variant", variant]);
        let with = run("w", &["--variant", variant, "--snapshots", "0.1234"]);
        assert!(
            plain == with,
            "{variant}: final.csv differs once snapshots are taken"
        );
    }
    let plain = run("plain", &["--scheme", "sph"]);
    let with = run(
        "with",
        &["--scheme", "sph", "--snapshots", "0.1234,0.0501,0.05"],
    );
    assert!(
        plain == with,
        "sph: final.csv differs once snapshots are taken"
    );
    let s = summary(&dir.path().join("with"));
    let times: Vec<(String, f64)> = s["details"]["snapshot_times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["file"].as_str().unwrap().to_string(),
                e["time"].as_f64().unwrap(),
            )
        })
        .collect();
    // dt = 0.005: 0.1234 is taken at step 25 (t = 0.125), 0.0501 at step 11 (t = 0.055), and
    // 0.05 at step 10 (its own time)
    let expect = [
        ("t_0.1234.csv", 0.125),
        ("t_0.0501.csv", 0.055),
        ("t_0.05.csv", 0.05),
    ];
    for ((file, t), (want_file, want_t)) in times.iter().zip(expect) {
        assert_eq!(file, want_file);
        assert!(
            (t - want_t).abs() < 1e-12,
            "{file}: taken at {t}, expected {want_t}"
        );
    }
}

/// Issue 12, item 9: the budget in summary.json is that of final.csv, recomputed from the file.
#[test]
fn the_summary_budget_is_that_of_final_csv() {
    let dir = tempfile::tempdir().unwrap();
    for (scene, variant) in [
        ("shock-tube", "gspm"),
        ("shock-tube", "sph"),
        ("tnt-slab", "cspm"),
    ] {
        let mut args = vec!["run", scene, "--variant", variant, "--quiet", "--out", "o"];
        if scene == "tnt-slab" {
            args.extend_from_slice(&["--particles", "100"]);
        }
        let _ = fs::remove_dir_all(dir.path().join("o"));
        let o = gspm(dir.path(), &args);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let csv = fs::read_to_string(dir.path().join("o/final.csv")).unwrap();
        let (mut energy, mut momentum, mut scale) = (0.0, 0.0, 0.0);
        for line in csv.lines().skip(1) {
            let f: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            let (m, v, e) = (f[1], f[3], f[5]);
            energy += m * (e + 0.5 * v * v);
            momentum += m * v;
            scale += m * v.abs();
        }
        let s = summary(&dir.path().join("o"));
        let e_final = s["energy"]["final"].as_f64().unwrap();
        let p_final = s["conservation"]["momentum_final"].as_f64().unwrap();
        assert!(
            ((e_final - energy) / energy).abs() < 1e-12,
            "{scene} {variant}: energy {e_final} in the summary, {energy} from final.csv"
        );
        assert!(
            ((p_final - momentum) / scale).abs() < 1e-12,
            "{scene} {variant}: momentum {p_final} in the summary, {momentum} from final.csv \
             (relative to sum m |v|)"
        );
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Issue 12, item 5: a run owns the files it writes, and only those. A later run into the same
/// folder removes the earlier run's snapshots and last_good.csv that it does not write itself;
/// a file it did not write is refused. A temporary file of an older gspm's killed write
/// (`.final.csv.XXXXXX`) is not in the manifest, so it is left alone (issue 27: ownership by
/// content).
#[test]
fn a_run_removes_only_its_own_earlier_files() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let mut full = vec!["run", "shock-tube", "--quiet", "--out", "o"];
        full.extend_from_slice(args);
        gspm(dir.path(), &full)
    };
    assert_eq!(code(&run(&["--snapshots", "0.1"])), 0);
    fs::write(dir.path().join("o/notes.txt"), "the user's").unwrap();
    fs::write(dir.path().join("o/.final.csv.Ab12Cd"), "a killed write").unwrap();
    // a failed run: no stale t_0.1.csv or final.csv beside its failed summary
    assert_eq!(code(&run(&["--scheme", "cspm"])), 1);
    let listing = names(&dir.path().join("o"));
    assert_eq!(
        listing,
        [
            ".final.csv.Ab12Cd",
            ".gspm-run.manifest.json",
            ".gspm.lock",
            "last_good.csv",
            "notes.txt",
            "summary.json"
        ],
        "{listing:?}"
    );
    // a successful run: no stale last_good.csv
    assert_eq!(code(&run(&[])), 0);
    let listing = names(&dir.path().join("o"));
    assert_eq!(
        listing,
        [
            ".final.csv.Ab12Cd",
            ".gspm-run.manifest.json",
            ".gspm.lock",
            "final.csv",
            "notes.txt",
            "summary.json"
        ],
        "{listing:?}"
    );
    // a summary.json that gspm run did not write is never overwritten
    let foreign = dir.path().join("f");
    fs::create_dir(&foreign).unwrap();
    fs::write(foreign.join("summary.json"), "mine").unwrap();
    let o = gspm(dir.path(), &["run", "shock-tube", "--quiet", "--out", "f"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("did not write"), "{}", stderr(&o));
    assert_eq!(
        fs::read_to_string(foreign.join("summary.json")).unwrap(),
        "mine"
    );
    assert_eq!(names(&foreign), ["summary.json"]);
}

/// Two runs into one folder at once: the summary and the snapshots always come from one run.
#[test]
fn concurrent_runs_never_interleave_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_gspm");
    for _ in 0..6 {
        let spawn = |scheme: &str| {
            std::process::Command::new(bin)
                .args([
                    "run",
                    "shock-tube",
                    "--quiet",
                    "--snapshots",
                    "0.1",
                    "--out",
                    "o",
                ])
                .args(["--scheme", scheme])
                .current_dir(dir.path())
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap()
        };
        let (mut a, mut b) = (spawn("sph"), spawn("gspm"));
        assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
        let s = summary(&dir.path().join("o"));
        let scheme = s["scheme"].as_str().unwrap();
        let snapshot = fs::read_to_string(dir.path().join("o/t_0.1.csv")).unwrap();
        let alone = tempfile::tempdir().unwrap();
        let o = gspm(
            alone.path(),
            &[
                "run",
                "shock-tube",
                "--quiet",
                "--snapshots",
                "0.1",
                "--out",
                "o",
                "--scheme",
                scheme,
            ],
        );
        assert_eq!(code(&o), 0);
        let want = fs::read_to_string(alone.path().join("o/t_0.1.csv")).unwrap();
        assert!(
            snapshot == want,
            "t_0.1.csv is not from the {scheme} run that wrote summary.json"
        );
    }
}

/// Issue 12, item 5: `gspm verify --out DIR` refuses a folder that holds files it did not
/// write (a project root's README.md), unless it holds an earlier verify's manifest.
#[test]
fn verify_refuses_a_folder_it_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("README.md"), "a project's readme").unwrap();
    let o = gspm(dir.path(), &["verify", "--quick", "--out", "."]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds no earlier `gspm verify` manifest"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("README.md")).unwrap(),
        "a project's readme"
    );
    assert_eq!(names(dir.path()), ["README.md"]);
}

/// Issue 12, item 6: a run whose estimated memory exceeds what the machine has is refused with
/// the estimate (here about 3e14 bytes: every pair of 4e6 particles interacts), before any
/// work and without output.
#[test]
fn a_run_the_machine_cannot_hold_is_refused_with_its_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &[
            "run",
            "shock-tube",
            "--particles",
            "4000000",
            "--h",
            "1",
            "--out",
            "o",
        ],
    );
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the run's memory") && err.contains("pairs") && err.contains("GB"),
        "{err}"
    );
    assert!(!dir.path().join("o").exists());
}

/// Issue 12, item 6: an absurd step count is refused with the count; --max-steps sets the cap.
#[test]
fn an_absurd_step_count_is_refused_unless_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &["run", "shock-tube", "--dt", "1e-300", "--out", "o"],
    );
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("2e299"), "{}", stderr(&o));
    // the paper's 40 steps against a cap of 10, then of 40
    let o = gspm(
        dir.path(),
        &["run", "shock-tube", "--max-steps", "10", "--out", "o"],
    );
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("4e1 (t_end"), "{}", stderr(&o));
    let o = gspm(
        dir.path(),
        &[
            "run",
            "shock-tube",
            "--max-steps",
            "40",
            "--quiet",
            "--out",
            "o",
        ],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

/// Issue 12, item 6: a scene file above 1 MiB is refused before it is parsed.
#[test]
fn an_oversized_scene_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let times: Vec<String> = (1..200_000)
        .map(|k| format!("{}", k as f64 * 1e-6))
        .collect();
    let text = format!(
        "scene = \"shock-tube\"\nsnapshots = [{}]\n",
        times.join(", ")
    );
    assert!(text.len() > 1 << 20);
    fs::write(dir.path().join("big.toml"), text).unwrap();
    let o = gspm(dir.path(), &["run", "--config", "big.toml", "--out", "o"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("more than the 1048576 bytes allowed for a scene file"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.path().join("o").exists());
}

/// Issue 12, item 10: numbers in messages and CSV cells are printed in a short round-trip
/// form, never as 300-digit decimals.
#[test]
fn huge_numbers_are_printed_short() {
    let dir = tempfile::tempdir().unwrap();
    let o = gspm(
        dir.path(),
        &["run", "shock-tube", "--dt", "1e300", "--out", "o"],
    );
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("--dt = 1e300 is not allowed"),
        "{}",
        stderr(&o)
    );
    fs::write(
        dir.path().join("g.toml"),
        "scene = \"shock-tube\"\n[gas]\nleft = [1e300, 0.0, 1e300]\n",
    )
    .unwrap();
    let o = gspm(
        dir.path(),
        &["run", "--config", "g.toml", "--quiet", "--out", "o"],
    );
    assert_eq!(code(&o), 1, "the run breaks down at once: {}", stderr(&o));
    let csv = fs::read_to_string(dir.path().join("o/last_good.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(row.starts_with("-0.6,1.875e297,1e300,0,1e300,"), "{row}");
}

/// Issue 13, item 4: a local swap of two particles (CSPM with viscosity at the shock tube's
/// contact, particle 319 with 320) is counted in `details.crossings` and the run goes on to
/// t_end; CSPM without viscosity, whose particles interpenetrate, still breaks down as tangled.
#[test]
fn a_local_swap_is_reported_and_an_interpenetration_is_a_breakdown() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["run", "shock-tube", "--quiet", "--variant"];
    let o = gspm(
        dir.path(),
        &[&args[..], &["cspm+av", "--out", "swap"]].concat(),
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let s = summary(&dir.path().join("swap"));
    assert_eq!(s["outcome"]["status"], "ok");
    let c = &s["details"]["crossings"];
    assert!(c["steps"].as_u64().unwrap() > 0, "{c}");
    assert_eq!(c["max_inverted_pairs"], 1, "{c}");
    // the swap is at the contact, between the layout's two spacings
    assert_eq!(c["first"]["particle"], 319, "{c}");
    let o = gspm(
        dir.path(),
        &[&args[..], &["cspm", "--out", "tangled"]].concat(),
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let s = summary(&dir.path().join("tangled"));
    assert_eq!(s["outcome"]["cause"], "tangled-particles", "{s}");
}
