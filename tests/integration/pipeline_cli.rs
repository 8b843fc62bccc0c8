//! The pipeline from the command line: the plan, shards run as separate processes and merged,
//! a killed run resumed from its store, and the store's refusals.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Studies small enough for a test, with runs of two kinds (forced and scene runs).
const STUDIES: &str = "manufactured,peers";

struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("gspm-pipeline-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    /// `gspm verify --quick --study STUDIES ARGS`, run in the folder `cwd` of the scratch.
    fn verify(&self, cwd: &str, args: &[&str], env: &[(&str, &str)]) -> Output {
        let dir = self.0.join(cwd);
        fs::create_dir_all(&dir).unwrap();
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_gspm"));
        cmd.current_dir(&dir)
            .args(["verify", "--quick", "--catalog"])
            .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("verification"))
            .args(["--study", STUDIES])
            .args(args);
        for (k, v) in env {
            cmd.env(k, v);
        }
        cmd.output().unwrap()
    }

    fn path(&self, rel: &str) -> PathBuf {
        self.0.join(rel)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file of a report folder but the index (whose seconds column is a timing), by name.
fn reports(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "README.md" && !n.starts_with('.'))
        .map(|n| {
            let bytes = fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect();
    files.sort();
    files
}

fn keys(plan_json: &[u8]) -> BTreeSet<String> {
    let v: serde_json::Value = serde_json::from_slice(plan_json).unwrap();
    v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["key"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn three_shards_in_three_processes_merge_into_the_reports_of_one_run() {
    let s = Scratch::new("shards");
    let whole = s.verify("one", &["--out", "out"], &[]);
    assert!(whole.status.success(), "{}", stderr(&whole));
    for k in 1..=3 {
        let store = s.path(&format!("store{k}"));
        let shard = format!("{k}/3");
        let o = s.verify(
            "shards",
            &["--shard", &shard, "--store", store.to_str().unwrap()],
            &[],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!s.path("shards/out").exists(), "a shard writes no reports");
    }
    let stores: Vec<String> = (1..=3)
        .map(|k| s.path(&format!("store{k}")).display().to_string())
        .collect();
    let mut args = vec!["--out", "out", "--merge"];
    args.extend(stores.iter().map(String::as_str));
    let merged = s.verify("merged", &args, &[]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    let (a, b) = (reports(&s.path("one/out")), reports(&s.path("merged/out")));
    assert!(
        a.len() >= 3,
        "the reports of {STUDIES}: {:?}",
        a.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((na, ba), (nb, bb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(
            ba == bb,
            "{na} differs between the merged and the unsharded run"
        );
    }
    assert_eq!(a.len(), b.len());
    // the merge refuses a missing shard, naming a run
    let missing = s.verify(
        "partial",
        &["--out", "out", "--merge", &stores[0], &stores[1]],
        &[],
    );
    assert_eq!(missing.status.code(), Some(2), "{}", stderr(&missing));
    assert!(
        stderr(&missing).contains("is in none of the stores"),
        "{}",
        stderr(&missing)
    );
    // and a run in two stores
    let twice = s.verify(
        "twice",
        &[
            "--out", "out", "--merge", &stores[0], &stores[1], &stores[2], &stores[0],
        ],
        &[],
    );
    assert_eq!(twice.status.code(), Some(2), "{}", stderr(&twice));
    assert!(
        stderr(&twice).contains("must come from one store"),
        "{}",
        stderr(&twice)
    );
}

#[test]
fn the_slices_of_a_plan_partition_it() {
    let s = Scratch::new("slices");
    let plan = s.verify("p", &["--plan", "--json"], &[]);
    assert!(plan.status.success(), "{}", stderr(&plan));
    let v: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    let all = keys(&plan.stdout);
    assert_eq!(all.len() as u64, v["unique"].as_u64().unwrap());
    assert!(v["declared"].as_u64().unwrap() >= v["unique"].as_u64().unwrap());
    let mut union = BTreeSet::new();
    for k in 1..=3 {
        let slice = s.verify(
            "p",
            &["--plan", "--json", "--shard", &format!("{k}/3")],
            &[],
        );
        let slice = keys(&slice.stdout);
        assert!(!slice.is_empty());
        assert!(
            union.is_disjoint(&slice),
            "slice {k} repeats a run of another"
        );
        union.extend(slice);
    }
    assert_eq!(union, all);
}

#[test]
fn a_killed_verify_resumes_from_its_store() {
    let s = Scratch::new("resume");
    let store = s.path("store");
    let store = store.to_str().unwrap();
    let plain = s.verify("plain", &["--out", "out"], &[]);
    assert!(plain.status.success(), "{}", stderr(&plain));
    let killed = s.verify(
        "resumed",
        &["--out", "out", "--store", store],
        &[("GSPM_TEST_ABORT_AFTER_RECORDS", "5")],
    );
    assert!(!killed.status.success(), "the fault point aborts the run");
    assert!(
        !s.path("resumed/out/README.md").exists(),
        "no reports from a killed run"
    );
    let records = fs::read_dir(store)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".json"))
        .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
        .count();
    assert!(
        records >= 5,
        "the records written before the abort stay: {records}"
    );
    let resumed = s.verify("resumed", &["--out", "out", "--store", store], &[]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(
        stderr(&resumed).contains(&format!("{records} read from the store")),
        "{}",
        stderr(&resumed)
    );
    assert_eq!(
        reports(&s.path("plain/out")),
        reports(&s.path("resumed/out"))
    );
}

#[test]
fn a_store_refuses_what_it_did_not_write() {
    let s = Scratch::new("refusals");
    // a folder with files and no marker
    fs::create_dir_all(s.path("foreign")).unwrap();
    fs::write(s.path("foreign/notes.txt"), "mine").unwrap();
    let foreign = s.path("foreign");
    let o = s.verify(
        "x",
        &["--out", "out", "--store", foreign.to_str().unwrap()],
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no gspm store here"), "{}", stderr(&o));
    assert_eq!(
        fs::read_to_string(s.path("foreign/notes.txt")).unwrap(),
        "mine"
    );
    // a store of another version
    let store = s.path("store");
    let o = s.verify(
        "x",
        &["--shard", "1/4", "--store", store.to_str().unwrap()],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let marker = store.join(".gspm-store.json");
    let text = fs::read_to_string(&marker).unwrap();
    fs::write(
        &marker,
        text.replace(env!("CARGO_PKG_VERSION"), "0.0.0-other"),
    )
    .unwrap();
    let o = s.verify(
        "y",
        &["--out", "out", "--merge", store.to_str().unwrap()],
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("0.0.0-other"), "{}", stderr(&o));
    fs::write(&marker, text).unwrap();
    // a record whose content is not the planned run's
    let record = fs::read_dir(&store)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| !p.file_name().unwrap().to_string_lossy().starts_with('.'))
        .unwrap();
    // a link in a record's place is refused, not followed
    let outside = s.path("outside.json");
    fs::write(&outside, "{}").unwrap();
    let saved = s.path("saved-record");
    fs::rename(&record, &saved).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&outside, &record).unwrap();
        let o = s.verify(
            "l",
            &["--shard", "1/4", "--store", store.to_str().unwrap()],
            &[],
        );
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
        fs::remove_file(&record).unwrap();
    }
    fs::rename(&saved, &record).unwrap();
    let body = fs::read_to_string(&record).unwrap();
    fs::write(
        &record,
        body.replacen("\"particles\":", "\"particles\":1", 1),
    )
    .unwrap();
    let o = s.verify(
        "z",
        &["--shard", "1/4", "--store", store.to_str().unwrap()],
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(record.file_name().unwrap().to_str().unwrap()),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_study_reports_the_same_alone_or_with_others() {
    let s = Scratch::new("alone");
    let both = s.verify("both", &["--out", "out"], &[]);
    assert!(both.status.success(), "{}", stderr(&both));
    let o = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .current_dir(s.path("both"))
        .args(["verify", "--quick", "--catalog"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("verification"))
        .args(["--study", "peers", "--out", "alone"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (s.path("both/out/peers.md"), s.path("both/alone/peers.md"));
    let strip = |p: &Path| {
        // the command each names differs by its --study and --out only
        fs::read_to_string(p)
            .unwrap()
            .lines()
            .filter(|l| !l.contains("written by `"))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&a), strip(&b));
    assert!(strip(&a).len() > 20);
}

#[test]
fn a_selection_names_only_studies_of_the_catalog() {
    let s = Scratch::new("select");
    let o = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .current_dir(&s.0)
        .args([
            "verify",
            "--quick",
            "--study",
            "no-such-study",
            "--out",
            "out",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--study no-such-study"),
        "{}",
        stderr(&o)
    );
    assert!(!s.path("out").exists());
    let o = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .current_dir(&s.0)
        .args(["verify", "--quick", "--study", "peers"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "a subset needs --out: {}",
        stderr(&o)
    );
}
