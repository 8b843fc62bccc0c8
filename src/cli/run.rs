//! `gspm run`: one scene with one method; CSV snapshots and `summary.json`.

use super::{
    EXIT_FAILED, bad, check_owned, commit_text, l1_line, prepare_out, report_measurement_gaps,
};
use anyhow::Result;
use clap::Args;
use gspm::problems::prepare;
use gspm::run::RunRequest;
use gspm::run::owned_dir::{Command, OwnedDir};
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
    let owned = OwnedDir::new(&out, Command::Run);
    let mut planned: Vec<String> = ["final.csv", "last_good.csv", "summary.json"]
        .map(String::from)
        .to_vec();
    planned.extend(req.snapshots.iter().map(|s| format!("t_{}.csv", s.text)));
    prepare_out(&out)?;
    check_owned(&owned, &planned)?;
    if !quiet && std::io::stderr().is_terminal() {
        install_progress_bar();
    }
    let mut output = prepared.run();
    commit_text(&owned, std::mem::take(&mut output.files))?;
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
        let cause = match s.details.get("failure") {
            Some(serde_json::Value::String(why)) => why.clone(),
            Some(f) => serde_json::from_value::<gspm::failure::SimulationFailure>(f.clone())
                .map(|failure| failure.to_string())
                .unwrap_or_else(|_| f.to_string()),
            None => s.outcome.status().to_string(),
        };
        eprintln!("simulation failed: {cause}");
        eprintln!("{}", step_hint(s));
        return Ok(EXIT_FAILED);
    }
    if report_measurement_gaps(s) {
        return Ok(EXIT_FAILED);
    }
    Ok(0)
}

/// What a breakdown's reader can change about the step: the rule the run took (its
/// `details.time_step` if it took a Courant step, else its fixed `details.dt`) and the flags
/// that change it.
fn step_hint(s: &gspm::run::summary::RunSummary) -> String {
    let courant = s.details.pointer("/time_step/cfl").and_then(|c| c.as_f64());
    let taken = match (courant, s.details.get("dt").and_then(|d| d.as_f64())) {
        (Some(c), _) => format!("a Courant step C = {c}"),
        (None, Some(dt)) => format!("dt = {dt}"),
        (None, None) => "the scene's step".into(),
    };
    format!(
        "the run took {taken}; if the step is too large for this method, a smaller --dt DT or \
         (on the Riemann tubes) a Courant step --cfl C, C in (0, 1], changes it \
         (`gspm variants` states each variant's default step)"
    )
}

/// A progress bar on stderr over simulated time, in thousandths of `t_end`.
fn install_progress_bar() {
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {percent}% of t_end, eta {known_eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        // no estimate before the first step has been timed (it would read "0s")
        .with_key(
            "known_eta",
            |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = if state.pos() == 0 {
                    write!(w, "unknown")
                } else {
                    write!(w, "{:#}", indicatif::HumanDuration(state.eta()))
                };
            },
        ),
    );
    gspm::integrator::run::progress::install(move |t, t_end| {
        bar.set_position(((t / t_end).clamp(0.0, 1.0) * 1000.0) as u64);
        if t >= t_end * (1.0 - 1e-12) {
            bar.finish_and_clear();
        }
    });
}
