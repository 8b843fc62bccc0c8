//! Issue 27, item 3: every input is bounded. Files are read through one capped read (devices,
//! FIFOs and folders refused), repeated snapshot times are refused, a run's memory estimate
//! bounds its measured peak however many snapshots it takes, and a catalog never skips a
//! study file or takes a name that is not a plain file name. Each case drives the built binary
//! and checks the exit code, the message and that nothing was written.

use crate::cli::gspm_in;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `gspm args` in `cwd` exits 2 with a message holding every needle, without a panic, and
/// leaves no `out` folder behind.
fn refused(cwd: &Path, args: &[&str], needles: &[&str]) {
    let o = gspm_in(cwd, args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
    assert!(!cwd.join("out").exists(), "{args:?} wrote its output");
}

#[test]
fn dev_zero_is_refused_as_a_scene_file_and_as_an_assessed_state() {
    let dir = tempfile::tempdir().unwrap();
    let needles = ["/dev/zero", "character device", "not a regular file"];
    refused(
        dir.path(),
        &["run", "--config", "/dev/zero", "--out", "out"],
        &needles,
    );
    refused(
        dir.path(),
        &[
            "assess",
            "shock-tube",
            "--input",
            "/dev/zero",
            "--out",
            "out",
        ],
        &needles,
    );
}

/// A FIFO (named pipe) without a writer: `gspm` must refuse it at once, not wait for a writer.
/// The child is killed after 20 s, which fails the test instead of hanging it.
#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("state.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path; mkfifo only creates the node
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    for args in [
        &["run", "--config", "state.csv", "--out", "out"][..],
        &[
            "assess",
            "shock-tube",
            "--input",
            "state.csv",
            "--out",
            "out",
        ][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_gspm"))
            .args(args)
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if start.elapsed() > Duration::from_secs(20) {
                child.kill().unwrap();
                panic!("{args:?} blocked on a FIFO without a writer");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("state.csv: is a FIFO"),
            "{}",
            stderr(&o)
        );
        assert!(!dir.path().join("out").exists());
    }
}

/// A scene file of exactly 1 MiB is read; one byte more is refused naming its size and the
/// limit (its metadata is honest here; `/proc` files, whose metadata says 0, are capped by the
/// read itself, see `src/run/bounded_read.rs`).
#[test]
fn a_scene_file_one_byte_over_the_cap_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cap = 1 << 20;
    let head = "scene = \"toro-1\"\nparticles = 20\n#";
    for (name, size) in [("at.toml", cap), ("over.toml", cap + 1)] {
        let text = format!("{head}{}\n", "x".repeat(size - head.len() - 1));
        assert_eq!(text.len(), size);
        fs::write(dir.path().join(name), text).unwrap();
    }
    let o = gspm_in(
        dir.path(),
        &["run", "--config", "at.toml", "--quiet", "--out", "at"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    refused(
        dir.path(),
        &["run", "--config", "over.toml", "--out", "out"],
        &[
            "over.toml",
            "1048577 bytes, more than the 1048576 bytes allowed for a scene file",
        ],
    );
}

/// An assessed state one byte over the 256 MiB cap (a sparse file: nothing is written or
/// read) is refused naming its size; with less memory available the cap is lower and the
/// message says so, so only the common part is checked.
#[test]
fn an_assessed_state_one_byte_over_the_cap_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = fs::File::create(dir.path().join("big.csv")).unwrap();
    file.set_len((256 << 20) + 1).unwrap();
    refused(
        dir.path(),
        &["assess", "shock-tube", "--input", "big.csv", "--out", "out"],
        &[
            "big.csv: 268435457 bytes, more than the",
            "bytes allowed for an assessment's input",
        ],
    );
}

#[test]
fn repeated_snapshot_times_are_refused_naming_the_time() {
    let dir = tempfile::tempdir().unwrap();
    // 10 000 copies of one time in a 50 KB scene file held 10 000 CSV texts (issue 27)
    let times = vec!["0.1"; 10_000].join(", ");
    let text = format!("scene = \"toro-1\"\nparticles = 20\nsnapshots = [{times}]\n");
    fs::write(dir.path().join("dup.toml"), text).unwrap();
    refused(
        dir.path(),
        &["run", "--config", "dup.toml", "--out", "out"],
        &["--snapshots = 0.1 (given 10000 times)", "at most once"],
    );
    refused(
        dir.path(),
        &[
            "run",
            "toro-1",
            "--particles",
            "20",
            "--snapshots",
            "0.1,0.2,0.10",
            "--out",
            "out",
        ],
        &["0.1 (given 2 times, as 0.1, 0.10)"],
    );
}

/// Run `gspm args` in `cwd` to its end; its exit code and peak resident set in bytes (the
/// child's own `ru_maxrss`, from `wait4`, so that other tests' children do not count).
#[cfg(target_os = "linux")]
#[allow(clippy::zombie_processes)] // reaped by wait4, which also gives its rusage
fn peak_of(cwd: &Path, args: &[&str]) -> (i32, f64) {
    let child = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: rusage is plain data; wait4 fills it for this child, which std has not reaped
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32);
    assert!(libc::WIFEXITED(status));
    (libc::WEXITSTATUS(status), usage.ru_maxrss as f64 * 1024.0)
}

