//! `gspm verify`: run the catalog, write the reports, exit 1 if a gate fails.

use super::{BadInput, EXIT_FAILED, bad, check_owned, prepare_out, print_stdout};
use anyhow::Result;
use clap::Args;
use gspm::pipeline::Store;
use gspm::run::owned_dir::{Command, LOCK_FILE, OwnedDir, OwnedDirError};
use gspm::verify::{self, RunSource, catalog};
use std::path::{Path, PathBuf};

/// Where the reports go unless `--out` says otherwise.
const DEFAULT_OUT: &str = "reports";

#[derive(Args)]
#[command(group(clap::ArgGroup::new("printing").args(["plan", "list"])))]
pub(super) struct VerifyArgs {
    /// Run the reduced catalog (fast enough for cargo test).
    #[arg(long)]
    quick: bool,
    /// Output folder (default: reports; with a --catalog other than the default one, --out
    /// is required, so that another catalog never writes over the committed reports).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Catalog folder (default: ./verification, else the crate's own).
    #[arg(long)]
    catalog: Option<PathBuf>,
    /// Print the plan (every run the studies declare, equal runs merged, with the studies
    /// that ask for each and an estimated cost) and exit, running and writing nothing.
    #[arg(long)]
    plan: bool,
    /// Print each study (name, kind, title) with the metrics it declares, marking those a
    /// gate or claim of this mode names, and exit, running and writing nothing (with
    /// --quick, as declared with the quick parameters; with --study, those studies only).
    #[arg(long, conflicts_with_all = ["out", "store", "shard", "merge"])]
    list: bool,
    /// With --plan or --list: print it as JSON.
    #[arg(long, requires = "printing")]
    json: bool,
    /// Evaluate only these studies (catalog names, comma-separated), running only their runs;
    /// each report is the one a full run writes. Needs --out unless with --plan, so that a
    /// subset never replaces the full set in reports/.
    #[arg(long, value_delimiter = ',')]
    study: Vec<String>,
    /// Keep every run's record in this results store, and read the runs already there
    /// instead of running them again (a killed verify resumes where it stopped).
    #[arg(long, conflicts_with = "merge")]
    store: Option<PathBuf>,
    /// Run only the K-th of N slices of the plan (balanced by estimated cost) into --store,
    /// writing records only: no reports. Merge the stores with --merge.
    #[arg(long, value_name = "K/N", conflicts_with = "out")]
    shard: Option<String>,
    /// Write the reports from the records of these stores (the shards'), running nothing:
    /// every run of the plan must be in exactly one of them.
    #[arg(long, num_args = 1.., value_name = "DIR")]
    merge: Vec<PathBuf>,
}

/// `K/N` with `1 <= K <= N`.
fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let parsed = text
        .split_once('/')
        .and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)))
        .filter(|&(k, n): &(usize, usize)| k >= 1 && k <= n);
    parsed.ok_or_else(|| {
        bad(format!(
            "--shard {text}: expected K/N with 1 <= K <= N (the K-th of N slices)"
        ))
    })
}

