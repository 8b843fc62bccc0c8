//! `gspm exact`: exact references on the command line, as JSON; `riemann` here, `detonation`
//! in [`super::exact_detonation`].

use super::{BadInput, bad};
use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use gspm::riemann::exact::{GasState, solve};
use gspm::run::request::finite_number;

#[derive(Subcommand)]
pub(super) enum ExactCommand {
    /// The exact Riemann solver for ideal gases (Toro, chapter 4), as JSON.
    #[command(
        after_help = "Prints JSON: the star state (p_star, u_star, rho_star_left, rho_star_right) and, with --t and --x, samples = [{x, rho, u, p}] at each --x.\n\nExample:\n  gspm exact riemann --left 1,0,1 --right 0.125,0,0.1 --x0 0.5 --t 0.25 --x 0.1,0.5,0.9"
    )]
    Riemann(RiemannArgs),
    /// The TNT slab's exact detonation (C-J state, Taylor wave, plateau at rest), as JSON.
    #[command(
        after_help = "Prints JSON (SI units): the C-J state, the Taylor wave's speeds, the plateau and, at each --x, the region and (rho, u, p, e).\n\nExample:\n  gspm exact detonation --t 12e-6 --x 0,0.02,0.05,0.08,0.09"
    )]
    Detonation(super::exact_detonation::DetonationArgs),
}

#[derive(Args)]
pub(super) struct RiemannArgs {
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
    super::print_stdout(&(serde_json::to_string_pretty(&out)? + "\n"))
}

pub(super) fn exact(command: ExactCommand) -> Result<i32> {
    match command {
        ExactCommand::Riemann(args) => exact_riemann(args),
        ExactCommand::Detonation(args) => super::exact_detonation::exact_detonation(args),
    }
}
