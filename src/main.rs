//! The `gspm` binary: a thin command line over the library.

mod cli;

use std::path::Path;

fn verify_command(quick: bool, out: &Path) -> anyhow::Result<i32> {
    cli::prepare_out(out)?;
    let outcome = gspm::harness::verify::run(quick, out).map_err(|e| {
        if e.downcast_ref::<gspm::harness::verify::BadCatalog>()
            .is_some()
        {
            anyhow::Error::new(cli::BadInput(format!("{e:#}")))
        } else {
            e
        }
    })?;
    Ok(if outcome.all_passed {
        0
    } else {
        cli::EXIT_FAILED
    })
}

fn main() {
    std::process::exit(cli::main());
}
