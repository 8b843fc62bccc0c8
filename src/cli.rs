//! The command line: parse, call the library, print. Exit codes: 0 success, 1 a gate or a
//! simulation failed, 2 bad input.

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use gspm::harness::atomic::{check_writable_dir, write_atomic};
use gspm::harness::cases::{CaseRequest, SceneName, run_case};
use gspm::harness::config::SceneFile;
use gspm::material::BurnSoundSpeed;
use gspm::methods::{DensityForm, GspmForm, Reconstruction, Scheme, ViscositySoundSpeed};
use gspm::neighbors::SearchMethod;
use gspm::riemann::exact::{GasState, solve};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Exit code for bad input.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code for a failed gate or simulation.
pub const EXIT_FAILED: i32 = 1;

/// An error that maps to exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

#[derive(Parser)]
#[command(
    name = "gspm",
    version,
    about = "Verification harness for SPH, CSPM and GSPM on 1D shock and detonation problems",
    after_help = "Examples:\n  gspm run shock-tube --scheme gspm --out out/st\n  gspm verify --quick --out /tmp/reports\n  gspm performance --quick --out /tmp/perf\n  gspm exact riemann --left 1,0,1 --right 0.125,0,0.1 --t 0.25 --x 0.2,0.5,0.8 --x0 0.5"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene with one scheme and write CSV snapshots and summary.json.
    #[command(
        after_help = "Examples:\n  gspm run discontinuous-function --scheme sph --out out/f\n  gspm run shock-tube --scheme gspm --particles 1600 --snapshots 0.1,0.2 --out out/st\n  gspm run shock-tube --scheme sph --viscosity-sound-speed book --out out/book\n  gspm run tnt-slab --scheme gspm --particles 1000 --snapshots 4e-6,12e-6 --out out/tnt"
    )]
    Run(RunArgs),
    /// Run the verification catalog and write markdown reports, charts and summary.json.
    #[command(
        after_help = "Examples:\n  gspm verify            # the whole catalog into reports/\n  gspm verify --quick --out /tmp/quick"
    )]
    Verify(VerifyArgs),
    /// Measure the hot path on this machine and write DIR/performance.md with its chart.
    #[command(
        after_help = "Examples:\n  gspm performance            # the full set into reports/ (several minutes)\n  gspm performance --quick --out /tmp/perf"
    )]
    Performance(PerformanceArgs),
    /// Exact reference solutions.
    #[command(subcommand)]
    Exact(ExactCommand),
}

#[derive(Clone, Copy, ValueEnum)]
enum OnOff {
    On,
    Off,
}

