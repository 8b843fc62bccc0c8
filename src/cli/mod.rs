//! The command line: parse, call the library, print. One file per subcommand. Exit codes: 0
//! success, 1 a gate or a simulation failed, 2 bad input.

mod assess;
mod exact;
mod exact_detonation;
mod performance;
mod run;
mod variants;
mod verify;

#[cfg(test)]
mod help_tests;

use anyhow::Result;
use clap::{Parser, Subcommand};
use gspm::run::atomic::check_writable_dir;
use gspm::run::owned_dir::{OwnedDir, OwnedDirError};
use std::path::Path;

/// Exit code for bad input.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code for a failed gate or simulation.
pub const EXIT_FAILED: i32 = gspm::verify::EXIT_GATE_FAILED;

/// An error that maps to exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

#[derive(Parser)]
#[command(
    name = "gspm",
    version,
    about = "Verification harness for SPH, CSPM and GSPM on 1D shock and detonation problems",
    after_help = "Examples:\n  gspm run shock-tube --scheme gspm --out out/st\n  gspm verify --quick --out out/reports\n  gspm variants --scene tnt-slab\n  gspm performance --quick --out out/perf\n  gspm exact riemann --left 1,0,1 --right 0.125,0,0.1 --t 0.25 --x 0.2,0.5,0.8 --x0 0.5"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene with one method and write CSV snapshots and summary.json.
    #[command(
        after_help = "Examples:\n  gspm run discontinuous-function --scheme sph --out out/f\n  gspm run shock-tube --scheme gspm --particles 1600 --snapshots 0.1,0.2 --out out/st\n  gspm run shock-tube --variant gspm-conservative-muscl+summation --out out/best\n  gspm run shock-tube --scheme sph --viscosity-sound-speed book --out out/book\n  gspm run tnt-slab --scheme gspm --particles 1000 --snapshots 4e-6,12e-6 --out out/tnt"
    )]
    Run(Box<run::RunArgs>),
    /// Run the verification catalog and write markdown reports, charts and summary.json
    /// (`gspm verify --list` names the studies and their metrics).
    #[command(
        after_help = "Examples:\n  gspm verify --list     # the studies (name, kind, title) and their metrics\n  gspm verify            # the whole catalog into reports/\n  gspm verify --quick --out out/quick\n  gspm verify --plan                                 # the runs, nothing run\n  gspm verify --list --quick --study shock-tube      # its metrics, gated or claimed\n  gspm verify --study peers --out out/peers          # one study\n  gspm verify --shard 1/2 --store out/s1             # half the runs, records only\n  gspm verify --merge out/s1 out/s2 --out out/merged # the reports from both halves"
    )]
    Verify(verify::VerifyArgs),
    /// List the registered method variants (name, options, description, reference).
    #[command(after_help = "Examples:\n  gspm variants\n  gspm variants --scene tnt-slab --json")]
    Variants(variants::VariantsArgs),
    /// Measure the hot path on this machine and write DIR/performance.md with its chart.
    #[command(
        after_help = "Examples:\n  gspm performance            # the full set into reports/ (several minutes)\n  gspm performance --quick --out out/perf"
    )]
    Performance(performance::PerformanceArgs),
    /// Measure another program's particle state as `run` measures its own: on a scene or on
    /// your own Riemann problem (`riemann`), one state per --input (several: their orders).
    #[command(
        long_about = ASSESS_RULES,
        after_help = "Examples:\n  gspm assess shock-tube --input out/st/final.csv --out out/st-assessed\n  gspm assess shock-tube --input n400/f_xv.dat,n400/f_state.dat,n400/f_other.dat --columns index=1,x=f_xv.dat:2,v=f_xv.dat:3,m=f_state.dat:2,rho=f_state.dat:3,p=f_state.dat:4,e=f_state.dat:5,h=f_other.dat:3 --out out/book\n  gspm assess riemann --left 1,0,1 --right 0.125,0,0.1 --x0 0.5 --t 0.25 --input toro1.csv --out out/mine\n  gspm assess shock-tube --input n400.csv --input n800.csv --input n1600.csv --out out/orders"
    )]
    Assess(assess::AssessArgs),
    /// Exact reference solutions.
    #[command(subcommand)]
    Exact(exact::ExactCommand),
}

/// `gspm assess --help`'s account of its rules and of what it writes.
const ASSESS_RULES: &str = "Measure another program's particle state as `gspm run` measures its own: on a scene or on your own Riemann problem (`riemann`), one state per --input (several: their orders).

