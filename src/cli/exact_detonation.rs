//! `gspm exact detonation`: the exact reference of the TNT slab (section 5.3 of the paper) on
//! the command line, as JSON: the C-J state of the JWL products (eq. 27) on their Hugoniot,
//! the Taylor wave along the isentrope through it, and the plateau at rest, with the fronts at
//! `x_d +- D t` (`DetonationReference::with_front_speed`, the reference `verify` and `assess`
//! measure the slab against).

use super::bad;
use anyhow::Result;
use clap::Args;
use gspm::problems::tnt_slab::TntSlab;
use gspm::problems::tnt_slab::exact_query::detonation;
use gspm::run::request::finite_number;

/// Arguments of `gspm exact detonation`.
#[derive(Args)]
pub(super) struct DetonationArgs {
    /// Sample positions (m), comma separated, inside the slab [-0.1, 0.1].
    #[arg(long, required = true, value_delimiter = ',', allow_hyphen_values = true, value_parser = finite_number)]
    x: Vec<f64>,
    /// Sample time (s): after the detonation (> 0) and no later than the fronts' arrival at
    /// the slab's free ends (about 14.43 us), after which their rarefactions enter.
    #[arg(long, value_parser = finite_number, allow_hyphen_values = true)]
    t: f64,
}

/// Print the paper's slab's exact state at every `--x` at `--t` as JSON.
pub(super) fn exact_detonation(args: DetonationArgs) -> Result<i32> {
    let slab = TntSlab::default();
    let out = detonation(&slab, &args.x, args.t).map_err(bad)?;
    super::print_stdout(&(serde_json::to_string_pretty(&out)? + "\n"))
}