#[derive(Args)]
struct RunArgs {
    /// The scene (may come from --config instead).
    scene: Option<SceneName>,
    /// The scheme [default: gspm].
    #[arg(long)]
    scheme: Option<Scheme>,
    /// Number of particles (shock tube: a multiple of 400; Toro tests: per unit length;
    /// tnt-slab: 40 to 1e6, dt = 1e-9 (1000/N) s).
    #[arg(long, allow_negative_numbers = true)]
    particles: Option<i64>,
    /// End time in seconds.
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Snapshot times, comma separated; each writes DIR/t_<T>.csv with T as written.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    snapshots: Vec<String>,
    /// Pair search [default: sorted].
    #[arg(long)]
    neighbors: Option<SearchMethod>,
    /// Scene file (TOML, see verification/scenes/); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// h / dx (function scene; tnt-slab: h0 / dx).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    h_ratio: Option<f64>,
    /// Smoothing length override (particle scenes).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    h: Option<f64>,
    /// Time step override.
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Artificial viscosity (default: the scheme's paper form: on for SPH, off for CSPM/GSPM).
    #[arg(long)]
    viscosity: Option<OnOff>,
    /// Sound speed in the viscosity (book = sqrt((gamma-1) e), Liu & Liu's code).
    #[arg(long)]
    viscosity_sound_speed: Option<ViscositySoundSpeed>,
    /// Density form (default: summation for SPH, continuity for CSPM/GSPM).
    #[arg(long)]
    density: Option<DensityForm>,
    /// GSPM variant.
    #[arg(long)]
    gspm_form: Option<GspmForm>,
    /// GSPM interface reconstruction (constant = the paper's, linear = limited MUSCL-type).
    #[arg(long)]
    reconstruction: Option<Reconstruction>,
    /// tnt-slab: JWL set A,B,R1,R2,OMEGA,RHO0 in SI units (default LLNL TNT).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = finite_number)]
    jwl: Option<Vec<f64>>,
    /// tnt-slab: detonation energy e0 in J/kg (default 4.29e6).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    e0: Option<f64>,
    /// tnt-slab: programmed-burn front speed D in m/s (default 6930).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    detonation_speed: Option<f64>,
    /// tnt-slab: detonation point in m, inside [-0.1, 0.1] (default 0).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    detonation_point: Option<f64>,
    /// tnt-slab: burn ramp width in particle spacings (default 1.5).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    burn_cells: Option<f64>,
    /// tnt-slab: sound speed of partly burnt particles (frozen = of F p_JWL, products = of p_JWL).
    #[arg(long)]
    burn_sound_speed: Option<BurnSoundSpeed>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
struct VerifyArgs {
    /// Run the reduced catalog (fast enough for cargo test).
    #[arg(long)]
    quick: bool,
    /// Output folder.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Catalog folder (default: ./verification, else the crate's own).
    #[arg(long)]
    catalog: Option<PathBuf>,
}

#[derive(Args)]
struct PerformanceArgs {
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

#[derive(Subcommand)]
enum ExactCommand {
    /// The exact Riemann solver for ideal gases (Toro, chapter 4).
    #[command(
        after_help = "Example:\n  gspm exact riemann --left 1,0,1 --right 0.125,0,0.1 --x0 0.5 --t 0.25 --x 0.1,0.5,0.9"
    )]
    Riemann(RiemannArgs),
}

#[derive(Args)]
struct RiemannArgs {
    /// Left state RHO,U,P.
    #[arg(long, allow_hyphen_values = true)]
    left: String,
    /// Right state RHO,U,P.
    #[arg(long, allow_hyphen_values = true)]
    right: String,
    /// Ratio of specific heats (both sides).
    #[arg(long, default_value_t = 1.4, value_parser = finite_number, allow_negative_numbers = true)]
    gamma: f64,
    /// Initial discontinuity position.
    #[arg(long, default_value_t = 0.0, value_parser = finite_number, allow_negative_numbers = true)]
    x0: f64,
    /// Sample time (> 0).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    t: Option<f64>,
    /// Sample positions, comma separated (with --t).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = finite_number)]
    x: Vec<f64>,
}

fn finite_number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{text}' is not finite"))
    }
}

/// Parse and run; the exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Verify(args) => {
            crate::verify_command(args.quick, &args.out, args.catalog.as_deref())
        }
        Command::Performance(args) => performance(args),
        Command::Exact(ExactCommand::Riemann(args)) => exact_riemann(args),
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

fn bad(message: impl Into<String>) -> anyhow::Error {
    BadInput(message.into()).into()
}