/// The estimate a run was admitted with, from its `summary.json`.
fn estimate_of(out: &Path) -> f64 {
    let text = fs::read_to_string(out.join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["details"]["memory_estimate_bytes"].as_f64().unwrap()
}

/// The memory estimate bounds the measured peak of toro-1 with 44 particles and 1, 1 000 and
/// 10 000 snapshots, and is within a factor 2 of it: the estimate's CSV rows are the longest
/// possible (189 bytes) where these hold about 125, and its fixed parts are rounded up. Before
/// issue 27 the snapshots' text was not counted (10 000 snapshots: 8 MB estimated, 112 MB
/// held). `cargo test --release --test integration memory_estimate -- --nocapture` prints
/// the numbers.
#[cfg(target_os = "linux")]
#[test]
fn the_memory_estimate_bounds_the_peak_of_runs_with_many_snapshots() {
    let dir = tempfile::tempdir().unwrap();
    for n in [1usize, 1_000, 10_000] {
        let times: Vec<String> = (1..=n)
            .map(|k| format!("{:?}", 0.25 * k as f64 / (n + 1) as f64))
            .collect();
        let text = format!(
            "scene = \"toro-1\"\nparticles = 20\nsnapshots = [{}]\n",
            times.join(", ")
        );
        let config = format!("s{n}.toml");
        fs::write(dir.path().join(&config), text).unwrap();
        let out = format!("o{n}");
        let (code, peak) = peak_of(
            dir.path(),
            &["run", "--config", &config, "--quiet", "--out", &out],
        );
        assert_eq!(code, 0, "{n} snapshots");
        let estimate = estimate_of(&dir.path().join(&out));
        println!(
            "{n} snapshots: estimate {:.2} MB, measured peak {:.2} MB, ratio {:.2}",
            estimate / 1e6,
            peak / 1e6,
            estimate / peak
        );
        assert!(
            peak < estimate,
            "{n} snapshots: peak {peak} > estimate {estimate}"
        );
        assert!(
            estimate < 2.0 * peak,
            "{n} snapshots: estimate {estimate} more than twice the peak {peak}"
        );
    }
}

/// A catalog of the (quick, cheap) discontinuous-function study plus `extra` files; `verify`
/// on it must be refused before running anything.
fn catalog_with(extra: &[(&str, Option<String>)]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let catalog = dir.path().join("catalog");
    fs::create_dir(&catalog).unwrap();
    let study =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/discontinuous-function.toml");
    fs::copy(&study, catalog.join("discontinuous-function.toml")).unwrap();
    for (name, text) in extra {
        match text {
            Some(t) => fs::write(catalog.join(name), t).unwrap(),
            None => fs::create_dir(catalog.join(name)).unwrap(),
        }
    }
    (dir, catalog)
}

/// The discontinuous-function study renamed `name`.
fn study_named(name: &str) -> String {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/discontinuous-function.toml");
    let text = fs::read_to_string(path).unwrap();
    let old = "name = \"discontinuous-function\"";
    assert!(text.contains(old));
    text.replacen(old, &format!("name = {name:?}"), 1)
}

fn verify_refused(dir: &Path, needles: &[&str]) {
    refused(
        dir,
        &["verify", "--quick", "--catalog", "catalog", "--out", "out"],
        needles,
    );
}

#[cfg(unix)]
#[test]
fn a_dangling_or_unreadable_study_file_is_an_error_not_skipped() {
    let (dir, catalog) = catalog_with(&[]);
    std::os::unix::fs::symlink("/nonexistent/gone.toml", catalog.join("gone.toml")).unwrap();
    verify_refused(dir.path(), &["gone.toml", "cannot be read", "No such file"]);
    let (dir, _) = catalog_with(&[("folder.toml", None)]);
    verify_refused(dir.path(), &["folder.toml", "is a folder"]);
    let (dir, _) = catalog_with(&[("big.toml", Some("#".repeat((1 << 20) + 1)))]);
    verify_refused(
        dir.path(),
        &[
            "big.toml",
            "more than the 1048576 bytes allowed for a study file",
        ],
    );
}

#[test]
fn a_study_name_that_is_not_a_plain_file_name_is_refused() {
    for (name, needle) in [
        ("../escaped", "holds '.'"),
        ("a/b", "holds '/'"),
        ("/abs", "holds '/'"),
        (".hidden", "holds '.'"),
        ("..", "holds '.'"),
        ("", "not empty"),
        ("-flag", "starts with '-'"),
        ("README", "is reserved"),
        ("readme", "is reserved"),
        ("Summary", "is reserved"),
    ] {
        let (dir, _) = catalog_with(&[("x.toml", Some(study_named(name)))]);
        verify_refused(dir.path(), &["x.toml", needle]);
    }
}

#[test]
fn two_studies_of_one_name_are_refused() {
    let (dir, _) = catalog_with(&[("copy.toml", Some(study_named("Discontinuous-Function")))]);
    verify_refused(
        dir.path(),
        &[
            "study name 'discontinuous-function' is also the name of",
            "copy.toml",
            "unique",
        ],
    );
}
