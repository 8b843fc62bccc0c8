//! Issue 27, items 1 and 2: no command deletes or writes outside its folder, whatever its
//! manifest says; ownership is by content; a folder never holds two sets under one complete
//! manifest, after a full disk or a kill at any step of a commit.

use super::assess_cli::ASSESS_ST_FINAL;
use crate::cli::gspm_in;
use serde_json::Value;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file under `dir` (names relative to it) with its bytes, the lock file aside.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut all = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if !path.ends_with(".gspm.lock") {
                let rel = path.strip_prefix(dir).unwrap().to_path_buf();
                all.insert(rel, fs::read(&path).unwrap());
            }
        }
    }
    all
}

/// Add an entry `name` (with some size and digest) to the `files` of the manifest at `path`.
fn craft(path: &Path, name: &str) {
    let mut m: Value = serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
    let digest = "0".repeat(64);
    m["files"][name] = serde_json::json!({"bytes": 9, "sha256": digest});
    fs::write(path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
}

fn run_sph(cwd: &Path, out: &str) -> Output {
    gspm_in(
        cwd,
        &[
            "run",
            "discontinuous-function",
            "--scheme",
            "sph",
            "--out",
            out,
        ],
    )
}

/// The issue's four-line reproduction: before, exit 0 and victim.txt gone.
#[test]
fn a_crafted_run_manifest_deletes_nothing_outside_its_folder() {
    let top = tempfile::tempdir().unwrap();
    assert_eq!(code(&run_sph(top.path(), "o")), 0);
    fs::write(top.path().join("victim.txt"), "precious").unwrap();
    let absolute = top.path().join("victim.txt").display().to_string();
    for entry in ["../victim.txt", absolute.as_str(), "sub/../../victim.txt"] {
        let manifest = top.path().join("o/.gspm-run.manifest.json");
        let clean = fs::read(&manifest).unwrap();
        craft(&manifest, entry);
        let before = snapshot(top.path());
        let o = run_sph(top.path(), "o");
        assert_eq!(code(&o), 2, "{entry}: {}", stderr(&o));
        assert!(stderr(&o).contains(&format!("{entry:?}")), "{}", stderr(&o));
        assert_eq!(snapshot(top.path()), before, "{entry}: something changed");
        fs::write(&manifest, clean).unwrap();
    }
    assert_eq!(
        code(&run_sph(top.path(), "o")),
        0,
        "the clean manifest is taken"
    );
    assert_eq!(
        fs::read_to_string(top.path().join("victim.txt")).unwrap(),
        "precious"
    );
}

/// A user's own `final.csv` in a folder that once held a run: neither overwritten nor deleted.
#[test]
fn a_users_file_under_a_run_name_is_neither_overwritten_nor_deleted() {
    let top = tempfile::tempdir().unwrap();
    assert_eq!(code(&run_sph(top.path(), "o")), 0);
    fs::write(top.path().join("o/final.csv"), "the user's own final.csv").unwrap();
    let before = snapshot(top.path());
    let o = run_sph(top.path(), "o");
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("final.csv (not as `gspm run` wrote it)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(snapshot(top.path()), before);
}

/// The committed reports' manifests: each file they list is as verify or performance wrote
/// it, and a patched entry there turns no command into `rm`.
#[test]
fn a_patched_manifest_in_the_committed_reports_deletes_nothing() {
    let top = tempfile::tempdir().unwrap();
    let copy = top.path().join("reports");
    fs::create_dir(&copy).unwrap();
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    for e in fs::read_dir(&committed).unwrap() {
        let path = e.unwrap().path();
        if path.is_file() {
            fs::copy(&path, copy.join(path.file_name().unwrap())).unwrap();
        }
    }
    fs::write(top.path().join("victim.txt"), "precious").unwrap();
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("verification");
    let catalog = catalog.to_str().unwrap();
    let commands: [(&str, Vec<&str>); 2] = [
        (
            ".gspm-verify.manifest.json",
            vec!["verify", "--catalog", catalog, "--out", "reports"],
        ),
        (
            ".gspm-performance.manifest.json",
            vec!["performance", "--quick", "--no-verify", "--out", "reports"],
        ),
    ];
    for (manifest, args) in commands {
        let path = copy.join(manifest);
        let clean = fs::read(&path).unwrap();
        craft(&path, "../victim.txt");
        let before = snapshot(top.path());
        let o = gspm_in(top.path(), &args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("\"../victim.txt\""), "{}", stderr(&o));
        assert_eq!(snapshot(top.path()), before, "{args:?} changed something");
        fs::write(&path, clean).unwrap();
    }
}

/// An assessment's folder: the same rule.
#[test]
fn a_crafted_assess_manifest_deletes_nothing() {
    let top = tempfile::tempdir().unwrap();
    let run = gspm_in(top.path(), &["run", "shock-tube", "--quiet", "--out", "st"]);
    assert_eq!(code(&run), 0, "{}", stderr(&run));
    let assess = |_: ()| gspm_in(top.path(), &ASSESS_ST_FINAL);
    assert_eq!(code(&assess(())), 0);
    fs::write(top.path().join("victim.md"), "precious").unwrap();
    craft(
        &top.path().join("a/.gspm-assess.manifest.json"),
        "../victim.md",
    );
    let before = snapshot(top.path());
    let o = assess(());
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_eq!(snapshot(top.path()), before);
}

/// `verify --catalog X` without `--out` would have replaced the committed default reports.
#[test]
fn another_catalog_writes_only_where_out_says() {
    let top = tempfile::tempdir().unwrap();
    let catalog = top.path().join("mine");
    fs::create_dir(&catalog).unwrap();
    fs::write(
        catalog.join("ops.toml"),
        "[study]\nname = \"ops\"\nkind = \"operators\"\ntitle = \"t\"\n\n[parameters]\n\
         resolutions = [20, 40]\n\n[[gate]]\nmetric = \"cspm.uniform.linear_fx_linf\"\n\
         max = 1e-11\nreason = \"exact for linear fields\"\n",
    )
    .unwrap();
    let o = gspm_in(top.path(), &["verify", "--catalog", "mine"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("needs --out"), "{}", stderr(&o));
    assert!(!top.path().join("reports").exists());
    let o = gspm_in(top.path(), &["verify", "--catalog", "mine", "--out", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(top.path().join("r/ops.md").exists());
}

/// The files of a run's set under a complete manifest, else `None` (a set under way).
fn complete_set(dir: &Path) -> Option<BTreeMap<String, Vec<u8>>> {
    let text = fs::read_to_string(dir.join(".gspm-run.manifest.json")).ok()?;
    let m: Value = serde_json::from_str(&text).unwrap();
    if m["complete"] != true {
        return None;
    }
    let listed: Vec<String> = m["files"].as_object().unwrap().keys().cloned().collect();
    let mut present: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n != "notes.txt")
        .collect();
    present.sort();
    assert_eq!(
        present, listed,
        "a complete manifest that is not the folder"
    );
    Some(
        listed
            .into_iter()
            .map(|n| {
                let bytes = fs::read(dir.join(&n)).unwrap();
                (n, bytes)
            })
            .collect(),
    )
}

/// Whether `set` is wholly one run's: its CSV files are those of `reference` (a clean run of
/// the scheme its summary names); `summary.json` differs only in its wall time.
fn is_whole_run(set: &BTreeMap<String, Vec<u8>>, references: &BTreeMap<String, PathBuf>) {
    let summary: Value = serde_json::from_slice(&set["summary.json"]).unwrap();
    let scheme = summary["scheme"].as_str().unwrap();
    let reference = &references[scheme];
    for (name, bytes) in set.iter().filter(|(n, _)| n.ends_with(".csv")) {
        assert_eq!(
            Some(bytes),
            fs::read(reference.join(name)).ok().as_ref(),
            "{name} in a set whose summary is {scheme}'s"
        );
    }
    let mut names: Vec<String> = set.keys().cloned().collect();
    let mut want: Vec<String> = fs::read_dir(reference)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    want.sort();
    assert_eq!(names, want, "a {scheme} set with other files");
}

const SPH: [&str; 6] = [
    "--scheme",
    "sph",
    "--snapshots",
    "0.1",
    "--particles",
    "400",
];
const GSPM: [&str; 6] = [
    "--scheme",
    "gspm",
    "--snapshots",
    "0.05,0.15",
    "--particles",
    "400",
];

fn tube(cwd: &Path, out: &str, method: &[&str], env: &[(&str, String)]) -> Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_gspm"));
    cmd.args(["run", "shock-tube", "--quiet", "--out", out])
        .args(method)
        .current_dir(cwd);
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().unwrap()
}

fn references(top: &Path, methods: [&[&str]; 2]) -> BTreeMap<String, PathBuf> {
    let mut refs = BTreeMap::new();
    for (scheme, method) in ["sph", "gspm"].into_iter().zip(methods) {
        let out = format!("ref-{scheme}");
        assert_eq!(code(&tube(top, &out, method, &[])), 0);
        refs.insert(scheme.to_string(), top.join(out));
    }
    refs
}

/// A kill at every file-system step of a commit (SIGKILL's effect: no clean-up) leaves the old
/// complete set or an incomplete manifest, never a complete manifest over two sets; the next
/// run takes it up.
#[test]
fn a_commit_killed_at_any_step_never_mixes_two_sets() {
    let top = tempfile::tempdir().unwrap();
    let refs = references(top.path(), [&SPH, &GSPM]);
    let mut killed = 0;
    for step in 1..40 {
        assert_eq!(code(&tube(top.path(), "o", &SPH, &[])), 0);
        fs::write(top.path().join("o/notes.txt"), "the user's").unwrap();
        let env = [("GSPM_TEST_ABORT_AT_STEP", step.to_string())];
        let o = tube(top.path(), "o", &GSPM, &env);
        let dir = top.path().join("o");
        if let Some(set) = complete_set(&dir) {
            is_whole_run(&set, &refs);
        }
        if o.status.success() {
            break;
        }
        assert_eq!(
            o.status.code(),
            None,
            "step {step}: not killed: {}",
            stderr(&o)
        );
        killed += 1;
        // the next run finishes what the killed one left
        let o = tube(top.path(), "o", &GSPM, &[]);
        assert_eq!(code(&o), 0, "step {step}: {}", stderr(&o));
        let set = complete_set(&dir).expect("a complete set after the next run");
        is_whole_run(&set, &refs);
        assert_eq!(
            fs::read_to_string(dir.join("notes.txt")).unwrap(),
            "the user's"
        );
        assert!(!dir.join(".gspm-run.staging").exists());
    }
    assert!(killed >= 10, "only {killed} steps were tried");
}

/// A full disk (the file-size limit, with SIGXFSZ ignored so that writes fail with EFBIG as
/// on a full disk) during the commit leaves the old set and its manifest as they were.
#[cfg(unix)]
#[test]
fn a_full_disk_during_a_commit_leaves_the_old_set_whole() {
    let top = tempfile::tempdir().unwrap();
    assert_eq!(code(&tube(top.path(), "o", &SPH, &[])), 0);
    let before = snapshot(&top.path().join("o"));
    let bin = env!("CARGO_BIN_EXE_gspm");
    let mut failed = 0;
    // 512-byte blocks: from failing on the first staged file to failing on the manifest
    for blocks in [1, 4, 16, 32, 48, 64] {
        let script = format!(
            "trap '' XFSZ; ulimit -f {blocks}; exec {bin} run shock-tube --quiet --out o {}",
            GSPM.join(" ")
        );
        let o = std::process::Command::new("sh")
            .args(["-c", &script])
            .current_dir(top.path())
            .output()
            .unwrap();
        if o.status.success() {
            continue;
        }
        failed += 1;
        assert_eq!(code(&o), 1, "{blocks} blocks: {}", stderr(&o));
        assert_eq!(snapshot(&top.path().join("o")), before, "{blocks} blocks");
    }
    assert!(failed >= 3, "the limit stopped only {failed} commits");
}

/// Every file the committed reports' manifests list is there as the command wrote it, so the
/// README's main command takes those folders up (a report edited by hand is refused by name).
#[test]
fn the_committed_reports_are_as_their_manifests_record() {
    use gspm::run::owned_dir::{Command, OwnedDir};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (dir, command) in [
        ("reports", Command::Verify),
        ("reports", Command::Performance),
        ("reports/extended", Command::Verify),
    ] {
        let owned = OwnedDir::new(&root.join(dir), command);
        let manifest = owned.manifest().unwrap().expect("a manifest");
        assert!(manifest.complete, "{dir}: {command:?}");
        owned.check(&[]).unwrap_or_else(|e| panic!("{dir}: {e}"));
        for name in manifest.files.keys() {
            assert!(
                root.join(dir).join(name).is_file(),
                "{dir}/{name} is missing"
            );
        }
    }
}

/// Real signals: SIGINT and SIGTERM sent at spread-out moments of a run whose commit writes
/// 150 snapshots, up to its very end. Wherever a signal lands, the folder never holds a
/// complete manifest over files of two runs.
#[cfg(unix)]
#[test]
fn sigint_and_sigterm_during_a_long_commit_never_mix_two_sets() {
    let top = tempfile::tempdir().unwrap();
    let times = |first: usize| {
        (0..150)
            .map(|i| format!("{}", (first + i) as f64 * 1e-3))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (a, b) = (times(1), times(20));
    let sph = ["--scheme", "sph", "--snapshots", &a];
    let gspm = ["--scheme", "gspm", "--snapshots", &b];
    let refs = references(top.path(), [&sph, &gspm]);
    // the run's length: the shortest of three (the first pays for a cold cache)
    let whole = (0..3)
        .map(|_| {
            let start = std::time::Instant::now();
            assert_eq!(code(&tube(top.path(), "o", &gspm, &[])), 0);
            start.elapsed()
        })
        .min()
        .unwrap();
    let bin = env!("CARGO_BIN_EXE_gspm");
    for signal in ["INT", "TERM"] {
        for percent in [30, 45, 55, 65, 75, 85, 95, 100] {
            assert_eq!(code(&tube(top.path(), "o", &sph, &[])), 0);
            let mut child = std::process::Command::new(bin)
                .args(["run", "shock-tube", "--quiet", "--out", "o"])
                .args(gspm)
                .current_dir(top.path())
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(whole * percent / 100);
            let _ = std::process::Command::new("kill")
                .args([format!("-{signal}"), child.id().to_string()])
                .status();
            child.wait().unwrap();
            if let Some(set) = complete_set(&top.path().join("o")) {
                is_whole_run(&set, &refs);
            }
        }
    }
}
