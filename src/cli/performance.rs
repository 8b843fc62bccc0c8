//! `gspm performance`: the hot path timed on this machine, into DIR/performance.md.

use super::prepare_out;
use anyhow::Result;
use clap::Args;
use gspm::run::atomic::write_atomic;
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
    prepare_out(&args.out)?;
    let report = gspm::performance::run(args.quick, !args.no_verify)?;
    write_atomic(&args.out.join("performance.md"), report.markdown.as_bytes())?;
    for (file, svg) in &report.charts {
        write_atomic(&args.out.join(file), svg.as_bytes())?;
    }
    write_atomic(
        &args.out.join("performance.json"),
        (serde_json::to_string_pretty(&report.summary)? + "\n").as_bytes(),
    )?;
    eprintln!(
        "performance: wrote {}",
        args.out.join("performance.md").display()
    );
    Ok(0)
}
