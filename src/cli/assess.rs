//! `gspm assess`: measure another program's particle state as `gspm run` measures its own;
//! `summary.json` (run's schema plus `source`) and `report.md` with its charts.

use super::{bad, check_owned, commit_text, l1_line, prepare_out};
use anyhow::Result;
use clap::Args;
use gspm::assess::{AssessRequest, Format, assess as assess_state};
use gspm::run::SceneName;
use gspm::run::owned_dir::{Command, OwnedDir};
use std::path::PathBuf;

#[derive(Args)]
pub(super) struct AssessArgs {
    /// The scene the state is a state of.
    scene: SceneName,
    /// The state's file; several (repeated or comma-separated) for a state split over files,
    /// joined by particle index.
    #[arg(long, required = true, value_delimiter = ',')]
    input: Vec<PathBuf>,
    /// The state's time (default: the scene's end time).
    #[arg(long)]
    t: Option<f64>,
    /// Where each field is: NAME=COL,... with COL a 1-based number or a header name, FILE:COL
    /// for split files (fields: index, x, m, rho, v, p, e, h; f, fx for the function scene).
    #[arg(long)]
    columns: Option<String>,
    /// The files' format (default: csv for .csv files, whitespace otherwise).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// The name summary.json gives the assessed code.
    #[arg(long)]
    label: Option<String>,
    /// Output folder.
    #[arg(long, default_value = "assessment")]
    out: PathBuf,
}

pub(super) fn assess(args: AssessArgs) -> Result<i32> {
    let req = AssessRequest {
        scene: args.scene,
        inputs: args.input,
        t: args.t,
        columns: args.columns,
        format: args.format,
        label: args.label,
    };
    let owned = OwnedDir::new(&args.out, Command::Assess);
    check_owned(&owned, &[])?;
    // read, check and measure everything before touching the output folder
    let mut assessment = assess_state(&req).map_err(|e| bad(e.to_string()))?;
    prepare_out(&args.out)?;
    commit_text(&owned, std::mem::take(&mut assessment.files))?;
    let s = &assessment.summary;
    eprintln!(
        "{} {} N={} t={} {} -> {}",
        s.scene,
        s.scheme,
        s.particles,
        s.t_end,
        l1_line(&s.errors),
        args.out.display()
    );
    Ok(0)
}