Columns: a CSV header's names x, m, rho, v, p, e, h (f, fx for discontinuous-function) are found by name; --columns NAME=COL,... says where each field is otherwise (COL a 1-based number or a header name, FILE:COL for a state split over files, index=COL the column that joins them). h may be left out (the scene's is used), and m too (conservation is then not reported).

Particle count: the scene is laid out for the state's particle count N as `gspm run --particles N` lays it out (shock-tube: N = 400 k; toro-K: N particles on the even layout; tnt-slab: N cells), and the state is compared on that layout's measurement window.

Window: a Riemann state on no layout of the harness (a shock tube at N not a multiple of 400, another domain), a state of `riemann`, or one given --window LO,HI is measured on its own extent: the span of the exact waves at t, widened by 2 lengths and kept 2 lengths clear of the state's ends, a length being the state's largest h (its largest spacing without h); --window replaces that rule.

Writes, into --out: summary.json (run's schema plus a source block: each file with its SHA-256, the column of each field, t; and window {lo, hi, rule} where the window rule applies), report.md, and one SVG chart per quantity against the exact solution. A bad input exits 2 naming the file, line and column, and writes nothing; a field that could not be measured exits 1.";

/// Parse and run; the exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(*args),
        Command::Verify(args) => verify::verify(args),
        Command::Variants(args) => variants::variants(args),
        Command::Performance(args) => performance::performance(args),
        Command::Exact(command) => exact::exact(command),
        Command::Assess(args) => assess::assess(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<BadInput>().is_some() {
                EXIT_BAD_INPUT
            } else {
                EXIT_FAILED
            }
        }
    }
}

/// Bad input (exit 2) with this message.
fn bad(message: impl Into<String>) -> anyhow::Error {
    BadInput(message.into()).into()
}

/// `L1(q) 1.234e-2 ...` of the top-level quantities of a summary's errors (stderr's one line).
fn l1_line(
    errors: &std::collections::BTreeMap<String, gspm::measure::norms::ErrorNorms>,
) -> String {
    errors
        .iter()
        .filter(|(k, _)| !k.contains('.'))
        .map(|(k, n)| format!("L1({k}) {:.3e}", n.l1))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Print a summary's coverage notes and the errors it could not measure (one line each, to
/// stderr); true when a field went unmeasured (the command then exits 1, as `run` and
/// `assess` both do).
fn report_measurement_gaps(s: &gspm::run::summary::RunSummary) -> bool {
    for note in gspm::measure::coverage::notes(&s.details) {
        eprintln!("note: {note}");
    }
    for (key, why) in &s.unmeasured {
        eprintln!("error: the error of {key} could not be measured: {why}");
    }
    !s.unmeasured.is_empty()
}

/// [`commit`] of `(name, text)` files, taken by value so that the texts are not copied (a
/// run's snapshots are most of its memory).
fn commit_text(owned: &OwnedDir, files: Vec<(String, String)>) -> Result<()> {
    let files: Vec<(String, Vec<u8>)> = files
        .into_iter()
        .map(|(name, text)| (name, text.into_bytes()))
        .collect();
    commit(owned, &files)
}

/// Write `files` as `command`'s whole set in `owned` ([`OwnedDir::commit`]); a folder refused
/// (a file there the command did not write, a bad manifest, a bad name) is bad input (exit 2).
fn commit(owned: &OwnedDir, files: &[(String, Vec<u8>)]) -> Result<()> {
    owned.commit(files).map_err(owned_dir_error)
}

/// Refuse now what [`commit`] of a set named `names` would refuse ([`OwnedDir::check`]).
fn check_owned(owned: &OwnedDir, names: &[String]) -> Result<()> {
    owned.check(names).map_err(owned_dir_error)
}

/// A refusal is bad input (exit 2); an I/O failure is a failure (exit 1).
fn owned_dir_error(e: OwnedDirError) -> anyhow::Error {
    if e.is_refusal() {
        bad(e.to_string())
    } else {
        anyhow::Error::new(e)
    }
}

/// Make sure `out` can be written, as bad input (exit 2) if not.
fn prepare_out(out: &Path) -> Result<()> {
    check_writable_dir(out).map_err(|e| {
        bad(format!(
            "output folder {} cannot be written: {e}",
            out.display()
        ))
    })
}

/// `text` on stdout; a reader that stops early (`| head`) is not an error, so a closed pipe
/// ends the command quietly with 0 instead of a panic of `println!`.
pub(super) fn print_stdout(text: &str) -> Result<i32> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(0),
    }
}
