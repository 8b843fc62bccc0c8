//! `gspm assess`: measure another program's particle state as `gspm run` measures its own;
//! `summary.json` (run's schema plus `source`) and `report.md` with its charts.

use super::{
    EXIT_FAILED, bad, check_owned, commit_text, l1_line, prepare_out, report_measurement_gaps,
};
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
    /// The files' format (default: by extension: csv for .csv, npy for .npy, npz for .npz,
    /// whitespace otherwise).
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
    if let Some(what) = non_finite_measure(&assessment.summary) {
        // the row checks (assess::validate::check_measurable) refuse every case known; this
        // guards the rest: a non-finite figure is never written as a measurement
        return Err(bad(format!(
            "{what} of this state is not finite: it cannot be measured"
        )));
    }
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
    // as `gspm run`: a field left unmeasured is a failure, never a silent gap
    if report_measurement_gaps(s) {
        return Ok(EXIT_FAILED);
    }
    Ok(0)
}

/// The first error norm or energy figure of `s` that is not finite, named.
fn non_finite_measure(s: &gspm::run::summary::RunSummary) -> Option<String> {
    let norms = s.errors.iter().flat_map(|(key, n)| {
        [
            (format!("L1({key})"), n.l1),
            (format!("Linf({key})"), n.linf),
        ]
    });
    let energy = s.energy.iter().flat_map(|e| {
        [
            ("the initial energy".to_string(), e.initial),
            ("the energy".to_string(), e.final_),
        ]
    });
    norms
        .chain(energy)
        .find(|(_, v)| !v.is_finite())
        .map(|(what, v)| format!("{what} = {v}"))
}