pub(super) fn verify(args: VerifyArgs) -> Result<i32> {
    // the flags the reports name, besides --quick
    let mut flags = String::new();
    if let Some(dir) = &args.catalog {
        flags.push_str(&format!(" --catalog {}", dir.display()));
    }
    if !args.study.is_empty() {
        flags.push_str(&format!(" --study {}", args.study.join(",")));
    }
    let dir = args.catalog.clone().unwrap_or_else(catalog::default_dir);
    // check the catalog and the folder before creating the output folder
    let catalog = verify::load_catalog(&dir)
        .and_then(|c| c.select(&args.study))
        .map_err(|e| anyhow::Error::new(BadInput(format!("{e}"))))?;
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if args.plan {
        return print_plan(&catalog, args.quick, args.json, shard);
    }
    if args.list {
        return print_list(&catalog, args.quick, args.json);
    }
    if shard.is_some() && args.store.is_none() {
        return Err(bad(
            "--shard needs --store DIR: a shard writes its records there, and nothing else",
        ));
    }
    if let (Some((k, n)), Some(dir)) = (shard, &args.store) {
        return run_shard(&catalog, args.quick, dir, (k, n));
    }
    let source = run_source(&args)?;
    if !args.study.is_empty() && args.out.is_none() {
        return Err(bad(format!(
            "--study needs --out DIR: without it the reports of {} would replace the whole \
             catalog's in {DEFAULT_OUT}/",
            args.study.join(",")
        )));
    }
    let out = &output_folder(args.out, args.catalog.as_deref())?;
    if out != Path::new(DEFAULT_OUT) {
        flags.push_str(&format!(" --out {}", out.display()));
    }
    refuse_foreign_folder(out)?;
    check_owned(&OwnedDir::new(out, Command::Verify), &[])?;
    let existed = out.exists();
    prepare_out(out)?;
    let outcome = verify::run_from(args.quick, out, &catalog, &flags, &source).map_err(|e| {
        let refused = e
            .downcast_ref::<OwnedDirError>()
            .is_some_and(OwnedDirError::is_refusal);
        if refused || e.downcast_ref::<verify::BadCatalog>().is_some() {
            // nothing was written (a bad catalog, or the commit refused a name or the
            // folder): leave no output folder behind that was not there
            if !existed {
                let _ = std::fs::remove_file(out.join(LOCK_FILE));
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

/// `--list`: each study and its declared metrics on stdout, as text or JSON.
fn print_list(catalog: &verify::Catalog, quick: bool, json: bool) -> Result<i32> {
    let studies = verify::list(catalog, quick);
    let text = if json {
        serde_json::to_string_pretty(&serde_json::json!({"quick": quick, "studies": studies}))?
            + "\n"
    } else {
        verify::list_text(&studies, quick)
    };
    print_stdout(&text)
}

/// `--shard K/N --store DIR`: the slice's records, and nothing else.
fn run_shard(
    catalog: &verify::Catalog,
    quick: bool,
    dir: &Path,
    (k, n): (usize, usize),
) -> Result<i32> {
    let store = Store::open(dir).map_err(|e| bad(e.to_string()))?;
    let report = verify::shard(catalog, quick, &store, k, n).map_err(|e| bad(e.to_string()))?;
    eprintln!(
        "verify: shard {k}/{n}: {} of the plan's {} runs, {} run now, {} already in {}",
        report.slice,
        report.plan,
        report.ran,
        report.slice - report.ran,
        dir.display()
    );
    Ok(0)
}

/// Where the runs come from: the stores of `--merge`, the store of `--store`, or run here.
fn run_source(args: &VerifyArgs) -> Result<RunSource> {
    if !args.merge.is_empty() {
        let stores = args
            .merge
            .iter()
            .map(|d| Store::existing(d).map_err(|e| bad(e.to_string())))
            .collect::<Result<_>>()?;
        return Ok(RunSource::Merge(stores));
    }
    Ok(match &args.store {
        Some(dir) => RunSource::Store(Store::open(dir).map_err(|e| bad(e.to_string()))?),
        None => RunSource::Memory,
    })
}

/// `--plan`: the plan (with `--shard`, the slice's runs) on stdout, as text or JSON; nothing
/// runs and nothing is written.
fn print_plan(
    catalog: &verify::Catalog,
    quick: bool,
    json: bool,
    shard: Option<(usize, usize)>,
) -> Result<i32> {
    let (plan, _) =
        verify::plan(catalog, quick).map_err(|e| anyhow::Error::new(BadInput(format!("{e}"))))?;
    let plan = match shard {
        Some((k, n)) => plan.only(&plan.shard(k, n)),
        None => plan,
    };
    let text = if json {
        serde_json::to_string_pretty(&plan.to_json())? + "\n"
    } else {
        plan.to_text()
    };
    print_stdout(&text)
}

/// `--out`, or the default `reports` for the default catalog only: another catalog's reports
/// never replace the committed ones unless `--out` names that folder.
fn output_folder(out: Option<PathBuf>, catalog: Option<&Path>) -> Result<PathBuf> {
    if let Some(out) = out {
        return Ok(out);
    }
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    match catalog {
        Some(dir) if !same(dir, &catalog::default_dir()) => Err(bad(format!(
            "--catalog {} needs --out DIR: without it the reports would go to {DEFAULT_OUT}/, \
             the default catalog's",
            dir.display()
        ))),
        _ => Ok(PathBuf::from(DEFAULT_OUT)),
    }
}

/// `verify` writes only into a folder that is empty or holds an earlier verify's manifest:
/// `--out .` in a project root must not overwrite its README.md.
fn refuse_foreign_folder(out: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(()); // missing (created later) or not a folder (refused later)
    };
    let others = entries
        .flatten()
        .any(|e| e.file_name() != std::ffi::OsStr::new(LOCK_FILE));
    if others && !OwnedDir::new(out, Command::Verify).has_manifest() {
        return Err(anyhow::Error::new(BadInput(format!(
            "output folder {} is not empty and holds no earlier `gspm verify` manifest: verify \
             writes only into an empty folder or one it wrote before",
            out.display()
        ))));
    }
    Ok(())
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
