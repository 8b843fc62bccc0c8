//! Records the git commit the binary is built from (`GSPM_GIT_COMMIT`, empty outside a git
//! checkout) and whether the files that build it differ from that commit (`GSPM_GIT_MODIFIED`:
//! `true`, `false`, or empty when unknown), for the provenance every summary and report
//! carries. Re-run when the checkout's HEAD moves or the sources change.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    for path in ["src", "Cargo.toml", "Cargo.lock", "build.rs"] {
        println!("cargo:rerun-if-changed={path}");
    }
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_default();
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        println!("cargo:rerun-if-changed={dir}/packed-refs");
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={dir}/{branch}");
        }
    }
    if let Some(common) = git(&["rev-parse", "--git-common-dir"]) {
        // a worktree's branch refs live in the common directory
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={common}/{branch}");
        }
        println!("cargo:rerun-if-changed={common}/packed-refs");
    }
    let modified = if commit.is_empty() {
        String::new()
    } else {
        git(&[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            "src",
            "Cargo.toml",
            "Cargo.lock",
            "build.rs",
        ])
        .map(|s| (!s.is_empty()).to_string())
        .unwrap_or_default()
    };
    println!("cargo:rustc-env=GSPM_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=GSPM_GIT_MODIFIED={modified}");
}
