//! `gspm run`: one scene with one method; CSV snapshots and `summary.json`.

use super::{EXIT_FAILED, bad, l1_line, prepare_out};
use anyhow::{Context, Result};
use clap::Args;
use gspm::problems::prepare;
use gspm::run::RunRequest;
use gspm::run::atomic::write_atomic;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(Args)]
pub(super) struct RunArgs {
    /// What to run (the scene, the method and its parameters).
    #[command(flatten)]
    request: RunRequest,
    /// Scene file (TOML, see verification/scenes/); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
}

/// The request: the scene file's values, then every flag given on top.
fn request(args: RunArgs) -> Result<(RunRequest, PathBuf, bool)> {
    let base = match &args.config {
        Some(path) => RunRequest::load(path).map_err(|e| bad(e.to_string()))?,
        None => RunRequest::default(),
    };
    Ok((base.overlay(args.request), args.out, args.quiet))
}

pub(super) fn run(args: RunArgs) -> Result<i32> {
    let (req, out, quiet) = request(args)?;
    // validate everything, once, before touching the output folder
    let prepared = prepare(&req).map_err(|e| bad(e.to_string()))?;
    prepare_out(&out)?;
    if !quiet && std::io::stderr().is_terminal() {
        install_progress_bar();
    }
    let output = prepared.run();
    for (name, contents) in &output.files {
        write_atomic(&out.join(name), contents.as_bytes())
            .with_context(|| format!("writing {}", out.join(name).display()))?;
    }
    let s = &output.summary;
    eprintln!(
        "{} {} N={} steps={} wall={:.3}s {} -> {}",
        s.scene,
        s.scheme,
        s.particles,
        s.steps,
        s.wall_seconds,
        l1_line(&s.errors),
        s.outcome.status()
    );
    if output.failed() {
        // a final.csv left from an earlier run would sit next to this run's failed summary
        let stale = out.join("final.csv");
        if stale.exists() {
            std::fs::remove_file(&stale)
                .with_context(|| format!("removing stale {}", stale.display()))?;
        }
        eprintln!(
            "simulation failed: {}",
            s.details
                .get("failure")
                .map(|f| f.to_string())
                .unwrap_or_default()
        );
        return Ok(EXIT_FAILED);
    }
    Ok(0)
}

/// A progress bar on stderr over simulated time, in thousandths of `t_end`.
fn install_progress_bar() {
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {percent}% of t_end, eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    gspm::integrator::run::progress::install(move |t, t_end| {
        bar.set_position(((t / t_end).clamp(0.0, 1.0) * 1000.0) as u64);
        if t >= t_end * (1.0 - 1e-12) {
            bar.finish_and_clear();
        }
    });
}
