//! `gspm performance`: the hot path timed on this machine, into DIR/performance.md.

use super::{check_owned, commit, prepare_out};
use anyhow::Result;
use clap::Args;
use gspm::run::owned_dir::{Command, OwnedDir};
use std::path::PathBuf;

#[derive(Args)]
pub(super) struct PerformanceArgs {
    /// The reduced set: N up to 102 400, a shortened all-pairs run, only `verify --quick`.
    #[arg(long)]
    quick: bool,
    /// Do not time the verification catalog.
    #[arg(long)]
    no_verify: bool,
    /// Output folder.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
}

pub(super) fn performance(args: PerformanceArgs) -> Result<i32> {
    let owned = OwnedDir::new(&args.out, Command::Performance);
    let planned = [
        "performance.md",
        "performance.json",
        "performance-steps.svg",
    ]
    .map(String::from);
    prepare_out(&args.out)?;
    check_owned(&owned, &planned)?;
    let report = gspm::performance::run(args.quick, !args.no_verify)?;
    let mut files = vec![("performance.md".to_string(), report.markdown.into_bytes())];
    for (file, svg) in report.charts {
        files.push((file, svg.into_bytes()));
    }
    files.push((
        "performance.json".into(),
        (serde_json::to_string_pretty(&report.summary)? + "\n").into_bytes(),
    ));
    commit(&owned, &files)?;
    eprintln!(
        "performance: wrote {}",
        args.out.join("performance.md").display()
    );
    Ok(0)
}
