//! `gspm assess`: measure another program's particle state as `gspm run` measures its own;
//! `summary.json` (run's schema plus `source`) and `report.md` with its charts.

use super::{
    EXIT_FAILED, bad, check_owned, commit_text, l1_line, prepare_out, report_measurement_gaps,
};
use anyhow::Result;
use clap::Args;
use gspm::assess::problem_options::{
    GivenState, ProblemName, ProblemOptions, numbers, parse_problem_name, problem_of,
};
use gspm::assess::states::{AssessedStates, assess_states};
use gspm::assess::{AssessError, AssessRequest, Format, Problem, RankAsked};
use gspm::pipeline::Store;
use gspm::run::owned_dir::{Command, OwnedDir};
use std::path::PathBuf;

#[derive(Args)]
pub(super) struct AssessArgs {
    /// What the state is a state of: a scene (shock-tube, toro-1 ... toro-5, tnt-slab,
    /// discontinuous-function), or `riemann`, the Riemann problem given by --left, --right,
    /// --gamma, --x0 and --t.
    #[arg(value_parser = parse_problem_name)]
    scene: ProblemName,
    /// One state: its file, or its files separated by commas for a state split over files
    /// (joined by particle index). Repeat --input for several states (a series at different N:
    /// their observed orders).
    #[arg(long, required = true)]
    input: Vec<String>,
    /// The state's time (default: the scene's end time; required for `riemann`).
    #[arg(long)]
    t: Option<f64>,
    /// `riemann`: the left state RHO,V,P (density and pressure > 0).
    #[arg(long, allow_hyphen_values = true)]
    left: Option<String>,
    /// `riemann`: the right state RHO,V,P.
    #[arg(long, allow_hyphen_values = true)]
    right: Option<String>,
    /// `riemann`: the ratio of specific heats, > 1 (default 1.4).
    #[arg(long)]
    gamma: Option<f64>,
    /// `riemann`: the position of the initial discontinuity.
    #[arg(long, allow_hyphen_values = true)]
    x0: Option<f64>,
    /// A Riemann state's window LO,HI, within the state (default: the scene's own window where
    /// the harness lays out the state's N and the state spans it; otherwise the exact waves at
    /// t widened by 2 lengths and kept 2 lengths from the state's ends, a length being the
    /// state's largest h, or its largest spacing without h).
    #[arg(long, allow_hyphen_values = true)]
    window: Option<String>,
    /// Where each field is: NAME=COL,... with COL a 1-based number or a header name, FILE:COL
    /// for split files (fields: index, x, m, rho, v, p, e, h; f, fx for the function scene).
    #[arg(long)]
    columns: Option<String>,
    /// The files' format (default: by extension: csv for .csv, npy for .npy, npz for .npz,
    /// hdf5 for .h5 and .hdf5 (read when built with --features hdf5), whitespace otherwise).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Rank each state among every registered variant the scene runs at the same N and t (run
    /// now, or read from --store) and the shipped peer states at that N (the default for a
    /// scene's single state whose N the harness lays out; a series is ranked only when asked,
    /// as that runs every variant at every N).
    #[arg(long, conflicts_with = "no_rank")]
    rank: bool,
    /// Do not rank.
    #[arg(long)]
    no_rank: bool,
    /// The results store (as `gspm verify --store`) the ranking's built-in runs are read from
    /// when it holds them, and saved to when they are run now; the report says which rows
    /// came from where.
    #[arg(long, conflicts_with = "no_rank")]
    store: Option<PathBuf>,
    /// The name summary.json gives the assessed code.
    #[arg(long)]
    label: Option<String>,
    /// Output folder.
    #[arg(long, default_value = "assessment")]
    out: PathBuf,
}

/// The problem of the command line, its options checked.
fn problem(args: &AssessArgs) -> Result<Problem, AssessError> {
    let options = ProblemOptions {
        left: args.left.as_deref().map(GivenState::Text),
        right: args.right.as_deref().map(GivenState::Text),
        gamma: args.gamma,
        x0: args.x0,
    };
    problem_of(args.scene, &options)
}

/// The requests of the command line: one per `--input`.
fn requests(args: &AssessArgs) -> Result<Vec<AssessRequest>, AssessError> {
    let problem = problem(args)?;
    let window = match &args.window {
        Some(text) => {
            let [lo, hi] = numbers::<2>("--window", text, "LO,HI")?;
            Some((lo, hi))
        }
        None => None,
    };
    Ok(args
        .input
        .iter()
        .map(|state| AssessRequest {
            t: args.t,
            columns: args.columns.clone(),
            format: args.format,
            label: args.label.clone(),
            window,
            ..AssessRequest::new(problem, state.split(',').map(PathBuf::from).collect())
        })
        .collect())
}

pub(super) fn assess(args: AssessArgs) -> Result<i32> {
    let reqs = requests(&args).map_err(|e| bad(e.to_string()))?;
    let owned = OwnedDir::new(&args.out, Command::Assess);
    check_owned(&owned, &[])?;
    // read, check and measure everything before touching the output folder
    let asked = match (args.rank, args.no_rank) {
        (true, _) => RankAsked::Yes,
        (_, true) => RankAsked::No,
        _ => RankAsked::Default,
    };
    let store = match &args.store {
        Some(dir) => Some(Store::open(dir).map_err(|e| bad(e.to_string()))?),
        None => None,
    };
    let AssessedStates { files, states } =
        assess_states(&reqs, asked, store.as_ref()).map_err(|e| bad(e.to_string()))?;
    prepare_out(&args.out)?;
    commit_text(&owned, files)?;
    let mut gaps = false;
    for s in &states {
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
        gaps |= report_measurement_gaps(s);
    }
    Ok(if gaps { EXIT_FAILED } else { 0 })
}
