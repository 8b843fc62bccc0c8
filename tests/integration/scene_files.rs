//! Scene files: each example reproduces its scene's defaults exactly; flags override the file;
//! bad files exit 2 naming the line and key.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gspm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gspm"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gspm-scenes-{tag}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("verification/scenes")
        .join(name)
        .display()
        .to_string()
}

fn final_csv(dir: &Path) -> Vec<u8> {
    fs::read(dir.join("final.csv")).unwrap()
}

#[test]
fn every_example_reproduces_its_scene_defaults() {
    let dir = scratch("examples");
    for (file, scene) in [
        ("discontinuous-function.toml", "discontinuous-function"),
        ("shock-tube.toml", "shock-tube"),
    ] {
        let (a, b) = (
            dir.join(format!("{scene}-file")),
            dir.join(format!("{scene}-flags")),
        );
        let out = gspm(&[
            "run",
            "--config",
            &example(file),
            "--out",
            a.to_str().unwrap(),
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = gspm(&["run", scene, "--out", b.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0));
        assert!(
            final_csv(&a) == final_csv(&b),
            "{file} does not reproduce `gspm run {scene}`"
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn flags_override_the_file() {
    let dir = scratch("override");
    let (a, b) = (dir.join("a"), dir.join("b"));
    let out = gspm(&[
        "run",
        "--config",
        &example("shock-tube.toml"),
        "--scheme",
        "sph",
        "--viscosity",
        "on",
        "--density",
        "summation",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = gspm(&[
        "run",
        "shock-tube",
        "--scheme",
        "sph",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(final_csv(&a) == final_csv(&b));
    let summary = fs::read_to_string(a.join("summary.json")).unwrap();
    assert!(summary.contains("\"scheme\": \"sph\""));
    fs::remove_dir_all(&dir).unwrap();
}

fn expect_bad_file(tag: &str, text: &str, needles: &[&str]) {
    let dir = scratch(tag);
    let file = dir.join("scene.toml");
    fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    let out = gspm(&[
        "run",
        "--config",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{tag}: {stderr}");
    assert!(!stderr.contains("panicked"), "{tag}: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{tag}: '{n}' not in: {stderr}");
    }
    assert!(!out_dir.exists(), "{tag}: output left behind");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_scene_files_exit_2() {
    expect_bad_file(
        "unknown",
        "scene = \"shock-tube\"\npartcles = 400\n",
        &["line 2", "partcles"],
    );
    expect_bad_file(
        "table",
        "scene = \"shock-tube\"\n[options]\nvisc = true\n",
        &["line 3", "visc"],
    );
    expect_bad_file("syntax", "scene = \"shock-tube\n", &["line 1"]);
    expect_bad_file(
        "type",
        "scene = \"shock-tube\"\nparticles = \"many\"\n",
        &["particles"],
    );
    expect_bad_file("scene", "scene = \"tube\"\n", &["tube"]);
    expect_bad_file(
        "gamma",
        "scene = \"shock-tube\"\n[gas]\ngamma = 1.0\n",
        &["gamma = 1"],
    );
    expect_bad_file(
        "density",
        "scene = \"shock-tube\"\n[gas]\nleft = [-1.0, 0.0, 1.0]\n",
        &["left density = -1"],
    );
    expect_bad_file(
        "pressure",
        "scene = \"shock-tube\"\n[gas]\nright = [1.0, 0.0, 0.0]\n",
        &["right pressure = 0"],
    );
    expect_bad_file(
        "snap",
        "scene = \"shock-tube\"\nsnapshots = [0.5]\n",
        &["--snapshots = 0.5"],
    );
    expect_bad_file("noscene", "particles = 400\n", &["no scene"]);
    expect_bad_file(
        "fngas",
        "scene = \"discontinuous-function\"\n[gas]\ngamma = 1.4\n",
        &["[gas] does not apply"],
    );
}

#[test]
fn missing_scene_file_exits_2() {
    let dir = scratch("missing");
    let out = gspm(&[
        "run",
        "--config",
        dir.join("nope.toml").to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.toml"));
    assert!(!dir.join("out").exists());
    fs::remove_dir_all(&dir).unwrap();
}