/// The request: the scene file's values, then every flag given on top.
fn request(args: &RunArgs) -> Result<CaseRequest> {
    let mut req = match &args.config {
        Some(path) => SceneFile::load(path)
            .map_err(|e| bad(e.to_string()))?
            .to_request(),
        None => CaseRequest::default(),
    };
    if !args.snapshots.is_empty() {
        req.snapshots.clear();
        for text in &args.snapshots {
            let t = finite_number(text).map_err(|e| bad(format!("--snapshots: {e}")))?;
            req.snapshots.push((text.trim().to_string(), t));
        }
    }
    fn over<T: Copy>(slot: &mut Option<T>, flag: Option<T>) {
        if flag.is_some() {
            *slot = flag;
        }
    }
    over(&mut req.scene, args.scene);
    over(&mut req.scheme, args.scheme);
    over(&mut req.particles, args.particles);
    over(&mut req.t_end, args.t_end);
    over(&mut req.h_ratio, args.h_ratio);
    over(&mut req.h, args.h);
    over(&mut req.dt, args.dt);
    over(
        &mut req.viscosity,
        args.viscosity.map(|v| matches!(v, OnOff::On)),
    );
    over(&mut req.viscosity_sound_speed, args.viscosity_sound_speed);
    over(&mut req.density, args.density);
    over(&mut req.gspm_form, args.gspm_form);
    over(&mut req.reconstruction, args.reconstruction);
    if let Some(n) = args.neighbors {
        req.neighbors = n;
    }
    let d = &mut req.detonation;
    if args.jwl.is_some() {
        d.jwl = args.jwl.clone();
    }
    over(&mut d.e0, args.e0);
    over(&mut d.detonation_speed, args.detonation_speed);
    over(&mut d.detonation_point, args.detonation_point);
    over(&mut d.burn_cells, args.burn_cells);
    over(&mut d.burn_sound_speed, args.burn_sound_speed);
    if req.scene.is_none() {
        return Err(bad(format!(
            "no scene: give one ({}) or a --config file that names it",
            SceneName::value_variants()
                .iter()
                .map(|s| s.name())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(req)
}

fn run(args: RunArgs) -> Result<i32> {
    let req = request(&args)?;
    // Validate everything before touching the output folder.
    gspm::harness::cases::prepare(&req).map_err(|e| bad(e.to_string()))?;
    prepare_out(&args.out)?;
    if !args.quiet && std::io::stderr().is_terminal() {
        install_progress_bar();
    }
    let output = run_case(&req).map_err(|e| bad(e.to_string()))?;
    for (name, contents) in &output.files {
        write_atomic(&args.out.join(name), contents.as_bytes())
            .with_context(|| format!("writing {}", args.out.join(name).display()))?;
    }
    let s = &output.summary;
    let key: Vec<String> = s
        .errors
        .iter()
        .filter(|(k, _)| !k.contains('.'))
        .map(|(k, n)| format!("L1({k}) {:.3e}", n.l1))
        .collect();
    eprintln!(
        "{} {} N={} steps={} wall={:.3}s {} -> {}",
        s.scene,
        s.scheme,
        s.particles,
        s.steps,
        s.wall_seconds,
        key.join(" "),
        s.outcome.status()
    );
    if output.failed() {
        // a final.csv left from an earlier run would sit next to this run's failed summary
        let stale = args.out.join("final.csv");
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

fn performance(args: PerformanceArgs) -> Result<i32> {
    prepare_out(&args.out)?;
    let report = gspm::harness::performance::run(args.quick, !args.no_verify)?;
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

/// Make sure `out` can be written, as bad input (exit 2) if not.
pub fn prepare_out(out: &Path) -> Result<()> {
    check_writable_dir(out).map_err(|e| {
        bad(format!(
            "output folder {} cannot be written: {e}",
            out.display()
        ))
    })
}

fn parse_state(flag: &str, text: &str, gamma: f64) -> Result<GasState> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        bail!(BadInput(format!(
            "{flag} takes RHO,U,P (three numbers), got {} value(s) in '{text}'",
            parts.len()
        )));
    }
    let mut v = [0.0; 3];
    for (k, (part, name)) in parts.iter().zip(["RHO", "U", "P"]).enumerate() {
        v[k] = finite_number(part).map_err(|e| bad(format!("{flag} {name}: {e}")))?;
    }
    if v[0] <= 0.0 {
        bail!(BadInput(format!("{flag} RHO = {} must be > 0", v[0])));
    }
    if v[2] <= 0.0 {
        bail!(BadInput(format!("{flag} P = {} must be > 0", v[2])));
    }
    Ok(GasState {
        rho: v[0],
        u: v[1],
        p: v[2],
        gamma,
    })
}

fn exact_riemann(args: RiemannArgs) -> Result<i32> {
    if args.gamma <= 1.0 {
        bail!(BadInput(format!("--gamma = {} must be > 1", args.gamma)));
    }
    let left = parse_state("--left", &args.left, args.gamma)?;
    let right = parse_state("--right", &args.right, args.gamma)?;
    if !args.x.is_empty() && args.t.is_none() {
        bail!(BadInput("--x needs --t".into()));
    }
    if let Some(t) = args.t
        && t <= 0.0
    {
        bail!(BadInput(format!("--t = {t} must be > 0")));
    }
    let sol = solve(left, right).map_err(|e| bad(e.to_string()))?;
    let mut out = serde_json::json!({
        "p_star": sol.p_star(),
        "u_star": sol.u_star(),
        "rho_star_left": sol.rho_star_left(),
        "rho_star_right": sol.rho_star_right(),
    });
    if let Some(t) = args.t {
        let samples: Vec<_> = args
            .x
            .iter()
            .map(|&x| {
                let p = sol.sample_at(x, args.x0, t);
                serde_json::json!({"x": x, "rho": p.rho, "u": p.u, "p": p.p})
            })
            .collect();
        out["samples"] = serde_json::Value::Array(samples);
    }
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(0)
}
