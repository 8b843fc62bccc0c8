//! The `gspm` binary: a thin command line over the library.

mod cli;

use std::path::Path;

fn verify_command(quick: bool, out: &Path, catalog: Option<&Path>) -> anyhow::Result<i32> {
    let catalog = catalog
        .map(Path::to_path_buf)
        .unwrap_or_else(gspm::harness::catalog::default_dir);
    // check the catalog before creating the output folder
    gspm::harness::verify::load_catalog(&catalog)
        .map_err(|e| anyhow::Error::new(cli::BadInput(format!("{e}"))))?;
    let existed = out.exists();
    cli::prepare_out(out)?;
    let outcome = gspm::harness::verify::run(quick, out, &catalog).map_err(|e| {
        if e.downcast_ref::<gspm::harness::verify::BadCatalog>()
            .is_some()
        {
            // nothing was written yet: leave no empty output folder behind
            if !existed {
                let _ = std::fs::remove_dir(out);
            }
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
