//! `gspm verify`: run the catalog, write the reports, exit 1 if a gate fails.

use super::{BadInput, EXIT_FAILED, prepare_out};
use anyhow::Result;
use clap::Args;
use gspm::verify::{self, catalog};
use std::path::PathBuf;

#[derive(Args)]
pub(super) struct VerifyArgs {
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

pub(super) fn verify(args: VerifyArgs) -> Result<i32> {
    let dir = args.catalog.unwrap_or_else(catalog::default_dir);
    let out = &args.out;
    // check the catalog before creating the output folder
    let catalog =
        verify::load_catalog(&dir).map_err(|e| anyhow::Error::new(BadInput(format!("{e}"))))?;
    let existed = out.exists();
    prepare_out(out)?;
    let outcome = verify::run(args.quick, out, &catalog).map_err(|e| {
        if e.downcast_ref::<verify::BadCatalog>().is_some() {
            // nothing was written yet: leave no empty output folder behind
            if !existed {
                let _ = std::fs::remove_dir(out);
            }
            anyhow::Error::new(BadInput(format!("{e:#}")))
        } else {
            e
        }
    })?;
    eprintln!("{}", verdict(&outcome));
    Ok(if outcome.all_passed { 0 } else { EXIT_FAILED })
}

/// The last line `gspm verify` prints: gates passed, claims holding, the verdict.
fn verdict(outcome: &verify::VerifyOutcome) -> String {
    let holding = |c: &[verify::CheckResult]| c.iter().filter(|c| c.passed).count();
    format!(
        "verify: {} of {} gates passed, {} of {} claims holding: {}",
        holding(&outcome.gates),
        outcome.gates.len(),
        holding(&outcome.claims),
        outcome.claims.len(),
        if outcome.all_passed { "PASS" } else { "FAIL" }
    )
}
